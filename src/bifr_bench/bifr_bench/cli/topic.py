"""``bifr topic``: list, info, hz, echo and pub, like ``ros2 topic``."""

from __future__ import annotations

import argparse
import math
import time
from collections import deque
from typing import Any

import yaml
from rclpy.duration import Duration
from rclpy.topic_or_service_is_hidden import topic_or_service_is_hidden

from bifr_bench.bag.qos import bench_qos, subscription_qos
from bifr_bench.cli import echo
from bifr_bench.cli.errors import CliError, finite_float
from bifr_bench.cli.graph import (
    DEFAULT_SPIN_TIME,
    CommandNode,
    command_node,
    wait_for_publishers,
)
from bifr_bench.ros.messages import MessageTypeError, dict_to_message, get_message_class
from bifr_bench.topics import absolute


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``topic`` verbs to ``parser``."""
    verbs = parser.add_subparsers(dest='topic_verb', metavar='VERB', required=True)

    listing = verbs.add_parser('list', help='list the topics on the graph',
                               description='List the topics on the graph.')
    listing.add_argument('-t', '--show-types', action='store_true',
                         help='show each topic type')
    listing.add_argument('-c', '--count-topics', action='store_true',
                         help='print only the number of topics discovered')
    listing.add_argument('-v', '--verbose', action='store_true',
                         help='published and subscribed topics with their endpoint counts')
    listing.add_argument('--include-hidden-topics', action='store_true',
                         help='also list hidden topics (/_name)')
    listing.add_argument('--spin-time', type=finite_float, default=1.5, metavar='S',
                         help='s to spend discovering the graph (default: 1.5)')
    listing.set_defaults(run=run_list)

    info = verbs.add_parser('info', help="a topic's type and endpoints",
                            description="Print a topic's type and its publisher and "
                                        'subscription counts.')
    info.add_argument('topic')
    info.add_argument('-v', '--verbose', action='store_true',
                      help='print each endpoint: node, type hash, GID, QoS')
    info.add_argument('--spin-time', type=finite_float, default=DEFAULT_SPIN_TIME, metavar='S',
                      help='s to wait at most for the topic to appear '
                      f'(default: {DEFAULT_SPIN_TIME:g})')
    info.set_defaults(run=run_info)

    hz = verbs.add_parser('hz', help="a topic's publishing rate",
                          description='Print the rate a topic is received at, every second.')
    hz.add_argument('topic')
    hz.add_argument('-w', '--window', type=int, default=10000, metavar='N',
                    help='rate over the last N messages (default: 10000)')
    hz.add_argument('--wall-time', action='store_true',
                    help='rate by the wall clock: what bifr always does (it never reads '
                         '/clock), accepted as ros2 topic hz accepts it')
    hz.add_argument('--timeout', type=finite_float, default=DEFAULT_SPIN_TIME, metavar='S',
                    help='s to wait for a publisher of the topic; 0: forever '
                    f'(default: {DEFAULT_SPIN_TIME:g})')
    hz.set_defaults(run=run_hz)

    pub = verbs.add_parser('pub', help='publish a message, once or at a rate',
                           description='Publish a message given in YAML (or JSON), like '
                                       '`ros2 topic pub`; reliable, keep last 1000.')
    pub.add_argument('topic')
    pub.add_argument('type', help='message type, e.g. std_msgs/msg/String')
    pub.add_argument('values', nargs='?', default='{}',
                     help='field values in YAML, e.g. "{data: hello}" (default: {})')
    pub.add_argument('-r', '--rate', type=finite_float, default=1.0, metavar='HZ',
                     help='publishing rate, timer-paced; a late timer call catches up, so '
                          'the mean rate is exact (default: 1)')
    # -1 and -t exclude each other, as in ros2topic/verb/pub.py (Jazzy).
    count = pub.add_mutually_exclusive_group()
    count.add_argument('-1', '--once', action='store_true', help='publish one message and exit')
    count.add_argument('-t', '--times', type=int, default=0, metavar='N',
                       help='publish N messages, then exit (default: until Ctrl-C)')
    pub.add_argument('-w', '--wait-matching-subscriptions', type=int, default=None, metavar='N',
                     help='start publishing once N subscriptions matched (default: 1 with '
                          '-1/-t, else 0, as ros2 topic pub)')
    pub.add_argument('--timeout', type=finite_float, default=30.0, metavar='S',
                     help='s to wait for those subscriptions (default: 30)')
    pub.set_defaults(run=run_pub)

    echo_parser = verbs.add_parser('echo', help='print the messages of a topic (= bifr echo)',
                                   description='Print the messages of a topic.')
    echo.add_arguments(echo_parser)


# s the endpoint counts of a found topic must hold before `topic info` trusts them.
SETTLE = 0.5


def _discover(command: CommandNode, seconds: float) -> None:
    deadline = time.monotonic() + seconds
    while command.running() and (remaining := deadline - time.monotonic()) > 0:
        command.executor.spin_once(timeout_sec=min(remaining, 0.1))


def run_list(args: argparse.Namespace) -> int:
    """Print the topics (and types) the graph has after a discovery time.

    The layouts of ros2topic/verb/list.py (Jazzy): names (``-t``: ``name [types]``), the
    count alone (``-c``), or (``-v``) ``Published topics:`` and ``Subscribed topics:`` with
    `` * name [types] N publisher(s)`` lines.
    """
    with command_node('bifr_topic_list') as command:
        _discover(command, args.spin_time)
        if not command.running():
            return 0
        node = command.node
        topics = [(name, types) for name, types in sorted(node.get_topic_names_and_types())
                  if args.include_hidden_topics or not topic_or_service_is_hidden(name)]
        if args.count_topics:
            print(len(topics))
        elif args.verbose:
            for kind, count in (('Published', node.count_publishers),
                                ('Subscribed', node.count_subscribers)):
                print(f'\n{kind} topics:')
                noun = 'publisher' if kind == 'Published' else 'subscriber'
                for name, types in topics:
                    if n := count(name):
                        print(f' * {name} [{", ".join(types)}] {n} {noun}{"s" if n > 1 else ""}')
        else:
            for name, types in topics:
                print(f'{name} [{", ".join(types)}]' if args.show_types else name)
    return 0


def run_info(args: argparse.Namespace) -> int:
    """Print a topic's type, publisher count and subscription count (``-v``: each endpoint).

    Without a daemon, discovery is what this command waits for: it spins until the topic is
    on the graph and its endpoint counts have held for ``SETTLE`` s, at most ``--spin-time``
    s, instead of looking once after a fixed time (a loaded machine discovers late).
    """
    topic = absolute(args.topic)
    with command_node('bifr_topic_info') as command:
        node = command.node
        deadline = time.monotonic() + args.spin_time
        seen: tuple[int, int] | None = None
        settled_at = 0.0
        while command.running() and (now := time.monotonic()) < deadline:
            if dict(node.get_topic_names_and_types()).get(topic):
                counts = (node.count_publishers(topic), node.count_subscribers(topic))
                if counts != seen:
                    seen, settled_at = counts, now
                elif now - settled_at >= SETTLE:
                    break
            command.executor.spin_once(timeout_sec=0.05)
        if not command.running():
            return 0
        types = dict(node.get_topic_names_and_types()).get(topic)
        if not types:
            raise CliError(f'unknown topic {topic} (not seen within {args.spin_time:g} s)')
        # ros2topic/verb/info.py (Jazzy): with -v every line ends in a blank line, and each
        # endpoint prints as rclpy's TopicEndpointInfo prints itself.
        end = '\n\n' if args.verbose else '\n'
        print(f'Type: {types[0] if len(types) == 1 else types}', end=end)
        for kind, endpoints in (('Publisher', node.get_publishers_info_by_topic(topic)),
                                ('Subscription', node.get_subscriptions_info_by_topic(topic))):
            print(f'{kind} count: {len(endpoints)}', end=end)
            for endpoint in endpoints if args.verbose else ():
                print(endpoint, end=end)
    return 0


class RateMeter:
    """Receive times of a topic's last messages, and their rate statistics."""

    def __init__(self, window: int):
        self.times: deque[float] = deque(maxlen=window + 1)
        self.received = 0
        self._reported = 0

    def tick(self, *_: Any) -> None:
        """Record one message arriving now."""
        self.times.append(time.monotonic())
        self.received += 1

    def report(self) -> str | None:
        """``ros2 topic hz``'s two lines; None before two messages arrived or when none
        arrived since the last report."""
        fresh, self._reported = self.received > self._reported, self.received
        if len(self.times) < 2 or not fresh:
            return None
        stamps = list(self.times)
        gaps = [b - a for a, b in zip(stamps, stamps[1:], strict=False)]
        mean = sum(gaps) / len(gaps)
        std = math.sqrt(sum((g - mean) ** 2 for g in gaps) / len(gaps))
        return (f'average rate: {1.0 / mean:.3f}\n'
                f'\tmin: {min(gaps):.3f}s max: {max(gaps):.3f}s std dev: {std:.5f}s '
                f'window: {len(gaps)}')


