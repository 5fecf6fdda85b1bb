"""The vibrating bench: rigid limit, free vibration of the 2-DOF pendulum, energy balance,
and the wings' inertial reaction against their momentum."""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np
import pytest
from bifr_model.bench_physics import Bench, bench_thrust_terms, pendulum_cycle
from bifr_model.config import BenchModelConfig, default_config
from bifr_model.errors import ConfigError, InputError
from bifr_model.geometry import blade_elements
from bifr_model.kinematics import flapping_profile, pitch_angle
from bifr_model.mount import (
    compliant_frequency,
    mount_mechanics,
    mount_modes,
    stiffness_for_frequency,
    with_natural_frequency,
)
from bifr_model.normalization import reference_speed
from bifr_model.wing_inertia import bench_wing_reaction, wing_mass_properties
from scipy.optimize import curve_fit

F = 6.0


def _config(model: str, **bench: object) -> BenchModelConfig:
    config = default_config(model)
    robot = dataclasses.replace(config.robot, wing_areal_density=0.0)
    return config.replace(robot=robot, bench=dataclasses.replace(config.bench, **bench))


def _first_pendulum(config: BenchModelConfig, dt: float, steps: int) -> tuple[np.ndarray, ...]:
    """The rigid pendulum of the first version, written out independently (the oracle):
    ((m + m_r/3)l² − l²M_a)γ̈ = l·T_rest(lγ̇) − (m + m_r/2)g·l·sin γ − cγ̇, classical RK4."""
    robot, bench = config.robot, config.bench
    terms = bench_thrust_terms(config, np.arange(2 * steps + 1) * 0.5 * dt)
    length = bench.rod_length
    inertia = (robot.mass + bench.rod_mass / 3.0) * length**2
    weight = (robot.mass + 0.5 * bench.rod_mass) * bench.gravity

    def accel(j: int, angle: float, rate: float) -> float:
        dv = length * rate
        speed = np.sqrt(dv * dv + terms.speed[:, j]**2)
        rest = (speed @ (terms.p[:, j] * dv + terms.q[:, j]) + terms.offset[j]
                + terms.slope[j] * dv)
        return ((length * rest - weight * length * math.sin(angle) - bench.hinge_damping * rate)
                / (inertia - length**2 * terms.added_mass[j]))

    angle, rate = 0.0, 0.0
    angles, rates = np.empty(steps), np.empty(steps)
    for k in range(steps):
        j = 2 * k
        a1 = accel(j, angle, rate)
        a2 = accel(j + 1, angle + 0.5 * dt * rate, rate + 0.5 * dt * a1)
        a3 = accel(j + 1, angle + 0.5 * dt * (rate + 0.5 * dt * a1), rate + 0.5 * dt * a2)
        a4 = accel(j + 2, angle + dt * (rate + 0.5 * dt * a2), rate + dt * a3)
        angle, rate = (angle + dt / 6.0 * (rate + 2 * (rate + 0.5 * dt * a1)
                                           + 2 * (rate + 0.5 * dt * a2) + rate + dt * a3),
                       rate + dt / 6.0 * (a1 + 2 * a2 + 2 * a3 + a4))
        angles[k], rates[k] = angle, rate
    return angles, length * rates


@pytest.mark.parametrize('model', ['A', 'B'])
def test_rigid_mount_reproduces_the_first_pendulum_over_ten_seconds(model: str) -> None:
    # the compliant preset of the shipped file, switched to rigid by the one argument
    config = _config(model, spin_up_time=1.0)
    steps = 10_000
    angle, delta_v = _first_pendulum(config, 1e-3, steps)
    run = Bench(config, 'oscillatory', dt=1e-3, mount='rigid').advance(steps)
    assert np.max(np.abs(run.pendulum_angle - angle)) <= 1e-9 * np.max(np.abs(angle))
    assert np.max(np.abs(run.delta_v - delta_v)) <= 1e-9 * np.max(np.abs(delta_v))
    assert np.all(run.mount_deflection == 0.0) and np.all(run.wing_force == 0.0)


