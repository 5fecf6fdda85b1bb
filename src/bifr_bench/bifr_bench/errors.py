"""The errors that stop a bench program at start-up, with no ROS in them.

Every layer may raise them — the configuration files (:mod:`bifr_bench.config`), the ROS
shells and the tools — and :func:`bifr_bench.ros.node_main.run_node` prints each as one line
naming the problem and exits with status 2. They live here, below every layer, so that a
pure module that refuses a file needs no ROS to say so.
"""

from __future__ import annotations


class StartupError(RuntimeError):
    """A node cannot start: a bad configuration file, a missing input file, ..."""


class ParameterError(ValueError):
    """A node parameter has a value outside what is allowed."""
