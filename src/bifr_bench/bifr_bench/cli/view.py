"""``bifr view``: serve the graph's topics to Foxglove (live plots while a test runs)."""

from __future__ import annotations

import argparse
import sys

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

from bifr_bench.bag.recorder import Recorder, TopicSelection
from bifr_bench.bag.typestore import bench_typestore
from bifr_bench.cli.errors import CliError, finite_float
from bifr_bench.stopping import StopRequest
from bifr_bench.topics import absolute
from bifr_bench.view import DEFAULT_PORT, FoxgloveSink, start_server


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``view`` to ``parser``."""
    parser.add_argument('topics', nargs='*', metavar='TOPIC',
                        help='topics to serve (default: every topic, also those that appear '
                             'later)')
    parser.add_argument('--host', default='127.0.0.1',
                        help='address to listen on (default: 127.0.0.1; 0.0.0.0 for another '
                             'machine)')
    parser.add_argument('--port', type=int, default=DEFAULT_PORT,
                        help=f'WebSocket port; 0: any free one (default: {DEFAULT_PORT})')
    parser.add_argument('--include-hidden-topics', action='store_true',
                        help='also serve hidden topics (/_name)')
    parser.add_argument('-p', '--polling-interval', type=finite_float, default=100.0,
                        metavar='MS', help='ms between two looks at the graph (default: 100)')
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Serve until Ctrl-C or SIGTERM."""
    if not 0 <= args.port <= 65535:
        raise CliError(f'--port {args.port}: give 0 to 65535')
    if args.polling_interval <= 0:
        raise CliError('--polling-interval must be positive')
    selection = TopicSelection(topics=tuple(absolute(t) for t in args.topics),
                               all_topics=not args.topics,
                               include_hidden=args.include_hidden_topics)
    with StopRequest() as stop:
        try:
            server, context = start_server(args.host, args.port)
        except Exception as error:  # the SDK raises its own errors for a taken port
            raise CliError(f'cannot serve on {args.host}:{args.port}: {error}') from error
        print(f'Foxglove live view on ws://{args.host}:{server.port} (Foxglove: Open '
              'connection, Foxglove WebSocket)', file=sys.stderr, flush=True)
        sink = FoxgloveSink(bench_typestore(), context)
        rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
        node = Node('bifr_view', start_parameter_services=False)
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        recorder: Recorder | None = None
        try:
            recorder = Recorder(node, sink, selection,
                                discovery_period=args.polling_interval / 1000.0,
                                flush_period=3600.0)
            while not stop.requested:
                executor.spin_once(timeout_sec=0.1)
            recorder.stop()
        finally:
            if recorder is not None:
                recorder.destroy()
            sink.close()
            server.stop()
            executor.shutdown()
            node.destroy_node()
            rclpy.try_shutdown()
    return 0
