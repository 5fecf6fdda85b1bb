"""``bifr bag``: record, play, info and recover rosbag2 bags (mcap or sqlite3)."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

from bifr_bench.bag.errors import BagError
from bifr_bench.bag.info import STORAGE_OF_SUFFIX, format_summary, summarize
from bifr_bench.bag.player import Player, PlayOptions
from bifr_bench.bag.recorder import Recorder, TopicSelection
from bifr_bench.bag.recover import recover
from bifr_bench.bag.typestore import bench_typestore
from bifr_bench.bag.writer import STORAGES, BagWriter
from bifr_bench.cli.errors import CliError, finite_float
from bifr_bench.stopping import StopRequest
from bifr_bench.topics import absolute

# rosbag2's default for ``--clock`` without a rate.
DEFAULT_CLOCK_HZ = 40.0


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``bag`` verbs to ``parser``."""
    verbs = parser.add_subparsers(dest='bag_verb', metavar='VERB', required=True)

    record = verbs.add_parser('record', help='record topics into a new bag',
                              description='Record topics into a new bag (rosbag2 format 9).')
    record.add_argument('topics', nargs='*', metavar='TOPIC', help='topics to record')
    record.add_argument('--topics', nargs='+', default=[], dest='topic_list', metavar='TOPIC',
                        help="topics to record (as Jazzy's ros2 bag record --topics)")
    record.add_argument('-a', '--all', '--all-topics', action='store_true', dest='all',
                        help='record every topic, also those that appear later (services '
                             'are not recorded)')
    record.add_argument('--include-hidden-topics', action='store_true',
                        help='with -a, also record hidden topics (/_name)')
    record.add_argument('-o', '--output', type=Path,
                        help='bag directory to create (default: rosbag2_YYYY_MM_DD-HH_MM_SS)')
    record.add_argument('-s', '--storage', choices=sorted(STORAGES), default='mcap',
                        help='storage format (default: mcap)')
    record.add_argument('-p', '--polling-interval', type=finite_float, default=100.0, metavar='MS',
                        help='ms between two looks at the graph for new topics (default: 100)')
    record.add_argument('--flush-interval', type=finite_float, default=1.0, metavar='S',
                        help='s between two flushes to disk: at most what a kill -9 loses '
                             '(default: 1)')
    record.set_defaults(run=run_record)

    play = verbs.add_parser('play', help='play a bag back',
                            description='Publish the messages of a bag with their recorded '
                                        'timing and QoS.')
    play.add_argument('bag', type=Path, help='bag directory')
    play.add_argument('-s', '--storage', choices=sorted(STORAGES),
                      help="the bag's storage (default: found from its files)")
    play.add_argument('-m', '--remap', '--remappings', nargs='+', default=[],
                      metavar='OLD:=NEW', help='publish topic OLD of the bag on NEW')
    play.add_argument('-r', '--rate', type=finite_float, default=1.0,
                      help='rate factor: 2 plays twice as fast (default: 1)')
    play.add_argument('-l', '--loop', action='store_true', help='play over and over')
    play.add_argument('--topics', nargs='+', default=[], metavar='TOPIC',
                      help='play only these topics')
    play.add_argument('--clock', type=finite_float, nargs='?', const=DEFAULT_CLOCK_HZ,
                      metavar='HZ',
                      help='publish the bag time on /clock at HZ '
                           f'(default without HZ: {DEFAULT_CLOCK_HZ:g})')
    play.add_argument('--wait-for-subscribers', type=int, default=0, metavar='N',
                      help='start once the played topics have N matching subscriptions in '
                           'all')
    play.add_argument('--wait-timeout', type=finite_float, default=PlayOptions.wait_timeout,
                      metavar='S', help='s to wait for those subscribers '
                      f'(default: {PlayOptions.wait_timeout:g})')
    play.set_defaults(run=run_play)

    info = verbs.add_parser('info', help='summarize a bag', description='Summarize a bag.')
    info.add_argument('bag', type=Path, help='bag directory, or one of its storage files')
    info.add_argument('-s', '--storage', choices=sorted(STORAGES),
                      help="the bag's storage (default: found from its files)")
    info.add_argument('-v', '--verbose', action='store_true',
                      help="also the services' request/response counts (bifr bags hold no "
                           'services: the same output)')
    info.set_defaults(run=run_info)

    rescue = verbs.add_parser(
        'recover', help='rebuild a complete bag from a killed recording',
        description='Write a complete bag from what a killed recording left on disk '
                    '(every flushed message); the broken bag is left untouched.')
    rescue.add_argument('bag', type=Path, help='the unfinished bag directory')
    rescue.add_argument('-o', '--output', type=Path,
                        help='the new bag (default: BAG_recovered)')
    rescue.add_argument('--dry-run', action='store_true',
                        help='only count what can be recovered; write nothing')
    rescue.set_defaults(run=run_recover)


def default_bag_name() -> Path:
    """``rosbag2_YYYY_MM_DD-HH_MM_SS``, the name ``ros2 bag record`` gives a bag."""
    return Path(time.strftime('rosbag2_%Y_%m_%d-%H_%M_%S'))


