"""Publish or receive one message of any type, as JSON: a probe of the DDS graph.

    msg_probe publish TYPE TOPIC JSON [--count N]   wait for a subscriber, publish, wait for acks
    msg_probe receive TYPE TOPIC [--count N]        print each message received as a JSON line

TYPE is ``pkg/msg/Type``; JSON holds the field values (missing fields keep defaults).
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

import rclpy
from rclpy.event_handler import PublisherEventCallbacks, SubscriptionEventCallbacks

from bifr_bench.cli.graph import CommandNode, command_node
from bifr_bench.ros.messages import dict_to_message, get_message_class, message_to_dict
from bifr_bench.ros.qos import reliable_qos
from bifr_bench.stopping import INTERRUPTED


def _publish(command: CommandNode, message_class: type, topic: str, values: dict[str, Any],
             count: int) -> None:
    matched = {'count': 0}

    def on_matched(info: Any) -> None:
        matched['count'] = info.current_count

    publisher = command.node.create_publisher(
        message_class, topic, reliable_qos(),
        event_callbacks=PublisherEventCallbacks(matched=on_matched))
    message = dict_to_message(values, message_class)
    while command.running() and matched['count'] == 0:
        command.executor.spin_once(timeout_sec=0.1)
    if not command.running():
        return
    for _ in range(count):
        publisher.publish(message)
    publisher.wait_for_all_acked()
    print(f'published {count} on {topic}', flush=True)


def _receive(command: CommandNode, message_class: type, topic: str, count: int) -> None:
    received = {'count': 0}

    def on_message(message: Any) -> None:
        print(json.dumps(message_to_dict(message)), flush=True)
        received['count'] += 1

    def on_matched(info: Any) -> None:
        print(f'matched {info.current_count} publisher(s)', file=sys.stderr, flush=True)

    command.node.create_subscription(
        message_class, topic, on_message, reliable_qos(),
        event_callbacks=SubscriptionEventCallbacks(matched=on_matched))
    print(f'subscribed to {topic}', file=sys.stderr, flush=True)
    while command.running() and received['count'] < count:
        command.executor.spin_once(timeout_sec=0.1)


def main(args: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog='msg_probe', description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('mode', choices=('publish', 'receive'))
    parser.add_argument('type', help='message type, pkg/msg/Type')
    parser.add_argument('topic')
    parser.add_argument('values', nargs='?', default='{}', help='JSON field values (publish)')
    parser.add_argument('--count', type=int, default=1)
    parsed = parser.parse_args(rclpy.utilities.remove_ros_args(args if args is not None
                                                               else sys.argv)[1:])
    message_class = get_message_class(parsed.type)
    with command_node('msg_probe', args) as command:
        if parsed.mode == 'publish':
            _publish(command, message_class, parsed.topic, json.loads(parsed.values),
                     parsed.count)
        else:
            _receive(command, message_class, parsed.topic, parsed.count)
        return INTERRUPTED if command.stop.requested else 0


if __name__ == '__main__':
    sys.exit(main())
