"""How much faster than real time the offline path runs: bag → estimator and model cores.

    tools/setup.sh && source tools/env.sh && python bench/bench_offline.py [BAG ...]

Default: the four sample bags in bags/. For each bag: its duration, the time to read its
sensor topics and run both cores on them (best of 3), and the ratio (goal: >= 100x), for
the bulk path (raw records decoded with numpy, the default) and, measured in the same run,
the message-by-message path it equals bit for bit; then the model node's per-cycle
computation as a fraction of the flapping period. The load average is printed: the times
are wall times of this process, and for the bulk path its CPU time too (best of 3 each),
which a machine shared with other work inflates less.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

import numpy as np

from bifr_bench.bag.reader import open_bag
from bifr_bench.config import bench_config_path, load_model_config
from bifr_bench.experiments.offline import replay_bag
from bifr_bench.ros.model_io import prediction_message

ROOT = Path(__file__).resolve().parents[1]


def main(bags: list[str]) -> int:
    paths = [Path(b) for b in bags] or sorted((ROOT / 'bags').glob('*_[AB]'))
    model_cost: dict[str, np.ndarray] = {}
    print(f'load average {os.getloadavg()[0]:.1f}')
    print(f'{"bag":24} {"duration s":>10} {"bulk s":>8} {"× real time":>12} '
          f'{"bulk CPU s":>10} {"× (CPU)":>8} '
          f'{"per message s":>14} {"× real time":>12} {"cycles":>7}  (goal >= 100x)')
    for path in paths:
        setup, model = path.name.split('_')[:2]
        with open_bag(path) as reader:
            duration = reader.duration * 1e-9
        config = load_model_config(bench_config_path(model))
        best = {True: float('inf'), False: float('inf')}
        cpu = float('inf')
        for _ in range(3):
            for bulk in best:
                start, start_cpu = time.perf_counter(), time.process_time()
                run = replay_bag(path, config, setup, bulk=bulk)
                best[bulk] = min(best[bulk], time.perf_counter() - start)
                if bulk:
                    cpu = min(cpu, time.process_time() - start_cpu)
        print(f'{path.name:24} {duration:10.2f} {best[True]:8.3f} '
              f'{duration / best[True]:12.1f} {cpu:10.3f} {duration / cpu:8.1f} '
              f'{best[False]:14.3f} {duration / best[False]:12.1f} {len(run.cycles):7d}')
        fractions = []
        for cycle in run.cycles:
            if cycle.steady:
                start = time.perf_counter()
                prediction_message(config, cycle, 10)
                fractions.append((time.perf_counter() - start) / cycle.period)
        if fractions:
            model_cost[path.name] = np.percentile(fractions, [50, 99, 100]) * 100
    print("\nthe model node's per-cycle computation (prediction_message) as % of the period:")
    for name, (p50, p99, worst) in model_cost.items():
        print(f'{name:24} p50 {p50:.2f} %   p99 {p99:.2f} %   max {worst:.2f} %')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
