"""The virtual bench: fixed mount, pendulum equilibrium and vibration, step convergence."""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
import pytest
from bifr_model.bench_physics import (
    Bench,
    BenchSamples,
    bench_thrust_terms,
    fixed_mount_thrust,
    pendulum_cycle,
)
from bifr_model.config import BenchModelConfig, default_config
from bifr_model.errors import InputError
from bifr_model.normalization import thrust_scale
from bifr_model.prediction import model_cycle

F = 6.0
SETTLE_CYCLES = 24       # 4 s: spin-up (1 s) and ~15 decay times of the damped pendulum


@functools.lru_cache(maxsize=None)
def _config(model: str) -> BenchModelConfig:
    # A well-damped hinge (ζ ≈ 0.8) and a short spin-up reach the steady vibration in a few
    # seconds of simulated time, which keeps the tests short; the physics is the same.
    # These tests are about the rigid pendulum with massless wings (test_bench_mount.py covers
    # the compliant mount and the wings' inertia), on the first version's 3 g carbon rod.
    config = default_config(model)
    return config.replace(
        robot=dataclasses.replace(config.robot, wing_areal_density=0.0),
        bench=dataclasses.replace(config.bench, hinge_damping=0.008, spin_up_time=1.0,
                                  mount='rigid', rod_mass=0.003))


@functools.lru_cache(maxsize=None)
def _steady_run(model: str, steps_per_cycle: int, cycles: int = 6) -> BenchSamples:
    bench = Bench(_config(model), 'oscillatory', dt=1.0 / (F * steps_per_cycle))
    bench.advance(steps_per_cycle * SETTLE_CYCLES)
    return bench.advance(steps_per_cycle * cycles)


@pytest.mark.parametrize('model', ['A', 'B'])
def test_fixed_mount_mean_thrust_equals_the_cycle_model(model: str) -> None:
    config = default_config(model)
    n = 256
    bench = Bench(config, 'fixed', dt=1.0 / (F * n))
    bench.advance(n * 13)                      # past the 2 s spin-up
    run = bench.advance(n * 4)
    assert np.all(run.pendulum_angle == 0.0) and np.all(run.delta_v == 0.0)
    assert np.array_equal(run.mount_force, run.thrust)
    expected = model_cycle(config, n).mean_ct0 * thrust_scale(config.robot,
                                                              config.bench.air_density, F)
    assert run.thrust.mean() == pytest.approx(expected, rel=1e-6)
    assert np.allclose(fixed_mount_thrust(config, run.time), run.thrust, rtol=0,
                       atol=1e-12 * np.abs(run.thrust).max())


@pytest.mark.parametrize('model', ['A', 'B'])
def test_pendulum_mean_angle_satisfies_the_moment_balance(model: str) -> None:
    config = _config(model)
    run = _steady_run(model, 167)
    gamma0 = run.pendulum_angle.mean()
    weight = (config.robot.mass + 0.5 * config.bench.rod_mass) * config.bench.gravity
    assert run.thrust.mean() == pytest.approx(weight * np.sin(gamma0), rel=0.01)
    assert np.radians(10.0) < gamma0 < np.radians(40.0)


@pytest.mark.parametrize('model', ['A', 'B'])
def test_vibration_is_periodic_at_the_flapping_frequency(model: str) -> None:
    n = 167
    run = _steady_run(model, n)
    gamma = run.pendulum_angle
    vibration = gamma - gamma.mean()
    amplitude = 0.5 * (vibration.max() - vibration.min())
    assert amplitude > np.radians(0.05)                    # clearly visible
    assert np.max(np.abs(gamma[n:] - gamma[:-n])) < 1e-3 * amplitude
    # the fundamental f dominates (γ̃ ∝ T̃/ω²); below f only the decayed start-up transient
    spectrum = np.abs(np.fft.rfft(vibration))
    cycles = gamma.size // n
    assert spectrum[cycles] == spectrum.max()
    assert np.all(spectrum[1:cycles] < 1e-3 * spectrum.max())


