"""``bifr echo TOPIC [TYPE]``: print the messages of a topic, like ``ros2 topic echo``."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from bifr_bench.bag.qos import subscription_qos
from bifr_bench.cli.errors import CliError
from bifr_bench.cli.formatting import (DEFAULT_TRUNCATE_LENGTH, check_field, select_field,
                                       to_csv, to_yaml)
from bifr_bench.cli.graph import absolute_topic, command_node, wait_for_publishers
from bifr_bench.ros.messages import MessageTypeError, get_message_class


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
    parser.add_argument('--truncate-length', type=int, default=DEFAULT_TRUNCATE_LENGTH,
                        metavar='N', help='cut arrays and strings after N elements '
                                          f'(default: {DEFAULT_TRUNCATE_LENGTH})')
    parser.add_argument('--full-length', action='store_true',
                        help='never cut arrays and strings')
    parser.add_argument('--no-arr', action='store_true', help="don't print array fields")
    parser.add_argument('--no-str', action='store_true', help="don't print string fields")
    parser.add_argument('--timeout', type=float, default=10.0, metavar='S',
                        help='s to wait for a publisher of the topic; 0: forever (default: 10)')
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Echo until Ctrl-C (or one message with --once)."""
    topic = absolute_topic(args.topic)
    message_class = None
    if args.type:
        message_class = _message_class(args.type)
        if args.field:
            check_field(message_class, args.field)
    with command_node('bifr_echo') as command:
        try:
            on_graph = wait_for_publishers(command, topic, args.timeout,
                                           type_name=_full_name(args.type) if args.type else None)
            if on_graph is None:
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
                command.executor.spin_once(timeout_sec=0.1)
        except BrokenPipeError:
            sys.stderr.close()  # the reader (e.g. `head`) went away: not an error
    return 0


def _full_name(type_name: str) -> str:
    parts = type_name.split('/')
    return f'{parts[0]}/msg/{parts[1]}' if len(parts) == 2 else type_name


def _message_class(type_name: str) -> type:
    try:
        return get_message_class(type_name)
    except MessageTypeError as error:
        raise CliError(str(error)) from error
