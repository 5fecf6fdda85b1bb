"""bifr: the bench's command-line tool, in the conventions of the ros2 verbs.

    bifr launch [PKG] FILE [name:=value ...]   run an XML launch file
    bifr echo TOPIC [TYPE]                     print a topic's messages
    bifr topic list|info|hz|echo|pub           look at the graph's topics, publish
    bifr bag record|play|info|recover          rosbag2 bags (mcap, sqlite3)
    bifr view [TOPIC ...]                      live plots in Foxglove (WebSocket server)
    bifr experiments [--models A B]            the paper's test series, with its table
    bifr fit BAG                               fit the model to a fixed test's load cell
    bifr sweep -f F ...                        the tests over a list of frequencies
    bifr report BAG ...                        figures, change table, HTML page of bags
    bifr chart [--models A B]                  design chart of the compliant mount (offline)
    bifr strobe F                              enter the stroboscope's reading, Hz
"""

from __future__ import annotations

import argparse
import os
import sys

from bifr_bench.cli import (
    bag,
    chart,
    echo,
    experiments,
    fit,
    launch,
    report,
    strobe,
    sweep,
    topic,
    view,
)
from bifr_bench.cli.errors import CliError, OneLineParser
from bifr_bench.stopping import INTERRUPTED


def build_parser() -> argparse.ArgumentParser:
    """The parser of every verb."""
    parser = OneLineParser(prog='bifr', description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    commands = parser.add_subparsers(dest='command', metavar='COMMAND', required=True)
    launch.add_arguments(commands.add_parser(
        'launch', help='run an XML launch file', description='Run an XML launch file: one '
        'process per node, output prefixed by node name, clean shutdown on Ctrl-C/SIGTERM.'))
    echo.add_arguments(commands.add_parser(
        'echo', help="print a topic's messages", description="Print a topic's messages."))
    topic.add_arguments(commands.add_parser(
        'topic', help="look at the graph's topics", description="Look at the graph's topics."))
    bag.add_arguments(commands.add_parser(
        'bag', help='record, play, summarize and recover bags',
        description='Record, play, summarize and recover rosbag2 bags.'))
    view.add_arguments(commands.add_parser(
        'view', help='serve the topics to Foxglove for live plots',
        description="Serve the graph's topics over the Foxglove WebSocket protocol (ros2msg "
        'schemas, raw CDR), for live plots in the Foxglove app; see docs/foxglove_layout.json.'))
    experiments.add_arguments(commands.add_parser(
        'experiments', help="run the paper's experiment series",
        description='Run the fixed and oscillatory tests of each robot on the bench, record '
        "each to a bag, and print the results in the form of the paper's table."))
    fit.add_arguments(commands.add_parser(
        'fit', help="fit the model to a fixed test's load-cell thrust",
        description='Phase-average the steady cycles of a fixed-test bag, fit the model '
        'with the measured flapping angle, and write the YAML the model node loads '
        '(model_parameters:=FILE) with the comparison figure.'))
    sweep.add_arguments(commands.add_parser(
        'sweep', help='run the tests over a list of frequencies',
        description='Run fixed and oscillatory tests over a list of frequencies, one bag per '
        'run; runs whose bags exist are skipped unless --force.'))
    report.add_arguments(commands.add_parser(
        'report', help='figures, change table and HTML page from bags',
        description='Build the report of a set of bags: C_T vs f, Δv and r·φ̇ over the '
        'cycle, C_T0 and C_Tv over the cycle, the change table (Markdown, CSV) and one '
        'self-contained HTML page.'))
    chart.add_arguments(commands.add_parser(
        'chart', help='design chart of the compliant mount (offline, physics core)',
        description='Sweep the natural frequency of the compliant mount (f_n/f, '
        'log-spaced) for each robot with the physics core, faster than real time, and '
        'draw Δv/V_ref and the thrust change (C̄_Tv − C̄_T0)/C̄_T0 against f_n/f (PNG, CSV).'))
    strobe.add_arguments(commands.add_parser(
        'strobe', help="enter the stroboscope's reading (source:=manual)",
        description="Enter the frequency read off the stroboscope's display into the "
        'stroboscope node (source:=manual), which publishes it from then on.'))
    return parser


def main(args: list[str] | None = None) -> int:
    """Run one ``bifr`` command; return its exit status."""
    parser = build_parser()
    parsed, extra = parser.parse_known_args(sys.argv[1:] if args is None else args)
    if extra:
        # ``name:=value`` launch arguments may follow options (``bifr launch F -p a:=1``).
        if parsed.command != 'launch' or not all(':=' in word for word in extra):
            parser.error(f'unrecognized arguments: {" ".join(extra)}')
        parsed.words += extra
    verb = ' '.join(filter(None, (parsed.command, getattr(parsed, 'topic_verb', None),
                                  getattr(parsed, 'bag_verb', None))))
    try:
        return int(parsed.run(parsed))
    except CliError as error:
        print(f'bifr {verb}: error: {error}', file=sys.stderr, flush=True)
        return error.status
    except KeyboardInterrupt:
        return INTERRUPTED
    except BrokenPipeError:
        # The reader went away (`bifr bag info B | head`): not an error; keep Python from
        # complaining again when it flushes stdout at exit.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0


if __name__ == '__main__':
    sys.exit(main())
