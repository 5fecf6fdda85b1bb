"""Outputs of the paper's model that must stay bitwise the same (the default model options).

``paper_reference.json`` was written by this script with the bifr_model of the commit
before the model options (a3d820a), from a checkout of that commit:

    PYTHONPATH=OLD/src/bifr_model python src/bifr_model/test/paper_reference.py OUT.json

test_model_options.py computes the same with the current code and compares bit for bit on
the platform that wrote the file (numpy version, machine, CPU model and numpy's SIMD
kernels: they differ between CPUs in the last bits), to 1e-13 elsewhere (measured on
another CPU of the same model name, with AVX-512: at most 1.4e-14 of the largest value).
Only APIs that existed then are used.
"""

from __future__ import annotations

import json
import platform
import sys
from typing import Any

import numpy as np
from bifr_model.aerodynamics import thrust_terms
from bifr_model.bench_physics import Bench
from bifr_model.config import default_config
from bifr_model.geometry import blade_elements
from bifr_model.prediction import model_cycle


def fingerprint() -> str:
    """What floating-point results may depend on: numpy, the machine, its CPU model and the
    SIMD kernels numpy dispatches to on it (two CPUs of one model name may differ: AVX-512
    or not gives sin and exp that differ in the last bits)."""
    cpu = ''
    try:
        with open('/proc/cpuinfo', encoding='utf-8') as handle:
            cpu = next((line.split(':', 1)[1].strip() for line in handle
                        if line.startswith('model name')), '')
    except OSError:
        pass
    try:
        from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__
        kernels = ' '.join(t for t in __cpu_dispatch__ if __cpu_features__.get(t))
    except ImportError:   # a numpy without them: the CPU model alone
        kernels = ''
    return f'numpy {np.__version__}, {platform.machine()}, {cpu}, kernels {kernels}'


def compute() -> dict[str, Any]:
    """Thrust terms on a random draw, a cycle with Δv and a pendulum run, both robots."""
    out: dict[str, Any] = {}
    for model in ('A', 'B'):
        config = default_config(model)
        rng = np.random.default_rng(11)
        n = 32
        theta = rng.uniform(0.0, 2 * np.pi, n)
        phi = rng.uniform(-0.05, 0.6, n)
        rate = rng.normal(scale=20.0, size=n)
        accel = rng.normal(scale=2000.0, size=n)
        dv = rng.normal(scale=0.5, size=n)
        dv_rate = rng.normal(scale=50.0, size=n)
        terms = thrust_terms(config.robot, config.aerodynamics, blade_elements(config.robot, 12),
                             config.bench.air_density, phi, rate, accel, theta, 37.7)
        samples = 64
        grid = 2 * np.pi * np.arange(samples) / samples
        cycle = model_cycle(config, samples, delta_v=0.3 * np.sin(grid + 0.4))
        bench = Bench(config, 'oscillatory', dt=1e-3, spin_up_time=0.1)
        run = bench.advance(400)
        out[model] = {
            'thrust': terms.thrust(dv, dv_rate).tolist(),
            'rest': terms.rest(dv).tolist(),
            'added_mass': terms.added_mass.tolist(),
            'ct0': cycle.ct0.tolist(),
            'ctv': cycle.ctv.tolist(),
            'pendulum_angle': run.pendulum_angle.tolist(),
            'bench_thrust': run.thrust.tolist(),
            'mount_force': run.mount_force.tolist(),
        }
    return out


if __name__ == '__main__':
    with open(sys.argv[1], 'w', encoding='utf-8') as handle:
        # repr of a float round-trips exactly
        json.dump({'platform': fingerprint(), **compute()}, handle)
