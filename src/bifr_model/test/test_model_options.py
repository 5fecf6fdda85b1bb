"""The model options beyond the paper (docs/model.md, "Beyond the paper").

The paper's model is the default and bitwise unchanged; each option is checked against an
independent statement of its physics.
"""

from __future__ import annotations

import dataclasses
import json
import math
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from bifr_model.aerodynamics import (
    ThrustTerms,
    _option_loads,
    section_loads,
    thrust_terms,
)
from bifr_model.bench_physics import Bench, pendulum_cycle, steady_inflow
from bifr_model.cli import main
from bifr_model.config import (
    MODEL_OPTIONS,
    BenchModelConfig,
    config_from_dict,
    config_to_dict,
    default_config,
    default_config_path,
)
from bifr_model.errors import ConfigError
from bifr_model.fit import fit_thrust
from bifr_model.geometry import blade_elements
from bifr_model.inflow import (
    apparent_mass,
    disc_area,
    dynamic_inflow,
    momentum_inflow,
    time_constant,
)
from bifr_model.kinematics import flapping_profile, flapping_state, periodic_derivatives
from bifr_model.prediction import model_cycle, uniform_phase
from bifr_model.variants import (
    VARIANTS,
    VibrationCycle,
    compare_variants,
    variant_config,
)
from paper_reference import compute as paper_outputs
from paper_reference import fingerprint
from test_aerodynamics import _random_case, oracle_thrust
from test_model_fit import _history, _truth

HERE = Path(__file__).resolve().parent


def _with(config: BenchModelConfig, **changes: Any) -> BenchModelConfig:
    return config.replace(aerodynamics=dataclasses.replace(config.aerodynamics, **changes))


# ------------------------------------------------------------------ the paper, unchanged

def test_default_options_are_the_papers_model() -> None:
    for model in ('A', 'B'):
        aero = default_config(model).aerodynamics
        assert aero.is_paper_model
        assert {k: getattr(aero, k) for k in MODEL_OPTIONS} == {
            'added_mass': 'paper', 'added_mass_reference': 'leading_edge',
            'inflow': 'none', 'rotational_force': 'kutta_joukowski'}


def test_default_model_is_bitwise_the_implementation_before_the_options() -> None:
    # paper_reference.json: written by paper_reference.py with the code before the options
    stored = json.loads((HERE / 'paper_reference.json').read_text())
    now = paper_outputs()
    same_platform = stored['platform'] == fingerprint()
    for model in ('A', 'B'):
        for key, values in stored[model].items():
            if same_platform:
                assert now[model][key] == values, f'model {model}: {key} changed'
            else:       # other SIMD kernels: equal to rounding
                assert np.allclose(now[model][key], values, rtol=1e-13,
                                   atol=1e-13 * np.max(np.abs(values))), key


@pytest.mark.parametrize('model', ['A', 'B'])
def test_option_code_path_with_paper_options_equals_the_loop_oracle(model: str) -> None:
    # the general (option) code path, run with the paper's options, is the paper's model
    config, elements, phi, rate, accel, theta, omega, dv, dv_rate = _random_case(model, 4)
    expected = oracle_thrust(config, elements, phi, rate, accel, theta, omega, dv, dv_rate)
    loads = _option_loads(config.robot, config.aerodynamics, elements,
                          config.bench.air_density, phi, rate, accel, theta, omega, 0.0)
    got = (config.robot.wing_count * elements.width) @ loads.thrust_per_span(dv, dv_rate)
    assert np.max(np.abs(got - expected)) <= 1e-12 * np.max(np.abs(expected))


# ------------------------------------------------------------------ configuration

@pytest.mark.parametrize('key', list(MODEL_OPTIONS))
def test_unknown_option_value_is_a_one_line_error_naming_key_and_values(key: str) -> None:
    data = config_to_dict(default_config('B'))
    data['aerodynamics'][key] = 'bogus'
    with pytest.raises(ConfigError) as error:
        config_from_dict(data)
    message = str(error.value)
    assert '\n' not in message
    assert f"aerodynamics.{key} = 'bogus' is not allowed" in message
    assert ', '.join(MODEL_OPTIONS[key]) in message


