"""How much faster than real time the offline path runs: bag → estimator and model cores.

    tools/setup.sh && source tools/env.sh && python bench/bench_offline.py [BAG ...]

Default: the four sample bags in bags/. For each bag: its duration, the time to read its
sensor topics and run both cores on them (best of 3), and the ratio.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

from bifr_bench.bag.reader import open_bag
from bifr_bench.config import default_config_path, load_model_config
from bifr_bench.experiments.offline import replay_bag

ROOT = Path(__file__).resolve().parents[1]


def main(bags: list[str]) -> int:
    paths = [Path(b) for b in bags] or sorted((ROOT / 'bags').glob('*_[AB]'))
    print(f'{"bag":24} {"duration s":>10} {"offline s":>10} {"× real time":>12} {"cycles":>7}')
    for path in paths:
        setup, model = path.name.split('_')[:2]
        with open_bag(path) as reader:
            duration = reader.duration * 1e-9
        config = load_model_config(default_config_path(model))
        best = float('inf')
        for _ in range(3):
            start = time.perf_counter()
            run = replay_bag(path, config, setup)
            best = min(best, time.perf_counter() - start)
        print(f'{path.name:24} {duration:10.2f} {best:10.3f} {duration / best:12.1f} '
              f'{len(run.cycles):7d}')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
