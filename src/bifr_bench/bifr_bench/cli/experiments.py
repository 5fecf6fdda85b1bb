"""``bifr experiments``: the paper's experiment series on the bench, with its results table."""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from bifr_bench.bag.errors import BagError
from bifr_bench.cli.errors import BadEnvironment, CliError
from bifr_bench.config import ROBOT_MODELS
from bifr_bench.experiments.results import ModelComparison, ResultError, results_table
from bifr_bench.experiments.series import (
    STEADY_CYCLES,
    ExperimentError,
    check_run_arguments,
    default_output_directory,
    plan_series,
    run_experiment,
)
from bifr_bench.network import NetworkSettingsError, network_settings


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``experiments`` to ``parser``."""
    add_series_arguments(parser, launch_example='frequency:=8.0')
    parser.add_argument('-o', '--output', type=Path,
                        help='directory for the bags, logs and table (default: '
                        'output/experiments_DATE_TIME)')
    parser.set_defaults(run=run)


def add_series_arguments(parser: argparse.ArgumentParser, launch_example: str) -> None:
    """Add the options every series of tests shares (``experiments``, ``sweep``): the
    robots, the steady cycles per test and the launch arguments (``launch_example`` in the
    help)."""
    parser.add_argument('--models', nargs='+', default=list(ROBOT_MODELS), choices=ROBOT_MODELS,
                        help=f'robots to test (default: {" ".join(ROBOT_MODELS)})')
    parser.add_argument('--cycles', type=int, default=STEADY_CYCLES,
                        help='steady flapping cycles measured per test '
                        f'(default: {STEADY_CYCLES})')
    parser.add_argument('launch_arguments', nargs='*', metavar='name:=value',
                        help=f'passed to every launch file, e.g. {launch_example}')


def run(args: argparse.Namespace) -> int:
    """Run the fixed and oscillatory tests of each model and print the table."""
    try:
        check_run_arguments(args.cycles, args.launch_arguments)
    except ExperimentError as error:
        raise CliError(str(error)) from error
    try:
        # Every test runs in the user's ROS domain, discovery range and static peers.
        network = network_settings(os.environ)
    except NetworkSettingsError as error:
        raise BadEnvironment(str(error)) from error
    output = args.output or default_output_directory(Path('output'))
    if output.exists() and any(output.iterdir()):
        raise CliError(f'{output} exists and is not empty; bifr never overwrites a bag')
    output.mkdir(parents=True, exist_ok=True)
    os.environ.setdefault('ROS_LOG_DIR', str(output / 'logs' / 'ros'))
    print(network.describe(), flush=True)
    plans = plan_series(output, tuple(args.models), steady_cycles=args.cycles,
                        launch_arguments=tuple(args.launch_arguments))
    results = {}
    for number, plan in enumerate(plans, start=1):
        print(f'[{number}/{len(plans)}] {plan.setup} test of Model {plan.robot_model} '
              f'-> {plan.bag}', flush=True)
        try:
            results[plan.robot_model, plan.setup] = run_experiment(
                plan, progress=lambda line: print(line, flush=True))
        except (ExperimentError, ResultError, BagError) as error:
            raise CliError(str(error)) from error
        result = results[plan.robot_model, plan.setup]
        print(f'  done: T = {1e3 * result.thrust:.4f} ± {1e3 * result.thrust_uncertainty:.4f} mN '
              f'(statistical {1e3 * result.thrust_statistical_uncertainty:.4f}), C_T = '
              f'{result.thrust_coefficient:.5f} ± {result.thrust_coefficient_uncertainty:.5f} '
              f'over {result.cycle_count} cycles at {result.flapping_frequency:.3f} Hz, '
              f'seed {result.seed}', flush=True)
    rows = [ModelComparison(model, results[model, 'fixed'], results[model, 'oscillatory'])
            for model in args.models]
    table = results_table(rows)
    report = _build_report([plan.bag for plan in plans], output / 'report', args.cycles)
    (output / 'results.md').write_text(
        table + '\n\nReport (figures, change table): [report/report.html](report/report.html)\n')
    print('\nMean thrust coefficient, fixed (load cell) vs oscillatory (pendulum) test:\n')
    print(table)
    print(f'\nbags: {output / "bags"}\nlogs: {output / "logs"}\ntable: {output / "results.md"}')
    print(f'report: {report.resolve()}')
    return 0


def _build_report(bags: list[Path], output: Path, cycles: int) -> Path:
    """``bifr report`` of the series' bags (means over the tests' target cycles)."""
    from bifr_bench.analysis.errors import AnalysisError
    from bifr_bench.analysis.report import ReportOptions, build_report

    try:
        return build_report(bags, output, ReportOptions(steady_cycles=cycles)).html
    except AnalysisError as error:
        raise CliError(f'the report failed: {error}') from error