def test_every_option_value_loads_and_round_trips() -> None:
    for key, values in MODEL_OPTIONS.items():
        for value in values:
            data = config_to_dict(default_config('B'))
            data['aerodynamics'][key] = value
            config = config_from_dict(data)
            assert getattr(config.aerodynamics, key) == value
            assert config_from_dict(config_to_dict(config)) == config


def test_shipped_files_state_the_paper_options() -> None:
    # (The bench's configuration files are overlays of these: they hold no aerodynamics.)
    for model in ('A', 'B'):
        shipped = yaml.safe_load(default_config_path(model).read_text())['aerodynamics']
        for key, values in MODEL_OPTIONS.items():
            assert shipped[key] == values[0]


def test_unknown_variant_is_a_one_line_error() -> None:
    with pytest.raises(ConfigError, match=r"variant = 'x' is not allowed \(allowed: paper, "):
        variant_config(default_config('A'), 'x')
    for name in VARIANTS:
        variant_config(default_config('B'), name)


@pytest.mark.parametrize('model, changes', [
    ('A', {'added_mass': 'potential_flow', 'inflow': 'momentum'}),
    ('B', {'added_mass_reference': 'mid_chord', 'rotational_force': 'plate_normal'})])
def test_fit_recovers_a_synthetic_history_of_a_variant(model: str,
                                                       changes: dict[str, str]) -> None:
    # the options are kept, the coefficients fitted with a central-difference Jacobian
    base, truth = _truth(model)
    start, truth = (config.replace(aerodynamics=dataclasses.replace(config.aerodynamics,
                                                                    **changes))
                    for config in (base, truth))
    phase, phi, thrust = _history(truth, 64)
    result = fit_thrust(start, phase, phi, thrust, 1 / 6.0, starts=1, fit_peel=False)
    assert result.r_squared > 0.999
    assert {k: getattr(result.config.aerodynamics, k) for k in changes} == changes
    refit = model_cycle(result.config, 64).thrust0
    assert np.allclose(refit, result.model_thrust, rtol=0, atol=1e-12)
    # the paper's model does not fit the variant's history as well
    paper = fit_thrust(base, phase, phi, thrust, 1 / 6.0, starts=1, fit_peel=False)
    assert paper.rms > result.rms


# ------------------------------------------------------------------ potential-flow added mass

def _added_mass_mean(config: BenchModelConfig, samples: int, amplitude: float) -> float:
    """Cycle mean of the added-mass thrust over the cycle mean of the total thrust."""
    f = config.bench.flapping_frequency
    theta = 2 * np.pi * uniform_phase(samples)
    phi, rate, accel = flapping_state(flapping_profile(config.robot), theta, 2 * np.pi * f)
    dv, dv_rate, _ = periodic_derivatives(
        amplitude * (np.sin(theta + 0.4) + 0.3 * np.cos(2 * theta)), 1 / f)
    elements = blade_elements(config.robot, 30)
    loads = section_loads(config.robot, config.aerodynamics, elements,
                          config.bench.air_density, phi, rate, accel, theta, 2 * np.pi * f)
    weight = config.robot.wing_count * elements.width
    added = weight @ loads.added_mass_per_span(dv, dv_rate)
    return float(np.mean(added) / np.mean(weight @ loads.thrust_per_span()))


