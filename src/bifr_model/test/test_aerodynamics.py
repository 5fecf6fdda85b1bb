"""The blade-element thrust against a literal per-element, per-time-step implementation."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from bifr_model.aerodynamics import section_loads, thrust_terms
from bifr_model.config import PITCH_KEYS, BenchModelConfig, default_config
from bifr_model.geometry import BladeElements, blade_elements


def oracle_thrust(config: BenchModelConfig, elements: BladeElements, phi: np.ndarray,
                  phi_rate: np.ndarray, phi_accel: np.ndarray, theta: np.ndarray,
                  omega: float, delta_v: np.ndarray, delta_v_rate: np.ndarray) -> np.ndarray:
    """The paper's equations written out, one blade element and one time step at a time."""
    robot, aero, rho = config.robot, config.aerodynamics, config.bench.air_density
    thrust = np.zeros(len(theta))
    for k in range(len(theta)):
        total = 0.0
        for i in range(len(elements.radius)):
            r, c, dr = elements.radius[i], elements.chord[i], elements.width[i]

            def coefficient(name: str, radius: float = r) -> float:
                return sum(aero.pitch[f'{name}{j}'] * radius**j for j in (1, 2, 3))

            a0, a1, b1, a2, b2 = (coefficient(n) for n in ('A0', 'A1', 'B1', 'A2', 'B2'))
            th = theta[k]
            eta = (a0 + a1 * math.cos(th) + b1 * math.sin(th) + a2 * math.cos(2 * th)
                   + b2 * math.sin(2 * th))
            eta_dot = omega * (-a1 * math.sin(th) + b1 * math.cos(th)
                               - 2 * a2 * math.sin(2 * th) + 2 * b2 * math.cos(2 * th))
            dv, dv_dot = delta_v[k], delta_v_rate[k]
            rp, rpp = r * phi_rate[k], r * phi_accel[k]
            vx = dv * math.cos(eta) - rp * math.sin(eta)
            vy = -dv * math.sin(eta) - rp * math.cos(eta)
            ax = (dv_dot * math.cos(eta) - dv * eta_dot * math.sin(eta) - rpp * math.sin(eta)
                  - rp * eta_dot * math.cos(eta))
            ay = (-dv_dot * math.sin(eta) - dv * eta_dot * math.cos(eta) - rpp * math.cos(eta)
                  + rp * eta_dot * math.sin(eta))
            speed = math.hypot(vx, vy)
            alpha = math.atan2(vy, vx)
            c_eff = c
            rotational = 0.5 * aero.rotational_coefficient * c * c * eta_dot
            if aero.interaction:
                angle, phi_int = phi[k], math.radians(aero.interaction_angle_deg)
                delta = math.radians(aero.fling_transition_deg)
                fling_rate = 2.0 * phi_rate[k] if 0.0 <= angle < phi_int else 0.0
                if fling_rate > 0.0:
                    def smootherstep(x: float) -> float:
                        x = min(max(x, 0.0), 1.0)
                        return 10 * x**3 - 15 * x**4 + 6 * x**5
                    share = (smootherstep(angle / delta) * smootherstep((phi_int - angle) / delta)
                             if delta > 0 else 1.0)
                    rotational = (share * 0.5 * aero.fling_coefficient * c * c * fling_rate
                                  + (1 - share) * rotational)
                opening = min(max(angle / phi_int, 0.0), 1.0) if phi_int > 0 else 1.0
                c_eff = c * (1.0 - aero.peel_chord_fraction * (1.0 - opening))
            gamma = (-0.5 * aero.translational_coefficient * c * speed * math.sin(2 * alpha)
                     + rotational)
            drag_coefficient = 2.0 * aero.translational_coefficient * math.sin(alpha) ** 2
            fvx = 0.5 * rho * c * drag_coefficient * speed * vx
            fvy = 0.5 * rho * c * drag_coefficient * speed * vy
            m11 = 0.25 * math.pi * rho * robot.section_thickness**2
            m22 = 0.25 * math.pi * rho * c_eff**2
            fx = -rho * gamma * vy - m11 * ax - fvx
            fy = rho * gamma * vx - m22 * ay - fvy
            total += (fx * math.cos(eta) - fy * math.sin(eta)) * dr
        thrust[k] = robot.wing_count * total
    return thrust


