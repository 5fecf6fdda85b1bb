"""Step cost of the virtual bench (bifr_model.bench_physics.Bench) against real time.

Run:  source tools/env.sh && python bench/bench_physics.py

The bench_sim node advances the bench at 1 kHz (dt = 1 ms), in batches; this prints the
cost per step for several batch sizes and both setups, as a fraction of real time, and the
step convergence of the pendulum (mean angle γ₀ and vibration amplitude for dt, dt/2).
"""

from __future__ import annotations

import os
import sys
import time

import numpy as np

from bifr_model.bench_physics import Bench
from bifr_model.config import default_config


def _cost(model: str, setup: str, batch: int, seconds: float = 4.0, dt: float = 1e-3) -> float:
    bench = Bench(default_config(model), setup, dt=dt)
    steps = int(seconds / dt)
    start = time.perf_counter()
    for _ in range(steps // batch):
        bench.advance(batch)
    return (time.perf_counter() - start) / (steps // batch * batch)


def _steady(model: str, steps_per_cycle: int) -> tuple[float, float]:
    config = default_config(model)
    f = config.bench.flapping_frequency
    bench = Bench(config, 'oscillatory', dt=1.0 / (f * steps_per_cycle))
    bench.advance(steps_per_cycle * int(14 * f))
    gamma = bench.advance(steps_per_cycle * 6).pendulum_angle
    return float(gamma.mean()), float(np.sqrt(2.0) * gamma.std())


def main() -> None:
    print('bifr_model bench physics —', ' '.join(sys.argv))
    print(f'{os.cpu_count()} cpus, OPENBLAS_CORETYPE={os.environ.get("OPENBLAS_CORETYPE", "")!r}')
    print('reproduce: source tools/env.sh && python bench/bench_physics.py\n')
    print('step cost at dt = 1 ms (50 blade elements, default configurations)')
    for model in ('A', 'B'):
        for setup in ('fixed', 'oscillatory'):
            for batch in (1, 10, 100):
                cost = _cost(model, setup, batch)
                print(f'  model {model} {setup:11s} advance({batch:3d}): {cost * 1e6:6.1f} us/step'
                      f' = {cost / 1e-3:6.1%} of real time')
    print('\nstep convergence of the pendulum (6 Hz, after 14 s)')
    for model in ('A', 'B'):
        rows = [(n, *_steady(model, n)) for n in (167, 334, 668)]
        for n, gamma0, amplitude in rows:
            print(f'  model {model} dt = tau/{n:3d} = {1 / (6 * n) * 1e3:5.3f} ms: '
                  f'gamma0 = {np.degrees(gamma0):.7f} deg, '
                  f'vibration amplitude (sqrt2·rms) = {np.degrees(amplitude):.7f} deg')
        (_, g1, a1), (_, g2, a2), _ = rows
        print(f'    halving dt from tau/167: gamma0 changes {abs(g2 / g1 - 1):.1e}, '
              f'amplitude {abs(a2 / a1 - 1):.1e} (relative)')


if __name__ == '__main__':
    main()