@pytest.mark.parametrize('reference', ['leading_edge', 'mid_chord'])
@pytest.mark.parametrize('amplitude', [0.0, 0.4])
@pytest.mark.parametrize('seed', [0, 1])
def test_potential_flow_added_mass_has_zero_mean_over_a_periodic_motion(
        reference: str, amplitude: float, seed: int) -> None:
    # any pitch motion (random coefficients), Δv = 0 and a periodic Δv: −d(P·e)/dt of a
    # periodic P has zero mean; the paper's form does not (its spurious mean thrust)
    rng = np.random.default_rng(seed)
    base = default_config('A')
    pitch = {k: v + rng.normal(scale=0.2) / base.robot.wing_length ** int(k[2])
             for k, v in base.aerodynamics.pitch.items()}
    config = _with(base, pitch=pitch, added_mass='potential_flow',
                   added_mass_reference=reference)
    for samples in (64, 256):
        assert abs(_added_mass_mean(config, samples, amplitude)) <= 1e-9
    assert abs(_added_mass_mean(_with(config, added_mass='paper'), 256, amplitude)) > 1e-3


def test_potential_flow_mean_of_the_four_wing_model_converges_with_the_grid() -> None:
    # Model B: without the peeled chord (κ = 0) P is smooth and the mean is zero to rounding;
    # with κ > 0, ṁ22 jumps where a wing enters and leaves the zone, so the grid mean of
    # −d(P·e)/dt converges at first order (the exact mean is still zero)
    config = _with(default_config('B'), added_mass='potential_flow')
    smooth = _with(config, peel_chord_fraction=0.0)
    assert abs(_added_mass_mean(smooth, 256, 0.3)) <= 1e-9
    errors = [abs(_added_mass_mean(config, n, 0.3)) for n in (256, 4096, 65536)]
    assert errors[0] < 3e-3
    assert errors[2] < errors[1] < errors[0]
    assert errors[2] < 1e-5


def _momentum_along_thrust(config: BenchModelConfig, radius: float, chord: float,
                           time: np.ndarray, amplitude: float) -> np.ndarray:
    """P·e of one section, built in the lab frame (e, stroke direction) from its velocity.

    The section's leading edge moves through the air at V = Δv·e + rφ̇·s; the chord axis
    x̂ = (cos η, −sin η) and the normal ŷ = (−sin η, −cos η) in the lab (e, s) basis; the
    reference point (leading edge, or the mid-chord of the chord carrying added mass at
    −(c_m/2)x̂) has the rigid-body velocity V − (c_m/2)η̇ŷ; P = m11(V·x̂)x̂ + m22(V·ŷ)ŷ.
    """
    aero, rho = config.aerodynamics, config.bench.air_density
    omega = 2 * np.pi * config.bench.flapping_frequency
    theta = omega * time
    phi, rate, _ = flapping_state(flapping_profile(config.robot), theta, omega)
    p = {k: sum(aero.pitch[f'{k}{j}'] * radius ** j for j in (1, 2, 3))
         for k in ('A0', 'A1', 'B1', 'A2', 'B2')}
    eta = (p['A0'] + p['A1'] * np.cos(theta) + p['B1'] * np.sin(theta)
           + p['A2'] * np.cos(2 * theta) + p['B2'] * np.sin(2 * theta))
    eta_rate = omega * (-p['A1'] * np.sin(theta) + p['B1'] * np.cos(theta)
                        - 2 * p['A2'] * np.sin(2 * theta) + 2 * p['B2'] * np.cos(2 * theta))
    dv = amplitude * np.sin(theta + 0.4)
    velocity = np.stack([dv, radius * rate])
    x_axis = np.stack([np.cos(eta), -np.sin(eta)])
    y_axis = np.stack([-np.sin(eta), -np.cos(eta)])
    c_m = np.full_like(time, chord)
    if aero.interaction:
        opening = np.clip(phi / aero.interaction_angle, 0.0, 1.0)
        c_m = chord * (1.0 - aero.peel_chord_fraction * (1.0 - opening))
    if aero.added_mass_reference == 'mid_chord':
        velocity = velocity - 0.5 * c_m * eta_rate * y_axis
    m11 = 0.25 * math.pi * rho * config.robot.section_thickness ** 2
    m22 = 0.25 * math.pi * rho * c_m ** 2
    momentum = (m11 * np.sum(velocity * x_axis, axis=0) * x_axis
                + m22 * np.sum(velocity * y_axis, axis=0) * y_axis)
    return momentum[0]