def test_a_stiff_spring_mount_converges_to_the_rigid_one() -> None:
    # the compliant correction falls as (f/f_n)²: doubling f_n divides the gap by ≈ 4
    config = _config('A', spin_up_time=1.0, mount='spring', mount_stiffness=1.0,
                     mount_damping_ratio=0.05)
    steps = 3000
    rigid = Bench(config, 'oscillatory', dt=5e-4, mount='rigid').advance(steps).pendulum_angle
    gaps = []
    for natural in (60.0, 120.0):
        stiff = with_natural_frequency(config, natural)
        angle = Bench(stiff, 'oscillatory', dt=5e-4).advance(steps).pendulum_angle
        gaps.append(np.max(np.abs(angle - rigid)) / np.max(np.abs(rigid)))
    assert gaps[1] < 1e-3
    assert 3.0 < gaps[0] / gaps[1] < 5.0


def _still_air(model: str, **bench: object) -> BenchModelConfig:
    # aerodynamic forces scale with ρ: at 1e-12 kg/m³ they are ~1e-14 of the mount forces
    return _config(model, air_density=1e-12, **bench)


def _damped_fit(time: np.ndarray, values: np.ndarray, frequency: float) -> tuple[float, float]:
    """(damped frequency in Hz, damping ratio) of a least-squares damped sinusoid."""
    def model(t: np.ndarray, amp: float, rate: float, omega: float, phase: float,
              offset: float) -> np.ndarray:
        return amp * np.exp(-rate * t) * np.cos(omega * t + phase) + offset

    guess = (np.max(np.abs(values)), 0.1, 2 * np.pi * frequency, 0.0, 0.0)
    (amp, rate, omega, phase, offset), _ = curve_fit(model, time, values, p0=guess,
                                                     maxfev=20000)
    return omega / (2 * np.pi), rate / math.hypot(rate, omega)


@pytest.mark.parametrize('kind, extra', [
    ('spring', {'mount_stiffness': 1.0}),
    ('rod', {'rod_youngs_modulus': 1e10, 'rod_diameter': 0.005}),
])
def test_free_vibration_rings_at_the_analytic_frequencies_and_damping(kind: str,
                                                                      extra: dict) -> None:
    zeta = 0.03
    for mode, span, hinge in ((1, 3.0, 0.0), (0, 8.0, 2e-4)):
        # compliant mode: the mount's damper alone, so it must give the configured ζ_m;
        # swing mode: the hinge's damper
        config = _still_air('B', mount=kind, mount_damping_ratio=zeta, hinge_damping=hinge,
                            rod_mass=0.03, **extra)
        if kind == 'spring':
            config = with_natural_frequency(config, 9.0)
        modes = mount_modes(mount_mechanics(config))
        assert modes.frequency[1] == pytest.approx(compliant_frequency(config))
        dt = min(1e-3, 0.01 / modes.frequency[mode])
        bench = Bench(config, 'oscillatory', dt=dt, frequency=1.0)
        # displaced along the mode's shape (swing: γ = 0.01 rad; compliant: q = 1 mm), at rest
        angle, deflection = modes.shape[:, mode] * (0.01 if mode == 0 else 1e-3)
        bench.set_state(angle=angle, deflection=deflection)
        run = bench.advance(int(span / dt))
        signal = run.mount_deflection if mode == 1 else run.pendulum_angle
        frequency, ratio = _damped_fit(run.time, signal, modes.damped_frequency[mode])
        assert frequency == pytest.approx(modes.damped_frequency[mode], rel=0.01)
        assert ratio == pytest.approx(modes.damping_ratio[mode], rel=0.05)
        if mode == 1:
            assert ratio == pytest.approx(zeta, rel=0.05)
        else:
            assert ratio > 0.002                                  # a decay that is measured


def test_undamped_free_vibration_keeps_its_energy() -> None:
    config = _still_air('A', mount='spring', mount_stiffness=5.0, hinge_damping=0.0,
                       mount_damping_ratio=0.0)
    bench = Bench(config, 'oscillatory', dt=5e-4, frequency=1.0)
    bench.set_state(angle=0.2, deflection=0.01)
    run = bench.advance(4000)
    energy = mount_mechanics(config).energy(run.pendulum_angle, run.mount_deflection,
                                            run.pendulum_rate, run.mount_deflection_rate)
    assert np.ptp(energy) < 1e-7 * energy[0]


