"""Times of the analysis tools on the sample bags: `bifr fit` and `bifr report`.

    source tools/env.sh && python bench/bench_report.py [--repeats N]

Prints wall and CPU time (this process) of fitting the model to each fixed-test bag (the
command's defaults: 4 starts, the load cell's response undone) and of building the report
of the four sample bags (goal: under 30 s), with the machine's load average.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

from bifr_model.config import read_section

from bifr_bench.analysis.fitting import fit_bag
from bifr_bench.analysis.load_cell_response import load_cell_settings
from bifr_bench.analysis.report import build_report
from bifr_bench.analysis.robots import config_path, robot_config

BAGS = Path(__file__).resolve().parents[1] / 'bags'


def timed(action):  # noqa: ANN001, ANN201
    wall, cpu = time.perf_counter(), time.process_time()
    value = action()
    return value, time.perf_counter() - wall, time.process_time() - cpu


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--repeats', type=int, default=2)
    args = parser.parse_args()
    print(f'load average before: {" ".join(f"{x:.1f}" for x in os.getloadavg())}')
    for model in 'AB':
        config = robot_config(model)
        cell = load_cell_settings(read_section(config_path(model), 'sensors')['load_cell'])
        best = None
        for _ in range(args.repeats):
            fit, wall, cpu = timed(lambda model=model, config=config, cell=cell: fit_bag(
                BAGS / f'fixed_{model}', config, load_cell=cell))
            best = (wall, cpu) if best is None or cpu < best[1] else best
        print(f'fit from bags/fixed_{model}: {best[0]:.2f} s wall, {best[1]:.2f} s CPU '
              f'(best of {args.repeats}), R² = {fit.result.r_squared:.6f}, '
              f'{fit.result.evaluations} model evaluations, {fit.average.count} cycles')
    bags = [BAGS / n for n in ('fixed_A', 'oscillatory_A', 'fixed_B', 'oscillatory_B')]
    best = None
    for _ in range(args.repeats):
        with tempfile.TemporaryDirectory() as directory:
            report, wall, cpu = timed(lambda: build_report(bags, Path(directory)))
        best = (wall, cpu) if best is None or cpu < best[1] else best
    print(f'report of the 4 sample bags ({len(report.figures)} figures, HTML, tables): '
          f'{best[0]:.2f} s wall, {best[1]:.2f} s CPU (best of {args.repeats}; goal < 30 s)')
    print(f'load average after: {" ".join(f"{x:.1f}" for x in os.getloadavg())}')


if __name__ == '__main__':
    main()