@pytest.mark.parametrize('model', ['A', 'B'])
@pytest.mark.parametrize('reference', ['leading_edge', 'mid_chord'])
def test_potential_flow_added_mass_is_minus_the_rate_of_the_momentum_along_the_thrust(
        model: str, reference: str) -> None:
    config = _with(default_config(model), added_mass='potential_flow',
                   added_mass_reference=reference)
    config = config.replace(robot=dataclasses.replace(config.robot, section_thickness=0.004))
    aero, f, amplitude = config.aerodynamics, config.bench.flapping_frequency, 0.4
    omega = 2 * np.pi * f
    time = np.random.default_rng(3).uniform(0.0, 1.0 / f, 60)
    theta = omega * time
    phi, rate, accel = flapping_state(flapping_profile(config.robot), theta, omega)
    if aero.interaction:        # away from the kinks of c_eff at the zone's edges
        keep = (np.abs(phi) > 1e-3) & (np.abs(phi - aero.interaction_angle) > 1e-3)
        assert np.any(keep & (phi > 0) & (phi < aero.interaction_angle))
        time, theta, phi, rate, accel = (x[keep] for x in (time, theta, phi, rate, accel))
    dv = amplitude * np.sin(theta + 0.4)
    dv_rate = amplitude * omega * np.cos(theta + 0.4)
    elements = blade_elements(config.robot, 6)
    loads = section_loads(config.robot, aero, elements, config.bench.air_density, phi, rate,
                          accel, theta, omega)
    got = loads.added_mass_per_span(dv, dv_rate)
    step = 1e-6
    for i, (r, c) in enumerate(zip(elements.radius, elements.chord, strict=True)):
        expected = -(_momentum_along_thrust(config, r, c, time + step, amplitude)
                     - _momentum_along_thrust(config, r, c, time - step, amplitude)) / (2 * step)
        assert np.max(np.abs(got[i] - expected)) <= 1e-6 * np.max(np.abs(expected))


def test_mid_chord_paper_form_adds_the_pitch_acceleration_of_the_reference_point() -> None:
    # paper form, mid-chord: −m22 sη·(h η̈) on top of the leading-edge form (Model A: ḣ = 0)
    config = default_config('A')
    mid = _with(config, added_mass_reference='mid_chord')
    f = config.bench.flapping_frequency
    theta = 2 * np.pi * uniform_phase(64)
    omega = 2 * np.pi * f
    phi, rate, accel = flapping_state(flapping_profile(config.robot), theta, omega)
    elements = blade_elements(config.robot, 8)
    args = (elements, config.bench.air_density, phi, rate, accel, theta, omega)
    leading = section_loads(config.robot, config.aerodynamics, *args).added_mass_per_span()
    centre = section_loads(config.robot, mid.aerodynamics, *args).added_mass_per_span()
    r = elements.radius[:, None]
    p = {k: sum(config.aerodynamics.pitch[f'{k}{j}'] * r ** j for j in (1, 2, 3))
         for k in ('A0', 'A1', 'B1', 'A2', 'B2')}
    eta = (p['A0'] + p['A1'] * np.cos(theta) + p['B1'] * np.sin(theta)
           + p['A2'] * np.cos(2 * theta) + p['B2'] * np.sin(2 * theta))
    eta_accel = -omega ** 2 * (p['A1'] * np.cos(theta) + p['B1'] * np.sin(theta)
                               + 4 * p['A2'] * np.cos(2 * theta) + 4 * p['B2'] * np.sin(2 * theta))
    c = elements.chord[:, None]
    m22 = 0.25 * math.pi * config.bench.air_density * c * c
    assert np.allclose(centre - leading, -m22 * np.sin(eta) * 0.5 * c * eta_accel,
                       rtol=1e-10, atol=1e-12 * np.abs(leading).max())