@pytest.mark.parametrize('model', ['A', 'B'])
def test_halving_the_step_changes_mean_angle_and_vibration_little(model: str) -> None:
    coarse, fine = _steady_run(model, 167), _steady_run(model, 334)
    for quantity in (lambda s: s.pendulum_angle.mean(), lambda s: s.pendulum_angle.std()):
        assert quantity(fine) == pytest.approx(quantity(coarse), rel=5e-5)


def test_instantaneous_terms_give_the_pendulum_thrust() -> None:
    config = _config('B')
    run = _steady_run('B', 167)
    dt = 1.0 / (F * 167)
    k = np.arange(10, 20)
    terms = bench_thrust_terms(config, run.time[k], frequency=F)
    accel = (run.pendulum_rate[k + 1] - run.pendulum_rate[k - 1]) / (2 * dt)
    thrust = terms.rest(run.delta_v[k]) + terms.added_mass * config.bench.rod_length * accel
    assert np.allclose(thrust, run.thrust[k], rtol=0, atol=1e-3 * np.abs(run.thrust).max())
    assert np.all(terms.added_mass < 0)


def test_robot_starts_at_rest_and_rises() -> None:
    bench = Bench(default_config('A'), 'oscillatory', dt=1e-3)
    assert bench.time == 0.0 and bench.angle == 0.0
    run = bench.advance(3000)
    assert run.time[0] == pytest.approx(1e-3)
    assert abs(run.thrust[0]) < 1e-9
    assert run.pendulum_angle[-1] > np.radians(5.0)


def test_result_does_not_depend_on_how_advance_is_called() -> None:
    config = default_config('B')
    one = Bench(config, 'oscillatory', dt=1e-3, block_steps=64)
    many = Bench(config, 'oscillatory', dt=1e-3, block_steps=64)
    whole = one.advance(300)
    pieces = [many.advance(k) for k in (1, 63, 2, 100, 134)]
    for name in ('pendulum_angle', 'thrust', 'mount_force', 'flapping_angle'):
        assert np.array_equal(getattr(whole, name),
                              np.concatenate([getattr(p, name) for p in pieces]))


def test_mount_force_is_the_load_cell_reading_on_the_pendulum() -> None:
    config = _config('A')
    run = _steady_run('A', 167)
    dt = 1.0 / (F * 167)
    accel = np.gradient(run.pendulum_rate, dt)
    length, mass = config.bench.rod_length, config.robot.mass
    expected = run.thrust - mass * (length * accel + config.bench.gravity
                                    * np.sin(run.pendulum_angle))
    # γ̈ from a central difference of γ̇: second-order accurate only
    assert np.allclose(run.mount_force[2:-2], expected[2:-2], rtol=0,
                       atol=1e-2 * np.abs(run.thrust).max())
    assert np.abs(run.mount_force - run.thrust).max() > 0.1 * np.abs(run.thrust).max()


def test_pendulum_cycle_is_on_the_phase_grid() -> None:
    config = default_config('A')
    cycle = pendulum_cycle(config, samples=64, cycles=2, settle_time=4.0)
    from bifr_model.kinematics import flapping_profile
    phi = flapping_profile(config.robot).evaluate(2 * np.pi * cycle.phase)[0]
    assert np.allclose(cycle.flapping_angle, phi, atol=1e-9)
    assert cycle.vibration_amplitude > 0.0


@pytest.mark.parametrize('kwargs, message', [
    ({'setup': 'swing'}, "setup = 'swing'"),
    ({'dt': 0.5}, 'dt = 0.5'),
    ({'frequency': -1.0}, 'frequency = -1.0'),
    ({'spin_up_time': -2.0}, 'spin_up_time'),
])
def test_bad_arguments_are_named(kwargs: dict, message: str) -> None:
    with pytest.raises(InputError, match=message):
        Bench(default_config('A'), **kwargs)
    with pytest.raises(InputError, match='n_steps'):
        Bench(default_config('A')).advance(-1)
