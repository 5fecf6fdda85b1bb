"""``bifr chart``: the design chart of the compliant mount, computed offline.

The physics core (bifr_model.design_chart) simulates the oscillatory test of each robot for
mounts whose compliant mode sits at f_n = (f_n/f)·f, log-spaced, and the model gives the
thrust change with the simulated Δv. No ROS graph runs: it is faster than real time.
"""

from __future__ import annotations

import argparse
import csv
import time
from pathlib import Path

from bifr_bench.analysis.errors import AnalysisError
from bifr_bench.cli.errors import CliError
from bifr_bench.config import ROBOT_MODELS


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``chart`` to ``parser``."""
    parser.add_argument('--models', nargs='+', default=list(ROBOT_MODELS), choices=ROBOT_MODELS,
                        help=f'robots (default: {" ".join(ROBOT_MODELS)})')
    parser.add_argument('--low', type=float, default=0.3,
                        help='lowest f_n/f (default: 0.3)')
    parser.add_argument('--high', type=float, default=4.0,
                        help='highest f_n/f (default: 4)')
    parser.add_argument('--points', type=int, default=20,
                        help='log-spaced ratios between them (default: 20)')
    parser.add_argument('--samples', type=int, default=128,
                        help='time steps per flapping cycle (default: 128)')
    parser.add_argument('--config', action='append', metavar='MODEL=FILE',
                        help='robot configuration of MODEL (default: the installed one, '
                        'whose compliant mount is varied); repeatable')
    parser.add_argument('-o', '--output', type=Path, default=Path('output') / 'mount_chart',
                        help='directory of mount_chart.png and mount_chart.csv (default: '
                        'output/mount_chart)')
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Compute the chart, write PNG and CSV, print the table and the time it took."""
    import numpy as np
    from bifr_model.design_chart import CSV_COLUMNS, log_ratios, mount_chart
    from bifr_model.errors import BifrModelError
    from bifr_model.mount import compliant_frequency

    from bifr_bench.analysis.figures import MountChartSeries, mount_chart_figure, save_png
    from bifr_bench.analysis.robots import parse_config_overrides, robot_config

    start = time.perf_counter()
    try:
        ratios = log_ratios(args.low, args.high, args.points)
        overrides = parse_config_overrides(args.config)
        configs = {model: robot_config(model, overrides) for model in args.models}
    except (AnalysisError, BifrModelError) as error:
        raise CliError(str(error)) from error
    if not 16 <= args.samples <= 4096:
        raise CliError(f'--samples {args.samples}: allowed 16 to 4096')
    frequencies = {config.bench.flapping_frequency for config in configs.values()}
    if len(frequencies) != 1:
        raise CliError(f'the robots run at different frequencies {sorted(frequencies)}: '
                       f'chart them one at a time (--models)')
    rows, series = [], []
    for model, config in configs.items():
        try:
            points = mount_chart(config, ratios, samples=args.samples)
            preset = compliant_frequency(config) / config.bench.flapping_frequency
        except BifrModelError as error:
            raise CliError(f'Model {model}: {error}') from error
        rows += points
        series.append(MountChartSeries(
            model, np.array([p.frequency_ratio for p in points]),
            np.array([p.delta_v_over_v_ref for p in points]),
            np.array([p.relative_change for p in points]), preset))
        print(f'Model {model} ({config.bench.mount} mount, preset f_n/f = {preset:.3f})',
              flush=True)
        print('   f_n/f    f_n [Hz]   k [N/m]   Δv/V_ref   ΔC̄_T [%]   q [mm]')
        for p in points:
            print(f'  {p.frequency_ratio:6.3f}  {p.natural_frequency:8.3f}  '
                  f'{p.stiffness:8.4g}  {p.delta_v_over_v_ref:9.4f}  '
                  f'{100 * p.relative_change:+9.3f}  {1e3 * p.deflection_amplitude:7.2f}',
                  flush=True)
    args.output.mkdir(parents=True, exist_ok=True)
    csv_path = args.output / 'mount_chart.csv'
    with csv_path.open('w', newline='', encoding='utf-8') as handle:
        writer = csv.writer(handle)
        writer.writerow(CSV_COLUMNS)
        writer.writerows(p.csv_row() for p in rows)
    png_path = args.output / 'mount_chart.png'
    save_png(mount_chart_figure(series, frequencies.pop()), png_path)
    print(f'\nchart: {png_path} and {csv_path} ({len(rows)} mounts in '
          f'{time.perf_counter() - start:.1f} s)')
    return 0