# ------------------------------------------------------------------ plate-normal rotational force

@pytest.mark.parametrize('model', ['A', 'B'])
def test_plate_normal_rotational_force_is_the_normal_part_of_kutta_joukowski(model: str) -> None:
    config, elements, phi, rate, accel, theta, omega, dv, dv_rate = _random_case(model, 2)
    normal = dataclasses.replace(config.aerodynamics, rotational_force='plate_normal')
    rho = config.bench.air_density
    args = (elements, rho, phi, rate, accel, theta, omega)
    kj = section_loads(config.robot, config.aerodynamics, *args)
    pn = section_loads(config.robot, normal, *args)
    # Kutta–Joukowski: F = ρΓ(−v_y, v_x), its thrust ρΓw; the plate-normal part ρΓv_x·ŷ
    # has the thrust −ρΓ v_x sin η with v_x = Δv cos η − w sin η
    w = elements.radius[:, None] * rate
    rho_gamma = kj.rotational / w
    r = elements.radius[:, None]
    p = {k: sum(config.aerodynamics.pitch[f'{k}{j}'] * r ** j for j in (1, 2, 3))
         for k in ('A0', 'A1', 'B1', 'A2', 'B2')}
    eta = (p['A0'] + p['A1'] * np.cos(theta) + p['B1'] * np.sin(theta)
           + p['A2'] * np.cos(2 * theta) + p['B2'] * np.sin(2 * theta))
    v_x = dv * np.cos(eta) - w * np.sin(eta)
    expected = -rho_gamma * v_x * np.sin(eta)
    got = pn.thrust_per_span(dv, dv_rate) - (kj.thrust_per_span(dv, dv_rate) - kj.rotational)
    assert np.allclose(got, expected, rtol=1e-9, atol=1e-12 * np.abs(expected).max())
    # the integrated terms carry the Δv part in the slope B
    terms = thrust_terms(config.robot, normal, *args)
    total = (config.robot.wing_count * elements.width) @ pn.thrust_per_span(dv, dv_rate)
    assert np.allclose(terms.thrust(dv, dv_rate), total, rtol=1e-12,
                       atol=1e-14 * np.abs(total).max())


# ------------------------------------------------------------------ momentum inflow

def _cycle_terms(config: BenchModelConfig, samples: int = 128):
    f = config.bench.flapping_frequency
    theta = 2 * np.pi * uniform_phase(samples)
    state = flapping_state(flapping_profile(config.robot), theta, 2 * np.pi * f)
    return thrust_terms(config.robot, config.aerodynamics, blade_elements(config.robot, 30),
                        config.bench.air_density, *state, theta, 2 * np.pi * f)


@pytest.mark.parametrize('model', ['A', 'B'])
def test_momentum_inflow_satisfies_the_actuator_disc_at_the_solution(model: str) -> None:
    config = default_config(model)
    rho, area = config.bench.air_density, disc_area(config.robot)
    assert area == pytest.approx(config.robot.wing_count * 0.5 * config.robot.stroke_amplitude
                                 * config.robot.wing_length ** 2, rel=1e-15)
    terms = _cycle_terms(config)
    solution = momentum_inflow(terms, rho, area)
    thrust = float(np.mean(terms.with_inflow(solution.velocity).thrust()))
    assert thrust == pytest.approx(2 * rho * area * solution.velocity ** 2, rel=1e-9)
    assert solution.mean_thrust == thrust
    assert 0.3 < solution.velocity < 0.7        # the estimate: ≈ 0.5 m/s
    assert 2 <= solution.iterations <= 40
    # the inflow lowers the thrust (the wings work in their own jet)
    assert thrust < float(np.mean(terms.thrust()))
    # with a mean climb V̄: T̄ = 2ρA v_i (v_i + V̄)
    climb = np.full(terms.offset.shape, 0.2)
    moving = momentum_inflow(terms, rho, area, climb)
    thrust = float(np.mean(terms.with_inflow(moving.velocity).thrust(climb)))
    assert thrust == pytest.approx(2 * rho * area * moving.velocity * (moving.velocity + 0.2),
                                   rel=1e-9)
    assert moving.velocity < solution.velocity


