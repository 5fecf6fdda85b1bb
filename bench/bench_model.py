"""Speed and memory of the bifr_model aerodynamic model and fit (prints, does not assert).

Run:  source tools/env.sh && python bench/bench_model.py

1. One cycle, 50 blade elements × 256 phase samples: time of one thrust history with Δv
   (vectorised), the speed-up over the per-element, per-time-step loop oracle of the tests,
   and the cost in units of one ``numpy.sin`` pass over a (50, 256) array.
2. The full fit on a 256-sample synthetic history (17 parameters for Model A, 20 for B),
   with the multi-start's early stop and with every start run.
3. Peak memory of one evaluation (tracemalloc; numpy reports its buffers to it).
4. The cost of each model option beyond the paper (docs/model.md): one thrust history with
   Δv for the section options, ``model_cycle`` with Δv (C_T0 and C_Tv, two inflow
   solutions) for the inflow options, against the paper's model in the same run.

Times are CPU time of this process (the machine is shared; wall time is printed for the
fit); ratios are measured in one run, with whatever OPENBLAS_CORETYPE is set.
"""

from __future__ import annotations

import dataclasses
import importlib.util
import os
import platform
import sys
import time
import timeit
import tracemalloc
from pathlib import Path

import numpy as np
from bifr_model.aerodynamics import thrust_terms
from bifr_model.config import default_config
from bifr_model.fit import fit_thrust
from bifr_model.geometry import blade_elements
from bifr_model.kinematics import flapping_profile, flapping_state, periodic_derivatives
from bifr_model.prediction import model_cycle, predict_cycle, uniform_phase

ROOT = Path(__file__).resolve().parents[1]


def _test_module(name: str):
    """A module of bifr_model's tests: the loop oracle and the fit's synthetic truth."""
    path = ROOT / 'src' / 'bifr_model' / 'test' / f'{name}.py'
    spec = importlib.util.spec_from_file_location(f'bifr_model_{name}', path)
    module = importlib.util.module_from_spec(spec)
    assert spec.loader is not None
    spec.loader.exec_module(module)
    return module


def _best(function, repeat: int = 7, number: int = 20) -> float:
    # CPU time of this process: other load on the shared machine does not count
    return min(timeit.repeat(function, repeat=repeat, number=number,
                             timer=time.process_time)) / number


