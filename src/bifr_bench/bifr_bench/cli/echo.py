"""``bifr echo TOPIC [TYPE]``: print the messages of a topic, like ``ros2 topic echo``."""

from __future__ import annotations

import argparse
import sys
import time
from typing import Any

from bifr_bench.bag.qos import subscription_qos
from bifr_bench.cli.errors import CliError, finite_float
from bifr_bench.cli.formatting import (
    DEFAULT_TRUNCATE_LENGTH,
    check_field,
    select_field,
    to_csv,
    to_yaml,
)
from bifr_bench.cli.graph import (
    DEFAULT_SPIN_TIME,
    CommandNode,
    NoPublisher,
    TopicOnGraph,
    command_node,
    wait_for_publishers,
)
from bifr_bench.ros.messages import MessageTypeError, get_message_class
from bifr_bench.topics import absolute


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``echo`` to ``parser``."""
    parser.add_argument('topic', help='topic to echo, e.g. /load_cell/wrench')
    parser.add_argument('type', nargs='?',
                        help='message type, e.g. geometry_msgs/msg/WrenchStamped '
                             '(default: the type on the graph)')
    parser.add_argument('--once', action='store_true', help='print one message and exit')
    parser.add_argument('--csv', action='store_true', help='print each message as a CSV line')
    parser.add_argument('--field', metavar='FIELD',
                        help='print only this field, e.g. wrench.force.x')
    parser.add_argument('--truncate-length', '-l', type=int, default=DEFAULT_TRUNCATE_LENGTH,
                        metavar='N', help='cut arrays, bytes and strings after N elements '
                                          f'(default: {DEFAULT_TRUNCATE_LENGTH})')
    parser.add_argument('--full-length', '-f', action='store_true',
                        help='never cut arrays, bytes and strings')
    parser.add_argument('--no-arr', action='store_true', help="don't print array fields")
    parser.add_argument('--no-str', action='store_true', help="don't print string fields")
    parser.add_argument('--timeout', type=finite_float, default=None, metavar='S',
                        help='end the echo S s after it subscribed, as ros2 topic echo '
                             '--timeout (default: run until Ctrl-C)')
    parser.add_argument('--spin-time', type=finite_float, default=DEFAULT_SPIN_TIME,
                        metavar='S',
                        help='s to wait for a publisher of the topic, which gives its type and '
                             f'QoS; 0: forever (default: {DEFAULT_SPIN_TIME:g})')
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Echo until Ctrl-C, one message with --once, or until --timeout s have passed.

    As ros2topic/verb/echo.py (ros2cli 0.32, Jazzy), ``--timeout`` ends the echo with exit 0,
    messages or not. bifr counts from its start, so the wait for a publisher (which ros2
    leaves to its daemon) is inside the time too: the command never runs longer.
    """
    if args.timeout is not None and args.timeout <= 0:
        raise CliError('--timeout must be positive')
    if args.truncate_length < 0 or args.spin_time < 0:
        raise CliError('--truncate-length and --spin-time must not be negative')
    topic = absolute(args.topic)
    message_class = None
    if args.type:
        message_class = _message_class(args.type)
        if args.field:
            check_field(message_class, args.field)
    end = None if args.timeout is None else time.monotonic() + args.timeout
    with command_node('bifr_echo') as command:
        try:
            on_graph = _find_publishers(command, topic, args)
            if on_graph is None or (end is not None and time.monotonic() >= end):
                return 0
            if message_class is None:
                message_class = _message_class(on_graph.type_name)
                if args.field:
                    check_field(message_class, args.field)
            length = None if args.full_length else args.truncate_length
            received = {'count': 0}

            def on_message(message: Any) -> None:
                value = select_field(message, args.field) if args.field else message
                if args.csv:
                    print(to_csv(value, length, args.no_arr, args.no_str), flush=True)
                else:
                    print(to_yaml(value, length, args.no_arr, args.no_str), end='')
                    print('---', flush=True)
                received['count'] += 1

            command.node.create_subscription(message_class, topic, on_message,
                                             subscription_qos(on_graph.offered))
            while command.running() and not (args.once and received['count']):
                if end is not None and time.monotonic() >= end:
                    break
                left = 0.1 if end is None else min(0.1, end - time.monotonic())
                command.executor.spin_once(timeout_sec=max(0.0, left))
        except BrokenPipeError:
            sys.stderr.close()  # the reader (e.g. `head`) went away: not an error
    return 0


def _find_publishers(command: CommandNode, topic: str,
                     args: argparse.Namespace) -> TopicOnGraph | None:
    """The topic's type and offered QoS, from its publishers within ``--spin-time`` (and
    within ``--timeout``).

    bifr has no graph daemon, so it waits for a publisher where ros2 asks the daemon. With
    TYPE given and no publisher, it subscribes anyway with a QoS that matches any publisher
    (best effort, volatile), as ros2's choose_qos falls back to the sensor-data profile.
    """
    type_name = _full_name(args.type) if args.type else None
    limit = args.spin_time
    if args.timeout is not None:
        limit = min(limit, args.timeout) if limit else args.timeout
    try:
        return wait_for_publishers(command, topic, limit, type_name=type_name)
    except NoPublisher as missing:
        if type_name is None:
            raise CliError(f'could not determine the type of {topic}: {missing}') from missing
        return TopicOnGraph(topic, type_name, ())


def _full_name(type_name: str) -> str:
    parts = type_name.split('/')
    return f'{parts[0]}/msg/{parts[1]}' if len(parts) == 2 else type_name


def _message_class(type_name: str) -> type:
    try:
        return get_message_class(type_name)
    except MessageTypeError as error:
        raise CliError(str(error)) from error