def test_momentum_inflow_vanishes_with_the_thrust_and_does_not_depend_on_density() -> None:
    config = default_config('A')
    area = disc_area(config.robot)
    still = momentum_inflow(_cycle_terms(config), 1.2, area).velocity
    # thrust → 0 by a slower flapping: every velocity of the model scales with f
    slow = config.replace(bench=dataclasses.replace(config.bench, flapping_frequency=0.06))
    assert momentum_inflow(_cycle_terms(slow), 1.2, area).velocity == pytest.approx(
        0.01 * still, rel=1e-9)
    # no pitch: no mean thrust (the force is along the stroke), no wake
    flat = _with(config, pitch={k: 0.0 for k in config.aerodynamics.pitch})
    none = momentum_inflow(_cycle_terms(flat), 1.2, area)
    assert none.velocity == 0.0 and none.iterations == 0
    # T ∝ ρ and T = 2ρAv² make v_i independent of ρ (the "→ 0 as ρ → 0" holds at a
    # fixed thrust only); ρ → 0 at fixed thrust would blow v_i up
    thin = config.replace(bench=dataclasses.replace(config.bench, air_density=0.012))
    assert momentum_inflow(_cycle_terms(thin), 0.012, area).velocity == pytest.approx(
        still, rel=1e-9)


def test_zero_inflow_equals_the_paper_bitwise() -> None:
    config, elements, phi, rate, accel, theta, omega, dv, dv_rate = _random_case('B', 8)
    terms = thrust_terms(config.robot, config.aerodynamics, elements,
                         config.bench.air_density, phi, rate, accel, theta, omega)
    assert np.array_equal(terms.with_inflow(0.0).thrust(dv, dv_rate), terms.thrust(dv, dv_rate))


@pytest.mark.parametrize('model', ['A', 'B'])
def test_inflow_variant_on_the_bench_holds_the_steady_inflow(model: str) -> None:
    config = _with(default_config(model), inflow='momentum')
    f = config.bench.flapping_frequency
    prediction = model_cycle(config, 256)
    inflow = steady_inflow(config, f)
    assert inflow is not None
    assert inflow.mean == prediction.inflow0 and inflow.mean > 0.3
    assert prediction.mean_ct0 < model_cycle(default_config(model), 256).mean_ct0
    # the fixed mount after the spin-up: mean thrust of whole cycles = the cycle's T̄0
    bench = Bench(config, 'fixed', dt=1.0 / (256 * f), spin_up_time=0.5)
    bench.advance(256 * 6)
    run = bench.advance(256 * 2)
    assert float(np.mean(run.thrust)) == pytest.approx(float(np.mean(prediction.thrust0)),
                                                       rel=1e-9)


def test_variants_change_the_pendulum_and_print_a_table(capsys: pytest.CaptureFixture[str]
                                                        ) -> None:
    paper = pendulum_cycle(default_config('A'), samples=64, settle_time=3.0, cycles=2)
    flow = pendulum_cycle(variant_config(default_config('A'), 'potential_flow'), samples=64,
                          settle_time=3.0, cycles=2)
    assert flow.mean_thrust < paper.mean_thrust
    assert main(['variants', '--model', 'A', '--variant', 'paper', '--variant',
                 'leading_edge_pivot', '--samples', '32']) == 0
    out = capsys.readouterr().out
    assert 'reproduce: python -m bifr_model variants --model A --variant paper' in out
    lines = [line.split() for line in out.splitlines()
             if line.startswith(('  paper ', '  leading_edge_pivot '))]
    assert len(lines) == 2 and lines[0][2] == '+0.00%' and float(lines[1][2][:-1]) > 1.0


