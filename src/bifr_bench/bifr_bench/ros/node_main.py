"""The `main` of every bench node: start-up errors, Ctrl-C and external shutdown, cleanly."""

from __future__ import annotations

import sys
from collections.abc import Callable

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node

from bifr_bench.ros.parameters import ParameterError


class StartupError(RuntimeError):
    """A node cannot start: a bad configuration file, a missing input file, ..."""


def run_node(make_node: Callable[[], Node], args: list[str] | None = None) -> int:
    """Create the node, spin it until Ctrl-C, SIGTERM or shutdown, and clean up.

    A node that sets its attribute ``done`` to True ends the spin by itself (a run of
    given duration). A ParameterError or StartupError during start-up is printed as one line naming the
    problem, and the process exits with status 2.

    Returns:
        the process exit status.
    """
    rclpy.init(args=args)
    node = None
    try:
        node = make_node()
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        while not getattr(node, 'done', False):
            executor.spin_once()
    except (ParameterError, StartupError) as error:
        print(f'error: {error}', file=sys.stderr, flush=True)
        return 2
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0
