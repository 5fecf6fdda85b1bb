"""The `main` of every bench node: start-up errors, Ctrl-C and external shutdown, cleanly."""

from __future__ import annotations

import faulthandler
import sys
from collections.abc import Callable
from typing import Any

import rclpy
from rclpy._rclpy_pybind11 import RCLError
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

from bifr_bench.errors import ParameterError, StartupError
from bifr_bench.stopping import INTERRUPTED, SIGTERM_TIMEOUT, StopRequest

# How long the executor waits before it looks at the stop request again, s.
STOP_POLL_PERIOD = 0.1
# A node still stopping this long after the request prints where it is (stderr, every
# thread's stack): a second before a launch escalates to SIGTERM, since a hang inside DDS
# would otherwise leave no trace, s.
STOP_REPORT_AFTER = SIGTERM_TIMEOUT - 1.0

__all__ = ['ROS_PARAMETERS', 'StartupError', 'check_parameter_rules', 'run_node']


# Parameters every rclpy node declares by itself.
ROS_PARAMETERS = frozenset({'use_sim_time', 'start_type_description_service'})


def _catalog(node: str) -> dict[str, Any]:
    """The parameters of node ``node`` by name (empty if it is not a bench node)."""
    from bifr_bench.nodes.catalog import node_parameters

    return {p.name: p for p in node_parameters(node)}


def _allowed(node: str, name: str) -> str:
    """What parameter ``name`` of node ``node`` allows (empty if unknown)."""
    parameter = _catalog(node).get(name)
    return f': allowed {parameter.allowed()}' if parameter is not None else ''


def check_parameter_rules(args: list[str], node: str = '') -> None:
    """Refuse ``-p name:=`` (no value) before rcl does, with a message naming the parameter,
    and ``-p`` of a parameter the node does not have (rclpy would ignore a mistyped name).

    rcl's own answer is an RCLError "Couldn't parse parameter override rule" and a traceback.
    Parameter files (--params-file) are not checked for unknown names: their ``/**`` sections
    address every node at once, each taking what it has.

    Args:
        args: the command line.
        node: the node's module name in bifr_bench.nodes (for what the parameter allows).

    Raises:
        ParameterError: a ``-p``/``--param`` rule without ``:=`` or without a value.
    """
    ros = False
    for k, arg in enumerate(args):
        if arg == '--ros-args':
            ros = True
        elif arg == '--':
            ros = False
        elif ros and arg in ('-p', '--param'):
            rule = args[k + 1] if k + 1 < len(args) else ''
            name, sep, value = rule.partition(':=')
            name = name.rpartition(':')[2]  # node:name applies to that node only
            if not sep or not name:
                raise ParameterError(f'{arg} {rule!r}: expected NAME:=VALUE')
            if value == '':
                raise ParameterError(f'parameter {name!r} has no value after ":="'
                                     f'{_allowed(node, name)}')
            known = _catalog(node)
            if known and name not in known and name not in ROS_PARAMETERS:
                raise ParameterError(f'parameter {name!r} is not a parameter of {node} '
                                     f'(allowed: {", ".join(known)})')
            _check_array_types(known.get(name), name, value)


def _check_array_types(parameter: Any, name: str, value: str) -> None:
    """Refuse an array that mixes types (``[1.5, 2]`` for an integer array) before rcl,
    whose answer is a log line of its own and then its parse error."""
    import yaml

    if parameter is None or not isinstance(parameter.default, list):
        return
    try:
        parsed = yaml.safe_load(value)
    except yaml.YAMLError:
        return
    if not isinstance(parsed, list):
        return
    if len({type(v) for v in parsed}) > 1:
        raise ParameterError(f'parameter {name!r} = {value} mixes types: allowed '
                             f'{parameter.allowed()}')
    if any(isinstance(v, int) and not -2**63 <= v < 2**63 for v in parsed):
        raise ParameterError(f'parameter {name!r} = {value} is out of range (beyond 64-bit '
                             f'integers): allowed {parameter.allowed()}')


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
            node = None
            try:
                check_parameter_rules(sys.argv if args is None else args,
                                      getattr(make_node, '__module__', '').rpartition('.')[2])
                try:
                    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
                except RCLError as error:
                    raise StartupError('cannot parse the command line: '
                                       + str(error).splitlines()[0]) from error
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
                faulthandler.dump_traceback_later(STOP_REPORT_AFTER)
                if node is not None:
                    node.destroy_node()
                rclpy.try_shutdown()
                faulthandler.cancel_dump_traceback_later()
    except KeyboardInterrupt:
        return INTERRUPTED
    return 0
