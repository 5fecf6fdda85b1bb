"""``bifr report BAG...``: figures, change table and an HTML page from a set of bags."""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from bifr_model.variants import VARIANTS

from bifr_bench.analysis.errors import AnalysisError
from bifr_bench.analysis.robots import PAPER_STATIONS
from bifr_bench.cli.errors import CliError


def _listed(values: tuple[float, ...]) -> str:
    return ' '.join(f'{v:g}' for v in values)


def _fraction(text: str) -> float:
    value = float(text)
    if not 0.0 < value <= 1.0:
        raise argparse.ArgumentTypeError(f'{text}: a station is a fraction r/R in (0, 1]')
    return value


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``report`` to ``parser``."""
    parser.add_argument('bags', type=Path, nargs='+', metavar='BAG',
                        help='bags of tests (any mix of robots, setups and frequencies)')
    parser.add_argument('-o', '--output', type=Path,
                        help='directory of the report (default: output/report_DATE_TIME)')
    parser.add_argument('--stations-a', type=_fraction, nargs='+',
                        default=list(PAPER_STATIONS['A']), metavar='R_FRACTION',
                        help='spanwise stations r/R of Model A in the Δv vs r·φ̇ figure '
                        f"(default: {_listed(PAPER_STATIONS['A'])}, the paper's)")
    parser.add_argument('--stations-b', type=_fraction, nargs='+',
                        default=list(PAPER_STATIONS['B']), metavar='R_FRACTION',
                        help=f"stations of Model B (default: {_listed(PAPER_STATIONS['B'])})")
    parser.add_argument('--frequency', type=float,
                        help='f of the per-cycle figures, Hz (default: the tests nearest 6 Hz)')
    parser.add_argument('--cycles', type=int,
                        help="each test's mean over its first N steady cycles (default: the "
                        'last running mean in the bag)')
    parser.add_argument('--config', action='append', metavar='MODEL=FILE',
                        help='robot configuration of MODEL (default: the installed one); '
                        'repeatable')
    parser.add_argument('--variants', action='store_true',
                        help="add the table of the model variants fitted to each robot's "
                        "fixed test, with their predicted change for the oscillatory test's "
                        'Δv (minutes: every variant is fitted; docs/report.md)')
    parser.add_argument('--variant', action='append', choices=list(VARIANTS), metavar='NAME',
                        help='only this variant in that table (repeatable; implies '
                        '--variants): ' + ', '.join(VARIANTS))
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Build the report and print where it is."""
    from bifr_bench.analysis.report import ReportOptions, build_report
    from bifr_bench.analysis.robots import parse_config_overrides

    if args.cycles is not None and args.cycles < 1:
        raise CliError(f'--cycles {args.cycles}: at least 1')
    output = args.output or Path('output') / time.strftime('report_%Y-%m-%d_%H-%M-%S')
    try:
        options = ReportOptions(stations={'A': tuple(args.stations_a),
                                          'B': tuple(args.stations_b)},
                                frequency=args.frequency, steady_cycles=args.cycles,
                                configs=parse_config_overrides(args.config),
                                variants=tuple(args.variant or ()) if args.variants
                                or args.variant else None)
        report = build_report(args.bags, output, options, progress=print)
    except AnalysisError as error:
        raise CliError(str(error)) from error
    print(f'\n{report.table}\n')
    print(f'table: {report.markdown} and {report.csv}')
    if report.variants is not None:
        print(f'\n{report.variants.read_text(encoding="utf-8")}')
        print(f'variants: {report.variants} and {report.variants.with_suffix(".csv")}')
    print(f'report: {report.html.resolve()} ({len(report.figures)} figures, built in '
          f'{report.seconds:.1f} s)')
    return 0
