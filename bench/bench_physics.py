"""Step cost of the virtual bench (bifr_model.bench_physics.Bench) against real time.

Run:  source tools/env.sh && python bench/bench_physics.py

The bench_sim node advances the bench at 1 kHz (dt = 1 ms), in batches; this prints the
cost per step for several batch sizes, both setups and, on the pendulum, both mounts (the
shipped compliant preset and the rigid one), as a fraction of real time (CPU time of the
process, so that other load on the machine does not count; the wall time is printed next
to it; goal < 10 %), and the step convergence of the pendulum (mean angle γ₀ and
vibration amplitude for dt, dt/2, dt/4) on both mounts.
"""

from __future__ import annotations

import os
import sys
import time

import numpy as np
from bifr_model.bench_physics import Bench
from bifr_model.config import default_config


def _cost(model: str, setup: str, batch: int, steps: int = 2000, repeats: int = 5,
          dt: float = 1e-3, mount: str | None = None) -> tuple[float, float]:
    """Best per-step cost over repeats: (CPU time, wall time), after a 3 s warm run."""
    best_cpu = best_wall = float('inf')
    for _ in range(repeats):
        bench = Bench(default_config(model), setup, dt=dt, mount=mount)
        bench.advance(3000)
        cpu, wall = time.process_time(), time.perf_counter()
        for _ in range(steps // batch):
            bench.advance(batch)
        count = steps // batch * batch
        best_cpu = min(best_cpu, (time.process_time() - cpu) / count)
        best_wall = min(best_wall, (time.perf_counter() - wall) / count)
    return best_cpu, best_wall


def _steady(model: str, steps_per_cycle: int, mount: str | None = None
            ) -> tuple[float, float]:
    config = default_config(model)
    f = config.bench.flapping_frequency
    bench = Bench(config, 'oscillatory', dt=1.0 / (f * steps_per_cycle), mount=mount)
    bench.advance(steps_per_cycle * int(14 * f))
    gamma = bench.advance(steps_per_cycle * 6).pendulum_angle
    return float(gamma.mean()), float(np.sqrt(2.0) * gamma.std())


def main() -> None:
    print('bifr_model bench physics —', ' '.join(sys.argv))
    print(f'{os.cpu_count()} cpus, OPENBLAS_CORETYPE={os.environ.get("OPENBLAS_CORETYPE", "")!r}, '
          f'load average {os.getloadavg()[0]:.2f}')
    print('reproduce: source tools/env.sh && python bench/bench_physics.py\n')
    print('step cost at dt = 1 ms (50 blade elements, default configurations; best of 5 runs '
          'of 2000 steps; CPU time of this process, then wall time)')
    cases = [('fixed', None), ('oscillatory', 'rigid'), ('oscillatory', None)]
    for model in ('A', 'B'):
        mount = default_config(model).bench.mount
        for setup, override in cases:
            name = setup if setup == 'fixed' else f'{setup} {override or mount}'
            for batch in (1, 10, 100):
                cpu, wall = _cost(model, setup, batch, mount=override)
                print(f'  model {model} {name:18s} advance({batch:3d}): {cpu * 1e6:6.1f} '
                      f'us/step = {cpu / 1e-3:5.1%} of real time   (wall {wall * 1e6:6.1f} us)')
    bench = Bench(default_config('B'), 'oscillatory', dt=1e-3)
    spikes = []
    for block in range(8):
        start = time.perf_counter()
        bench._blocks.compute(block)
        spikes.append(time.perf_counter() - start)
    print(f'  included above: the kinematics and thrust terms of the next 256 steps, '
          f'precomputed in one go: {min(spikes) * 1e3:.1f} ms (median '
          f'{np.median(spikes) * 1e3:.1f} ms) once every 256 steps')
    print('\nstep convergence of the pendulum (6 Hz, after 14 s)')
    for model, mount in (('A', 'rigid'), ('B', 'rigid'), ('A', None), ('B', None)):
        rows = [(n, *_steady(model, n, mount)) for n in (167, 334, 668)]
        for n, gamma0, amplitude in rows:
            print(f'  model {model} {mount or "preset"} dt = tau/{n:3d} = '
                  f'{1 / (6 * n) * 1e3:5.3f} ms: '
                  f'gamma0 = {np.degrees(gamma0):.7f} deg, '
                  f'vibration amplitude (sqrt2·rms) = {np.degrees(amplitude):.7f} deg')
        (_, g1, a1), (_, g2, a2), _ = rows
        print(f'    halving dt from tau/167: gamma0 changes {abs(g2 / g1 - 1):.1e}, '
              f'amplitude {abs(a2 / a1 - 1):.1e} (relative)')


if __name__ == '__main__':
    main()