def _random_case(model: str, seed: int, n_t: int = 40, elements: int = 12):
    rng = np.random.default_rng(seed)
    config = default_config(model)
    length = config.robot.wing_length
    pitch = {k: rng.normal(scale=0.4) / length ** int(k[2]) for k in PITCH_KEYS}
    aero = dataclasses.replace(config.aerodynamics, pitch=pitch,
                               translational_coefficient=rng.uniform(0.5, 2.0),
                               rotational_coefficient=rng.uniform(0.5, 4.0),
                               fling_coefficient=rng.uniform(0.5, 4.0))
    robot = dataclasses.replace(config.robot, section_thickness=0.003)
    config = dataclasses.replace(config, aerodynamics=aero, robot=robot)
    theta = rng.uniform(0.0, 2 * np.pi, n_t)
    phi = rng.uniform(-0.05, 0.6, n_t)
    phi_rate = rng.normal(scale=20.0, size=n_t)
    phi_accel = rng.normal(scale=2000.0, size=n_t)
    dv = rng.normal(scale=0.5, size=n_t)
    dv_rate = rng.normal(scale=50.0, size=n_t)
    return config, blade_elements(config.robot, elements), phi, phi_rate, phi_accel, theta, \
        37.7, dv, dv_rate


@pytest.mark.parametrize('model', ['A', 'B'])
@pytest.mark.parametrize('seed', [0, 1, 2])
def test_vectorised_thrust_equals_the_loop_oracle(model: str, seed: int) -> None:
    config, elements, phi, rate, accel, theta, omega, dv, dv_rate = _random_case(model, seed)
    expected = oracle_thrust(config, elements, phi, rate, accel, theta, omega, dv, dv_rate)
    terms = thrust_terms(config.robot, config.aerodynamics, elements, config.bench.air_density,
                         phi, rate, accel, theta, omega)
    got = terms.thrust(dv, dv_rate)
    scale = np.max(np.abs(expected))
    assert np.max(np.abs(got - expected)) <= 1e-12 * scale
    zero = np.zeros_like(dv)
    expected0 = oracle_thrust(config, elements, phi, rate, accel, theta, omega, zero, zero)
    assert np.max(np.abs(terms.thrust() - expected0)) <= 1e-12 * np.max(np.abs(expected0))
    if model == 'B':    # the draw reaches both branches of the interaction
        fling = (phi >= 0) & (phi < config.aerodynamics.interaction_angle) & (rate > 0)
        assert fling.any() and (~fling).any()


def test_added_mass_part_is_linear_in_delta_v_rate() -> None:
    config, elements, phi, rate, accel, theta, omega, dv, dv_rate = _random_case('B', 5)
    terms = thrust_terms(config.robot, config.aerodynamics, elements, config.bench.air_density,
                         phi, rate, accel, theta, omega)
    assert np.all(terms.added_mass < 0.0)
    both = terms.thrust(dv, dv_rate)
    assert np.allclose(both, terms.rest(dv) + terms.added_mass * dv_rate, rtol=0,
                       atol=1e-15 * np.abs(both).max())
    expected = oracle_thrust(config, elements, phi, rate, accel, theta, omega, dv, dv_rate + 1.0)
    assert np.allclose(expected - both, terms.added_mass, rtol=1e-9, atol=0)