def run_record(args: argparse.Namespace) -> int:
    """Record until SIGINT or SIGTERM; the bag is complete and valid either way."""
    topics = [*args.topics, *args.topic_list]
    if not args.all and not topics:
        raise CliError('name the topics to record, or give -a to record all')
    if args.all and topics:
        raise CliError('give either topics or -a, not both')
    if args.flush_interval <= 0 or args.polling_interval <= 0:
        raise CliError('--flush-interval and --polling-interval must be positive')
    selection = TopicSelection(topics=tuple(absolute(t) for t in topics),
                               all_topics=args.all, include_hidden=args.include_hidden_topics)
    path: Path = args.output or default_bag_name()
    with StopRequest(interruptible=False) as stop:
        try:
            writer = BagWriter(path, args.storage, bench_typestore())
        except BagError as error:
            raise CliError(str(error)) from error
        rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
        node = Node('bifr_bag_record', start_parameter_services=False)
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        failure: str | None = None
        recorder: Recorder | None = None
        try:
            recorder = Recorder(node, writer, selection,
                                discovery_period=args.polling_interval / 1000.0,
                                flush_period=args.flush_interval)
            node.get_logger().info(f"Recording to '{path}' ({args.storage})")
            while not stop.requested and recorder.error is None:
                executor.spin_once(timeout_sec=0.1)
            recorder.stop()
            recorder.drain()
            if recorder.error is not None:
                failure = (f'recording stopped: {recorder.error}; the bag keeps the messages '
                           'written before')
        finally:
            if recorder is not None:
                recorder.destroy()
            try:
                writer.close()
            except BagError as error:
                failure = str(error)
            executor.shutdown()
            node.destroy_node()
            rclpy.try_shutdown()
    if failure is not None:
        raise CliError(failure)
    why = f' ({stop.signal_name})' if stop.signal_name else ''
    print(f'Recorded {writer.message_count} messages on {len(writer.counts)} topics to '
          f'{path}{why}', file=sys.stderr, flush=True)
    return 0


def _remappings(rules: list[str]) -> tuple[tuple[str, str], ...]:
    pairs = []
    for rule in rules:
        old, sep, new = rule.partition(':=')
        if not sep or not old or not new:
            raise CliError(f'--remap {rule}: give OLD:=NEW, e.g. /load_cell/wrench:=/lc/wrench')
        pairs.append((absolute(old), absolute(new)))
    return tuple(pairs)


def _check_storage(bag: Path, storage: str | None) -> None:
    """``-s``: the storage the user expects must be the bag's (bifr finds it by itself)."""
    if storage is None:
        return
    suffix = {name: ext for ext, name in STORAGE_OF_SUFFIX.items()}[storage]
    files = [bag] if bag.is_file() else list(bag.glob('*' + suffix)) if bag.is_dir() else []
    if bag.exists() and not any(f.suffix == suffix for f in files):
        raise CliError(f'{bag} is no {storage} bag (no *{suffix} file)')


def run_play(args: argparse.Namespace) -> int:
    """Play a bag to its end (or until SIGINT/SIGTERM, or forever with --loop)."""
    _check_storage(args.bag, args.storage)
    options = PlayOptions(remap=_remappings(args.remap),rate=args.rate, loop=args.loop,
                          topics=tuple(absolute(t) for t in args.topics),
                          clock_hz=args.clock, wait_for_subscribers=args.wait_for_subscribers,
                          wait_timeout=args.wait_timeout)
    with StopRequest() as stop:
        rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
        node = Node('bifr_bag_play')
        try:
            player = Player(node, args.bag, options)
            published = player.play(stop, on_start=lambda: node.get_logger().info(
                f"Playing '{args.bag}' at rate {args.rate:g}"))
        except BagError as error:
            raise CliError(str(error)) from error
        finally:
            node.destroy_node()
            rclpy.try_shutdown()
    why = f' (stopped by {stop.signal_name})' if stop.signal_name else ''
    print(f'Published {published} messages{why}', file=sys.stderr, flush=True)
    return 0


def run_info(args: argparse.Namespace) -> int:
    """Print a bag's summary."""
    _check_storage(args.bag, args.storage)
    try:
        print(format_summary(summarize(args.bag)))
    except BagError as error:
        raise CliError(str(error)) from error
    return 0


def run_recover(args: argparse.Namespace) -> int:
    """Rebuild a complete bag from an unfinished one."""
    try:
        recovery = recover(args.bag, args.output, dry_run=args.dry_run)
    except BagError as error:
        raise CliError(str(error)) from error
    total = sum(recovery.counts.values())
    print(f'Recoverable: {total} messages' if args.dry_run else
          f'Recovered {total} messages into {recovery.output}')
    for topic, count in sorted(recovery.counts.items()):
        print(f'  {topic}: {count}')
    if recovery.damaged_messages:
        print(f'  ({recovery.damaged_messages} damaged messages did not deserialize and were '
              'skipped)')
    if recovery.damaged_chunks:
        print(f'  ({recovery.damaged_chunks} damaged chunks of the storage file failed their '
              'checksum and were skipped)')
    if recovery.lost_bytes:
        print(f'  (the last {recovery.lost_bytes} bytes of the storage file held an unfinished '
              'chunk and were dropped)')
    return 0