def main() -> None:
    print('bifr_model benchmark —', ' '.join(sys.argv))
    print(f'python {platform.python_version()}, numpy {np.__version__}, '
          f'{os.cpu_count()} cpus, OPENBLAS_CORETYPE={os.environ.get("OPENBLAS_CORETYPE", "")!r}, '
          f'load average {os.getloadavg()[0]:.2f}')
    print('reproduce: source tools/env.sh && python bench/bench_model.py\n')

    config = default_config('B')
    n, f = 256, config.bench.flapping_frequency
    elements = blade_elements(config.robot, 50)
    phase = uniform_phase(n)
    theta = 2 * np.pi * phase
    phi, rate, accel = flapping_state(flapping_profile(config.robot), theta, 2 * np.pi * f)
    delta_v = 0.05 * np.sin(theta + 0.4)
    _, dv_rate, _ = periodic_derivatives(delta_v, 1 / f)
    args = (config.robot, config.aerodynamics, elements, config.bench.air_density, phi, rate,
            accel, theta, 2 * np.pi * f)

    def vectorised() -> np.ndarray:
        return thrust_terms(*args).thrust(delta_v, dv_rate)

    grid = np.random.default_rng(0).uniform(-1, 1, (50, n))
    sin_pass = _best(lambda: np.sin(grid), number=200)
    model_time = _best(vectorised)
    oracle = _test_module('test_aerodynamics').oracle_thrust
    reference = oracle(config, elements, phi, rate, accel, theta, 2 * np.pi * f, delta_v, dv_rate)
    oracle_time = _best(lambda: oracle(config, elements, phi, rate, accel, theta, 2 * np.pi * f,
                                       delta_v, dv_rate), repeat=3, number=1)
    error = np.max(np.abs(vectorised() - reference)) / np.max(np.abs(reference))
    measured = _best(lambda: predict_cycle(config, phase, phi, 1 / f, delta_v))
    print('1. one cycle, Model B (four wings, interaction on), 50 elements x 256 samples')
    print(f'   vectorised thrust history with dv: {model_time * 1e6:8.1f} us')
    print(f'   loop oracle:                       {oracle_time * 1e3:8.1f} ms   '
          f'speed-up {oracle_time / model_time:6.0f}x   (max rel. difference {error:.1e})')
    print(f'   numpy.sin over (50, 256):          {sin_pass * 1e6:8.1f} us   '
          f'cost {model_time / sin_pass:5.1f} sin passes (goal <= 25)')
    print(f'   predict_cycle (C_T0 and C_Tv from sampled phi, dv; FFT derivatives): '
          f'{measured * 1e6:.1f} us')

    print(f'\n2. full fit on a 256-sample synthetic history (starts=4; load average '
          f'{os.getloadavg()[0]:.1f})')
    fit_cases = _test_module('test_model_fit')
    for model in ('A', 'B'):
        base, truth = fit_cases._truth(model)
        phase, angle, history = fit_cases._history(truth, n)
        for label, options in (('stop when two starts agree', {}),
                               ('all 4 starts', {'agreement': 0.0})):
            start, wall = time.process_time(), time.perf_counter()
            try:
                result = fit_thrust(base, phase, angle, history, 1 / f, **options)
            except TypeError:   # a bifr_model before the early stop: it runs every start
                result = fit_thrust(base, phase, angle, history, 1 / f)
            elapsed, wall = time.process_time() - start, time.perf_counter() - wall
            print(f'   Model {model}, {label:26}: {len(result.parameters)} parameters, '
                  f'{result.starts} starts, {elapsed:5.2f} s CPU ({wall:5.2f} s wall, goal '
                  f'< 3 s at load 4), {result.evaluations} model evaluations, '
                  f'R² = {result.r_squared:.12f}, RMS {result.rms:.2e} N')

    print('\n3. memory of one evaluation (tracemalloc peak)')
    for count, samples in ((50, 256), (100, 256), (50, 512)):
        elements_k = blade_elements(config.robot, count)
        grid_phase = uniform_phase(samples)
        th = 2 * np.pi * grid_phase
        state = flapping_state(flapping_profile(config.robot), th, 2 * np.pi * f)
        dv = 0.05 * np.sin(th)
        tracemalloc.start()
        thrust_terms(config.robot, config.aerodynamics, elements_k, config.bench.air_density,
                     *state, th, 2 * np.pi * f).thrust(dv, dv)
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        print(f'   {count:4d} elements x {samples} samples: peak {peak / 1e6:6.2f} MB '
              f'= {peak / (count * samples):5.0f} bytes per element-sample')

    print('\n4. cost of the model options (Model B, 50 elements x 256 samples, same run)')
    print(f'   {"option":44s} {"thrust history":>14s} {"vs paper":>9s}')
    options = [('paper', {}), ('added_mass: potential_flow', {'added_mass': 'potential_flow'}),
               ('added_mass_reference: mid_chord', {'added_mass_reference': 'mid_chord'}),
               ('potential_flow + mid_chord', {'added_mass': 'potential_flow',
                                               'added_mass_reference': 'mid_chord'}),
               ('rotational_force: plate_normal', {'rotational_force': 'plate_normal'})]
    base_time = None
    for label, changes in options:
        aero = dataclasses.replace(config.aerodynamics, **changes)
        option_args = (config.robot, aero) + args[2:]
        cost = _best(lambda a=option_args: thrust_terms(*a).thrust(delta_v, dv_rate))
        base_time = base_time or cost
        print(f'   {label:44s} {cost * 1e6:11.1f} us {cost / base_time:8.2f}x')
    print(f'   {"option":44s} {"model_cycle":>14s} {"vs paper":>9s}')
    base_time = None
    for label, kind in (('inflow: none (paper)', 'none'), ('inflow: momentum', 'momentum'),
                        ('inflow: dynamic', 'dynamic')):
        variant = config.replace(aerodynamics=dataclasses.replace(config.aerodynamics,
                                                                  inflow=kind))
        cost = _best(lambda v=variant: model_cycle(v, n, delta_v=delta_v), repeat=3, number=3)
        base_time = base_time or cost
        extra = ''
        if kind != 'none':
            result = model_cycle(variant, n, delta_v=delta_v)
            extra = (f'   v_i = {result.inflow0:.4f} m/s, {result.inflow_iterations} '
                     f'{"evaluations" if kind == "momentum" else "Newton iterations"} '
                     f'for C_T0 and C_Tv')
        print(f'   {label:44s} {cost * 1e3:11.2f} ms {cost / base_time:8.2f}x{extra}')


if __name__ == '__main__':
    main()