@functools.lru_cache(maxsize=None)
def _steady(model: str, beta: float) -> tuple[BenchModelConfig, object, int]:
    config = default_config(model)
    config = config.replace(bench=dataclasses.replace(config.bench, spin_up_time=1.0,
                                                      hinge_damping=0.008,
                                                      stroke_plane_angle_deg=beta))
    if config.bench.mount == 'rigid':
        pytest.fail('the shipped configuration should carry the compliant preset')
    n = 334
    bench = Bench(config, 'oscillatory', dt=1.0 / (F * n))
    bench.advance(n * 48)
    return config, bench.advance(n + 1), n


@pytest.mark.parametrize('model, beta', [('A', 0.0), ('B', 0.0), ('A', 20.0)])
def test_energy_balance_over_a_steady_cycle(model: str, beta: float) -> None:
    config, run, n = _steady(model, beta)
    mech = mount_mechanics(config)
    rate, deflection_rate = run.pendulum_rate, run.mount_deflection_rate
    supplied = (run.thrust * run.delta_v
                + run.wing_force * (mech.length * rate + deflection_rate)
                + run.wing_moment * rate)
    dissipated = mech.hinge_damping * rate**2 + mech.mount_damping * deflection_rate**2
    dt = run.time[1] - run.time[0]
    energy = mech.energy(run.pendulum_angle, run.mount_deflection, rate, deflection_rate)
    supplied_work = np.trapezoid(supplied, dx=dt)
    dissipated_work = np.trapezoid(dissipated, dx=dt)
    change = energy[-1] - energy[0]
    assert dissipated_work > 0
    assert abs(supplied_work - dissipated_work - change) < 0.01 * dissipated_work
    assert abs(change) < 0.05 * dissipated_work                   # steady: little is stored


