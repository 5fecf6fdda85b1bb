"""Throughput of the estimator core: cost per sample of each stream, and of a whole run.

Run: ``python bench/bench_estimator.py [--duration S]`` (after ``source tools/env.sh``).
The synthetic bench of the estimator's tests (src/bifr_bench/test/estimation) is used.
Each stream is fed one sample at a time (``add_*``: a batch of one) and in the batches a
node takes at each 20 ms poll (``add_*_batch``); the load average is printed.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / 'src/bifr_bench/test/estimation'))

import estimation_signals as sig  # noqa: E402

from bifr_bench.estimation import Estimator, run_offline  # noqa: E402


def per_sample(label: str, feed, count: int) -> None:
    start = time.perf_counter()
    feed()
    elapsed = time.perf_counter() - start
    print(f'{label:<28} {count:>7} samples  {1e6 * elapsed / count:7.1f} µs/sample')


def batches(t, period: float = 0.02) -> list[slice]:
    """The rows of stamps ``t`` (s, increasing) taken at each poll of ``period`` s."""
    import numpy as np
    bounds = np.flatnonzero(np.diff(np.floor(t / period))) + 1
    edges = [0, *bounds.tolist(), t.size]
    return [slice(a, b) for a, b in zip(edges[:-1], edges[1:], strict=True)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument('--duration', type=float, default=10.0, help='s of bench time')
    duration = parser.parse_args().duration
    print(f'load average {os.getloadavg()[0]:.1f}')
    run = sig.oscillatory_run(duration=duration)
    settings = sig.settings()

    estimator = Estimator(settings)
    t, g = run.encoder
    per_sample('encoder (Δv)', lambda: [estimator.add_encoder(a, b) for a, b in
                                        zip(t.tolist(), g.tolist(), strict=True)], t.size)
    estimator = Estimator(settings)
    tl, f = run.load_cell
    per_sample('load cell', lambda: [estimator.add_load_cell(a, b) for a, b in
                                     zip(tl.tolist(), f.tolist(), strict=True)], tl.size)
    estimator = Estimator(settings)
    tm, positions, visible = run.markers
    ids = [1, 2, 3, 4, 5, 6]
    per_sample('markers (γ, φ, segmentation)',
               lambda: [estimator.add_markers(tm[k], ids, positions[k], visible[k])
                        for k in range(tm.size)], tm.size)
    estimator = Estimator(settings)
    per_sample('encoder, 20 ms batches', lambda: [estimator.add_encoder_batch(t[b], g[b])
                                                  for b in batches(t)], t.size)
    estimator = Estimator(settings)
    per_sample('load cell, 20 ms batches', lambda: [estimator.add_load_cell_batch(tl[b], f[b])
                                                    for b in batches(tl)], tl.size)
    estimator = Estimator(settings)
    per_sample('markers, 20 ms batches',
               lambda: [estimator.add_markers_batch(tm[b], positions[b], visible[b])
                        for b in batches(tm)], tm.size)

    start = time.perf_counter()
    outputs = run_offline(settings, encoder=run.encoder, load_cell=run.load_cell,
                          markers=run.markers, stroboscope=run.stroboscope)
    elapsed = time.perf_counter() - start
    cycles = sum(len(o.cycles) for o in outputs)
    print(f'run_offline, all streams: {duration:.0f} s of bench time in {elapsed:.2f} s '
          f'({100 * elapsed / duration:.1f} % of one core live), {cycles} cycles')


if __name__ == '__main__':
    main()