def run_hz(args: argparse.Namespace) -> int:
    """Print the receive rate of a topic every second, until Ctrl-C."""
    if args.window < 1:
        raise CliError('--window must be at least 1')
    topic = absolute(args.topic)
    with command_node('bifr_topic_hz') as command:
        on_graph = wait_for_publishers(command, topic, args.timeout)
        if on_graph is None:
            return 0
        try:
            message_class = get_message_class(on_graph.type_name)
        except MessageTypeError as error:
            raise CliError(str(error)) from error
        meter = RateMeter(args.window)
        command.node.create_subscription(message_class, topic, meter.tick,
                                         subscription_qos(on_graph.offered), raw=True)

        def report() -> None:
            text = meter.report()
            print(text if text is not None else 'no new messages', flush=True)

        command.node.create_timer(1.0, report)
        while command.running():
            command.executor.spin_once(timeout_sec=0.1)
    return 0


def wait_count(times: int, wait: int | None) -> int:
    """How many subscriptions ``topic pub`` waits for before the first message.

    As ros2topic/verb/pub.py (ros2cli 0.32, Jazzy): ``-w`` when given, else 1 when a count is
    given (``-1``/``-t N``: a bounded run that would otherwise publish into the void), else 0.
    """
    return wait if wait is not None else int(times != 0)