# ------------------------------------------------------------------ dynamic inflow

def test_dynamic_inflow_follows_a_step_of_thrust_with_the_stated_time_constant() -> None:
    # a prescribed thrust (no dependence on the inflow) stepping up by 0.1 % and back;
    # the periodic solution after the step decays as exp(−t/τ_i), τ_i = m_d/(4ρA_d v̄)
    rho, area, mass, thrust = 1.2, 0.03, 3.2e-3, 0.02
    final = math.sqrt(thrust * 1.001 / (2 * rho * area))
    tau = time_constant(final, rho, area, mass)
    period, n = 30 * tau, 1024
    t = period * np.arange(n) / n

    def smooth_step(x: np.ndarray) -> np.ndarray:
        return 0.5 * (1.0 + np.tanh(x))

    width = 0.25 * tau
    step = smooth_step((t - 0.25 * period) / width) - smooth_step((t - 0.75 * period) / width)
    zeros = np.zeros((1, n))
    terms = ThrustTerms(speed=zeros, p=zeros, q=zeros, offset=thrust * (1 + 1e-3 * step),
                        slope=np.zeros(n), added_mass=np.zeros(n))
    solution = dynamic_inflow(terms, rho, area, mass, period)
    assert 1 <= solution.iterations <= 10
    # the ODE holds: m_d v̇ = T − 2ρA v|v| (v̇ from the tests' own spectral derivative)
    rate = periodic_derivatives(solution.velocity, period)[1]
    balance = mass * rate - terms.offset + 2 * rho * area * solution.velocity ** 2
    assert np.max(np.abs(balance)) <= 1e-9 * thrust
    after = 0.25 * period
    gap = final - np.interp([after + 2 * tau, after + 5 * tau], t, solution.velocity)
    measured = 3 * tau / math.log(gap[0] / gap[1])
    assert measured == pytest.approx(tau, rel=0.01)


@pytest.mark.parametrize('model', ['A', 'B'])
def test_dynamic_inflow_cycle_solves_its_equation_and_the_bench_holds_it(model: str) -> None:
    config = _with(default_config(model), inflow='dynamic')
    f, rho = config.bench.flapping_frequency, config.bench.air_density
    terms = _cycle_terms(config, 128)
    area, mass = disc_area(config.robot), apparent_mass(config.robot, rho)
    solution = dynamic_inflow(terms, rho, area, mass, 1 / f)
    rate = periodic_derivatives(solution.velocity, 1 / f)[1]
    thrust = terms.with_inflow(solution.velocity, rate).thrust()
    balance = (mass * rate - thrust
               + 2 * rho * area * solution.velocity * np.abs(solution.velocity))
    assert np.max(np.abs(balance)) <= 1e-9 * np.max(np.abs(thrust))
    # the wake follows the periodic thrust in part: it varies, its mean near the momentum one
    still = momentum_inflow(terms, rho, area).velocity
    assert np.ptp(solution.velocity) > 0.01 * still
    assert solution.mean == pytest.approx(still, rel=0.05)
    assert solution.time_constant == pytest.approx(mass / (4 * rho * area * solution.mean))
    # the fixed mount after the spin-up: mean thrust of whole cycles = the cycle's T̄0
    prediction = model_cycle(config, 256)
    bench = Bench(config, 'fixed', dt=1.0 / (256 * f), spin_up_time=0.5)
    bench.advance(256 * 6)
    run = bench.advance(256 * 2)
    assert float(np.mean(run.thrust)) == pytest.approx(float(np.mean(prediction.thrust0)),
                                                       rel=1e-9)


