"""``bifr sweep``: fixed and oscillatory tests over a list of frequencies, one bag per run."""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from bifr_model.bench_physics import SETUPS

from bifr_bench.analysis.errors import AnalysisError
from bifr_bench.cli.errors import CliError
from bifr_bench.cli.experiments import add_series_arguments
from bifr_bench.experiments.series import (
    RUN_TIMEOUT,
    ExperimentError,
    check_run_arguments,
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``sweep`` to ``parser``."""
    parser.add_argument('-f', '--frequencies', type=float, nargs='+', required=True,
                        metavar='F', help='flapping frequencies, Hz (e.g. 5 6 7 8)')
    add_series_arguments(parser, launch_example='source:=csv ...')
    parser.add_argument('--setups', nargs='+', default=list(SETUPS),
                        choices=SETUPS, help='tests (default: both)')
    parser.add_argument('-o', '--output', type=Path, default=Path('output') / 'sweep',
                        help='sweep directory: bags/, logs/, summary.md, report/ (default: '
                        'output/sweep)')
    parser.add_argument('--force', action='store_true',
                        help='rerun the runs whose bags exist (default: skip them)')
    parser.add_argument('--timeout', type=float, default=RUN_TIMEOUT,
                        help='seconds a run may take to reach its cycles '
                        f'(default: {RUN_TIMEOUT:g})')
    parser.add_argument('--no-report', action='store_true',
                        help='do not build SWEEP_DIR/report from the bags at the end')
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Run the sweep, print the summary table; exit 1 when a run failed."""
    from bifr_bench.analysis.report import ReportOptions, build_report
    from bifr_bench.analysis.sweep import plan_sweep, run_sweep, summary_table
    from bifr_bench.experiments.series import run_experiment

    try:
        check_run_arguments(args.cycles, args.launch_arguments)
    except ExperimentError as error:
        raise CliError(str(error)) from error
    try:
        runs = plan_sweep(args.output, args.frequencies, args.models, args.setups,
                          args.cycles, tuple(args.launch_arguments))
    except AnalysisError as error:
        raise CliError(str(error)) from error
    args.output.mkdir(parents=True, exist_ok=True)
    os.environ.setdefault('ROS_LOG_DIR', str(args.output / 'logs' / 'ros'))
    outcomes = run_sweep(
        runs, lambda plan, progress: run_experiment(plan, progress, timeout=args.timeout),
        force=args.force, progress=lambda line: print(line, flush=True))
    table = summary_table(outcomes)
    (args.output / 'summary.md').write_text(table + '\n', encoding='utf-8')
    print(f'\nSweep of {len(outcomes)} runs:\n\n{table}\n\nsummary: {args.output / "summary.md"}')
    bags = [o.run.plan.bag for o in outcomes if o.result is not None]
    if bags and not args.no_report:
        try:
            report = build_report(bags, args.output / 'report',
                                  ReportOptions(steady_cycles=args.cycles))
        except AnalysisError as error:
            raise CliError(f'the report failed: {error}') from error
        print(f'report: {report.html}')
    failed = [o for o in outcomes if o.status == 'failed']
    if failed:
        print(f'{len(failed)} of {len(outcomes)} runs failed (see the table and logs/); '
              'running the sweep again repeats the runs without a bag, --force all of them')
        return 1
    return 0