def run_pub(args: argparse.Namespace) -> int:
    """Publish until the count is reached (then wait for the acknowledgements) or Ctrl-C."""
    if args.rate <= 0:
        raise CliError('--rate must be positive')
    if args.times < 0 or (args.wait_matching_subscriptions or 0) < 0:
        raise CliError('--times and --wait-matching-subscriptions must not be negative')
    times = 1 if args.once else args.times
    wanted = wait_count(times, args.wait_matching_subscriptions)
    topic = absolute(args.topic)
    try:
        message_class = get_message_class(args.type)
        values = yaml.safe_load(args.values)
        message = dict_to_message(values if values is not None else {}, message_class)
    except (MessageTypeError, yaml.YAMLError) as error:
        raise CliError(str(error)) from error
    except (ValueError, TypeError, AttributeError, AssertionError) as error:
        raise CliError(f'invalid values for {args.type}: {error}') from error
    with command_node('bifr_topic_pub') as command:
        publisher = command.node.create_publisher(message_class, topic, bench_qos())
        sent = {'count': 0}
        deadline = time.monotonic() + args.timeout
        while publisher.get_subscription_count() < wanted:
            if not command.running():
                return 0
            if time.monotonic() > deadline:
                raise CliError(f'{wanted} subscription(s) of '
                               f'{topic} did not match within {args.timeout:g} s')
            command.executor.spin_once(timeout_sec=0.02)
        start = time.monotonic()

        def publish() -> None:
            # Catch up when a timer call came late, so that the mean rate is exact.
            due = int((time.monotonic() - start) * args.rate) + 1
            if times:
                due = min(due, times)
            while sent['count'] < due:
                publisher.publish(message)
                sent['count'] += 1

        publish()
        command.node.create_timer(1.0 / args.rate, publish)
        while command.running() and not (times and sent['count'] >= times):
            command.executor.spin_once(timeout_sec=0.1)
        publisher.wait_for_all_acked(Duration(seconds=10))
        print(f'published {sent["count"]} on {topic}', flush=True)
    return 0