def test_evaluate_with_a_variant_prints_the_inflow(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(['evaluate', '--model', 'B', '--variant', 'dynamic_inflow',
                 '--samples', '32']) == 0
    out = capsys.readouterr().out
    assert 'induced inflow v_i = 0.4' in out and 'Newton' not in out
    with pytest.raises(SystemExit) as exit_status:      # argparse: the choices, status 2
        main(['evaluate', '--model', 'A', '--variant', 'nonsense'])
    assert exit_status.value.code == 2
    assert "invalid choice: 'nonsense'" in capsys.readouterr().err


def test_fit_command_fits_a_variant(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from bifr_model.config import load_config
    from bifr_model.csvio import write_columns
    base, truth = _truth('A')
    truth = variant_config(truth, 'potential_flow')
    phase, phi, thrust = _history(truth, 64)
    write_columns(tmp_path / 'thrust.csv', {'phase': phase, 'flapping_angle': phi,
                                            'thrust': thrust})
    config_path = tmp_path / 'start.yaml'
    config_path.write_text(yaml.safe_dump(config_to_dict(base)))
    out_path = tmp_path / 'fitted.yaml'
    assert main(['fit', str(config_path), str(tmp_path / 'thrust.csv'), '--output',
                 str(out_path), '--starts', '1', '--variant', 'potential_flow']) == 0
    fitted = load_config(out_path)
    assert fitted.aerodynamics.added_mass == 'potential_flow'
    r_squared = re.search(r'R² = ([0-9.]+)', capsys.readouterr().out)
    assert r_squared is not None and float(r_squared.group(1)) > 0.9999


def test_compare_variants_prefers_the_variant_that_made_the_history() -> None:
    base, truth = _truth('A')
    truth = variant_config(truth, 'plate_normal')
    phase, phi, thrust = _history(truth, 64)
    n = 64
    grid = 2 * np.pi * phase
    vibration = VibrationCycle(phase, phi, 1 / 6.0, 0.3 * np.sin(grid + 0.4))
    results = compare_variants(base, phase, phi, thrust, 1 / 6.0,
                               names=['paper', 'plate_normal'], vibration=vibration, starts=1,
                               fit_peel=False)
    paper, normal = results
    assert (paper.name, normal.name) == ('paper', 'plate_normal')
    assert normal.parameters == paper.parameters == 17
    assert normal.rms < paper.rms and normal.bic < paper.bic and normal.aic < paper.aic
    rss = float(np.sum((paper.fit.model_thrust - thrust) ** 2))
    assert paper.aic == pytest.approx(n * math.log(rss / n) + 2 * 17, rel=1e-12)
    assert paper.bic - paper.aic == pytest.approx(17 * (math.log(n) - 2), rel=1e-9)
    expected = model_cycle(normal.fit.config, 64, delta_v=vibration.delta_v).relative_change
    assert normal.relative_change == pytest.approx(expected, rel=1e-9)


def test_compare_command_prints_the_fits(tmp_path: Path,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    from bifr_model.csvio import write_columns
    base, truth = _truth('A')
    phase, phi, thrust = _history(variant_config(truth, 'leading_edge_pivot'), 48)
    write_columns(tmp_path / 'fixed.csv', {'phase': phase, 'flapping_angle': phi,
                                           'thrust': thrust})
    write_columns(tmp_path / 'moving.csv', {'phase': phase, 'flapping_angle_deg': np.degrees(phi),
                                            'delta_v': 0.3 * np.sin(2 * np.pi * phase)})
    config_path = tmp_path / 'start.yaml'
    config_path.write_text(yaml.safe_dump(config_to_dict(base)))
    assert main(['compare', str(config_path), str(tmp_path / 'fixed.csv'), '--vibration',
                 str(tmp_path / 'moving.csv'), '--variant', 'paper', '--variant',
                 'potential_flow', '--starts', '1']) == 0
    rows = [line.split() for line in capsys.readouterr().out.splitlines()
            if line.startswith(('  paper ', '  potential_flow '))]
    assert [row[0] for row in rows] == ['paper', 'potential_flow']
    assert all(row[1] == '17' and float(row[3]) > 0.99 and row[-1].endswith('%')
               for row in rows)