def _wing_points(config: BenchModelConfig, time: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Mass points of all wings (positions (3, n_p, n_t) about P, masses (n_p,)), from the
    plate's geometry and the kinematics — independently of bifr_model.wing_inertia."""
    robot = config.robot
    elements = blade_elements(robot, config.aerodynamics.blade_elements)
    theta = 2 * np.pi * F * time
    phi = flapping_profile(robot).evaluate(theta)[0]
    eta, _ = pitch_angle(config.aerodynamics.pitch, elements.radius, theta, 2 * np.pi * F)
    gauss = 0.5 * (1.0 + np.array([-1.0, 1.0]) / math.sqrt(3.0))   # 2-point rule on [0, 1]
    points, masses = [], []
    for i, (r, c, dr) in enumerate(zip(elements.radius, elements.chord, elements.width,
                                       strict=True)):
        for xi in gauss * c:
            # span ê = (0, cos φ, sin φ); sweep ŝ = (0, −sin φ, cos φ); the trailing edge
            # lies behind the spar at −ξ(cos η e_T − sin η ŝ)
            position = np.stack([-xi * np.cos(eta[i]),
                                 r * np.cos(phi) - xi * np.sin(eta[i]) * np.sin(phi),
                                 r * np.sin(phi) + xi * np.sin(eta[i]) * np.cos(phi)])
            points.append(position)
            masses.append(0.5 * robot.wing_areal_density * c * dr)
    first = np.stack(points, axis=1)
    signs = ([(1, 1, 1), (1, -1, 1)] if robot.model == 'A' else
             [(1, 1, 1), (1, -1, 1), (1, 1, -1), (1, -1, -1)])
    every = np.concatenate([np.array(s)[:, None, None] * first for s in signs], axis=1)
    return every, np.tile(masses, len(signs))


def _spectral_derivative(values: np.ndarray, period: float) -> np.ndarray:
    n = values.shape[-1]
    k = np.fft.rfftfreq(n, d=period / n) * 2j * np.pi
    k[-1] = 0.0 if n % 2 == 0 else k[-1]
    return np.fft.irfft(np.fft.rfft(values, axis=-1) * k, n=n, axis=-1)


@pytest.mark.parametrize('model', ['A', 'B'])
def test_wing_reaction_is_the_rate_of_change_of_the_wings_momentum(model: str) -> None:
    config = default_config(model)
    assert config.robot.wing_areal_density > 0
    n = 512
    time = 3.0 + np.arange(n) / (n * F)
    reaction = bench_wing_reaction(config, time, frequency=F, spin_up_time=0.0)
    points, masses = _wing_points(config, time)
    momentum = _spectral_derivative(np.einsum('p,ipt->it', masses, points), 1 / F)
    force = -_spectral_derivative(momentum, 1 / F)
    scale = np.max(np.abs(force))
    assert np.max(np.abs(reaction.force - force)) <= 1e-9 * scale
    velocity = _spectral_derivative(points, 1 / F)
    spin = np.einsum('p,ipt->it', masses, np.cross(points, velocity, axis=0))
    moment = -_spectral_derivative(spin, 1 / F)
    assert np.max(np.abs(reaction.moment - moment)) <= 1e-9 * max(np.max(np.abs(moment)),
                                                                   scale * 0.01)
    # the mass properties describe the same plates
    props = wing_mass_properties(config.robot, blade_elements(config.robot, 50))
    assert props.mass * (2 if model == 'A' else 4) == pytest.approx(masses.sum(), rel=1e-12)
    assert props.mass == pytest.approx(config.robot.wing_areal_density
                                       * config.robot.wing_area, rel=1e-12)


def test_stiffness_for_frequency_inverts_the_modes() -> None:
    config = _config('A', mount='spring', mount_stiffness=1.0)
    for natural in (2.0, 6.0, 24.0):
        k = stiffness_for_frequency(config, natural)
        assert compliant_frequency(with_natural_frequency(config, natural)) == pytest.approx(
            natural, rel=1e-10)
        assert k > 0
    rod = _config('B', mount='rod', rod_youngs_modulus=1e10, rod_diameter=0.004)
    assert compliant_frequency(with_natural_frequency(rod, 15.0)) == pytest.approx(15.0,
                                                                                  rel=1e-10)


@pytest.mark.parametrize('bench, message', [
    ({'mount': 'flexible'}, 'bench.mount'),
    ({'mount': 'spring', 'mount_stiffness': 0.0}, 'bench.mount_stiffness'),
    ({'mount': 'rod', 'rod_youngs_modulus': 0.0}, 'bench.rod_youngs_modulus'),
    ({'stroke_plane_angle_deg': 95.0}, 'bench.stroke_plane_angle_deg'),
    ({'mount_damping_ratio': 1.5}, 'bench.mount_damping_ratio'),
])
def test_bad_mount_settings_are_named(bench: dict, message: str) -> None:
    config = default_config('A')
    data = {'mount': 'rigid', **bench}
    with pytest.raises(ConfigError, match=message):
        config.replace(bench=dataclasses.replace(config.bench, **data))


def test_bad_mount_arguments_are_named() -> None:
    with pytest.raises(InputError, match="mount = 'soft'"):
        Bench(default_config('A'), 'oscillatory', mount='soft')
    bench = Bench(default_config('A'), 'oscillatory', mount='rigid')
    with pytest.raises(InputError, match='rigid mount has no deflection'):
        bench.set_state(deflection=0.01)


@pytest.mark.parametrize('model', ['A', 'B'])
def test_the_compliant_presets_vibrate_like_the_paper_and_the_rigid_one_does_not(
        model: str) -> None:
    # the criterion for the presets: Δv at the robot ≥ 0.1 V_ref at 6 Hz (the paper:
    # 0.09–0.2); the rigid pendulum on the same rod responds as a free mass, ≈ 1 %
    config = default_config(model)
    v_ref = reference_speed(config.robot, F)
    compliant = pendulum_cycle(config, samples=128, cycles=4)
    rigid = pendulum_cycle(config, samples=128, cycles=4, mount='rigid')
    assert 0.5 * np.ptp(compliant.delta_v) >= 0.1 * v_ref
    assert 0.5 * np.ptp(rigid.delta_v) < 0.02 * v_ref
    assert compliant_frequency(config) == pytest.approx(F, rel=0.01)