@pytest.mark.parametrize('eta_deg', [-60.0, -20.0, 10.0, 45.0, 80.0])
@pytest.mark.parametrize('flapping_rate', [-30.0, 25.0])
def test_steadily_translating_section_gives_the_analytic_thrust(eta_deg: float,
                                                               flapping_rate: float) -> None:
    config = default_config('A')
    eta = math.radians(eta_deg)
    pitch = {k: 0.0 for k in PITCH_KEYS}
    pitch['A01'] = eta / config.robot.wing_length       # a0(R) = η at the element below
    aero = dataclasses.replace(config.aerodynamics, pitch=pitch)
    r = config.robot.wing_length
    elements = BladeElements(np.array([r]), np.array([1.0]), np.array([0.05]))
    theta = np.linspace(0.0, 2 * np.pi, 9)
    n = theta.size
    loads = section_loads(config.robot, aero, elements, config.bench.air_density,
                          np.zeros(n), np.full(n, flapping_rate), np.zeros(n), theta, 37.7)
    rho, c, ct = config.bench.air_density, 0.05, aero.translational_coefficient
    speed = r * flapping_rate
    alpha = math.atan2(-math.cos(eta), -math.sin(eta))    # α of v = −U(sin η, cos η)
    per_span = loads.thrust_per_span()
    assert np.allclose(np.abs(per_span), 0.5 * rho * c * speed**2 * ct
                       * abs(math.sin(2 * alpha)), rtol=1e-13)
    # thrust is along +e only when the pitch opposes the stroke (η·φ̇ < 0)
    assert np.all(np.sign(per_span) == -np.sign(eta * flapping_rate))
    assert np.all(loads.added_mass_per_span() == 0.0)
    assert np.all(loads.rotational == 0.0)


def test_delta_v_is_the_velocity_along_the_thrust_direction() -> None:
    # A pure Δv, no flapping: v = Δv·e with e = (cos η, −sin η) the thrust direction, so
    # α = −η, the lift (normal to v) has no thrust component and the drag (along −v) gives
    # T′ = −½ρc·2C_t sin²η·|Δv|Δv.
    config = default_config('A')
    eta = math.radians(30.0)
    pitch = {k: 0.0 for k in PITCH_KEYS}
    pitch['A01'] = eta / config.robot.wing_length
    aero = dataclasses.replace(config.aerodynamics, pitch=pitch)
    r = config.robot.wing_length
    elements = BladeElements(np.array([r]), np.array([1.0]), np.array([0.05]))
    loads = section_loads(config.robot, aero, elements, config.bench.air_density,
                          np.zeros(1), np.zeros(1), np.zeros(1), np.zeros(1), 37.7)
    rho, c, ct = config.bench.air_density, 0.05, aero.translational_coefficient
    for dv in (0.7, -0.7):
        got = float(loads.thrust_per_span(np.array([dv]))[0, 0])
        # moving with the thrust (Δv > 0) meets air from ahead: a force against the motion
        assert got == pytest.approx(-rho * ct * c * dv * abs(dv) * math.sin(eta) ** 2,
                                    rel=1e-13)
        assert np.sign(got) == -np.sign(dv)


def test_delta_v_zero_gives_identical_thrust() -> None:
    config, elements, phi, rate, accel, theta, omega, _, _ = _random_case('B', 7)
    terms = thrust_terms(config.robot, config.aerodynamics, elements, config.bench.air_density,
                         phi, rate, accel, theta, omega)
    zero = np.zeros_like(theta)
    assert np.array_equal(terms.thrust(zero, zero), terms.thrust())


def test_four_wing_model_with_interaction_off_equals_two_wing_model() -> None:
    config, elements, phi, rate, accel, theta, omega, dv, dv_rate = _random_case('B', 3)
    off = dataclasses.replace(config.aerodynamics, interaction=False)
    as_a = dataclasses.replace(config.robot, model='A', wing_count=4)
    four = thrust_terms(config.robot, off, elements, config.bench.air_density, phi, rate,
                        accel, theta, omega).thrust(dv, dv_rate)
    two = thrust_terms(as_a, off, elements, config.bench.air_density, phi, rate, accel,
                       theta, omega).thrust(dv, dv_rate)
    assert np.array_equal(four, two)
    neutral = dataclasses.replace(config.aerodynamics, interaction_angle_deg=0.0,
                                  peel_chord_fraction=0.0)
    zone_closed = thrust_terms(config.robot, neutral, elements, config.bench.air_density, phi,
                               rate, accel, theta, omega).thrust(dv, dv_rate)
    assert np.array_equal(zone_closed, two)
    on = thrust_terms(config.robot, config.aerodynamics, elements, config.bench.air_density,
                      phi, rate, accel, theta, omega).thrust(dv, dv_rate)
    assert not np.allclose(on, two)
