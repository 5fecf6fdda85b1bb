"""The `main` of every bench node: start-up errors, Ctrl-C and external shutdown, cleanly."""

from __future__ import annotations

import sys
from collections.abc import Callable

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

from bifr_bench.ros.parameters import ParameterError
from bifr_bench.stopping import StopRequest

# How long the executor waits before it looks at the stop request again, s.
STOP_POLL_PERIOD = 0.1


class StartupError(RuntimeError):
    """A node cannot start: a bad configuration file, a missing input file, ..."""


def run_node(make_node: Callable[[], Node], args: list[str] | None = None) -> int:
    """Create the node, spin it until Ctrl-C, SIGTERM or shutdown, and clean up.

    A node that sets its attribute ``done`` to True ends the spin by itself (a run of
    given duration). A ParameterError or StartupError during start-up is printed as one
    line naming the problem, and the process exits with status 2.

    SIGINT and SIGTERM only set a flag that the spin loop reads between callbacks (see
    bifr_bench.stopping); a second signal ends the process at once (status 130).

    Returns:
        the process exit status.
    """
    try:
        with StopRequest() as stop:
            rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
            node = None
            try:
                node = make_node()
                executor = SingleThreadedExecutor()
                executor.add_node(node)
                while not stop.requested and not getattr(node, 'done', False):
                    executor.spin_once(timeout_sec=STOP_POLL_PERIOD)
            except (ParameterError, StartupError) as error:
                print(f'error: {error}', file=sys.stderr, flush=True)
                return 2
            except ExternalShutdownException:
                pass
            finally:
                if node is not None:
                    node.destroy_node()
                rclpy.try_shutdown()
    except KeyboardInterrupt:
        return 130
    return 0
