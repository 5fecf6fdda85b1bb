"""Flapping profiles, spin-up phase, derivatives of sampled signals and the pitch series."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from bifr_model.config import PITCH_KEYS, ProfileConfig, default_config
from bifr_model.errors import InputError
from bifr_model.kinematics import (
    SampledSignal,
    SpinUp,
    _four_bar_output,
    crank_rocker_profile,
    flapping_profile,
    flapping_state,
    periodic_derivatives,
    pitch_angle,
)
from scipy.optimize import minimize_scalar

CRANK = ProfileConfig('crank_rocker', 1.0, 4.0, 2.5, 4.0)


def test_crank_rocker_profile_is_normalised_with_its_maximum_at_zero() -> None:
    profile = crank_rocker_profile(CRANK)
    theta = np.linspace(0.0, 2.0 * np.pi, 20001)
    p, dp, _ = profile.evaluate(theta)
    assert p[0] == pytest.approx(1.0, abs=1e-13)
    assert p.max() == pytest.approx(1.0, abs=1e-12)
    assert p.min() == pytest.approx(-1.0, abs=1e-7)   # grid spacing 3e-4 rad
    assert dp[0] == pytest.approx(0.0, abs=1e-12)
    # a quick-return linkage: the two strokes take different times
    bottom = theta[np.argmin(p)]
    assert abs(bottom - np.pi) > 0.05


def test_crank_rocker_series_reproduces_the_linkage_and_its_derivatives() -> None:
    profile = crank_rocker_profile(CRANK)
    theta = np.linspace(0.0, 2.0 * np.pi, 101)
    raw = _four_bar_output(theta, 1.0, 4.0, 2.5, 4.0)
    # the normalised profile is an affine image of the raw output at a shifted crank angle
    p, dp, ddp = profile.evaluate(theta)
    grid = np.linspace(0.0, 2.0 * np.pi, 2001)
    raw_dense = _four_bar_output(grid, 1.0, 4.0, 2.5, 4.0)

    def extremum(sign: float, guess: float) -> tuple[float, float]:
        found = minimize_scalar(lambda a: -sign * float(_four_bar_output(a, 1.0, 4.0, 2.5, 4.0)),
                                bracket=(guess - 0.01, guess, guess + 0.01), tol=1e-12)
        return float(found.x), -sign * float(found.fun)

    top, high = extremum(1.0, grid[np.argmax(raw_dense)])
    _, low = extremum(-1.0, grid[np.argmin(raw_dense)])
    scale, mid = 0.5 * (high - low), 0.5 * (high + low)
    expected = (_four_bar_output(theta + top, 1.0, 4.0, 2.5, 4.0) - mid) / scale
    assert np.allclose(p, expected, atol=1e-8)
    h = 1e-4
    numeric = (profile.evaluate(theta + h)[0] - profile.evaluate(theta - h)[0]) / (2 * h)
    assert np.allclose(dp, numeric, atol=1e-7)
    numeric2 = (profile.evaluate(theta + h)[1] - profile.evaluate(theta - h)[1]) / (2 * h)
    assert np.allclose(ddp, numeric2, atol=1e-6)
    assert raw.shape == theta.shape


@pytest.mark.parametrize('model', ['A', 'B'])
def test_flapping_reference_per_model(model: str) -> None:
    robot = dataclasses.replace(default_config(model).robot,
                                flapping_profile=ProfileConfig('sinusoid'))
    theta = np.linspace(0.0, 2.0 * np.pi, 1001)
    phi = flapping_profile(robot).evaluate(theta)[0]
    assert phi.max() - phi.min() == pytest.approx(robot.stroke_amplitude)
    assert phi[0] == pytest.approx(phi.max())
    if model == 'A':
        assert np.allclose(phi, robot.flapping_amplitude * np.cos(theta))
    else:
        assert phi.min() == pytest.approx(0.0, abs=1e-15)   # the clap at t/τ = 0.5
        assert theta[np.argmin(phi)] == pytest.approx(np.pi)


def test_spin_up_phase_is_the_integral_of_the_frequency() -> None:
    clock = SpinUp(6.0, 2.0)
    t = np.linspace(0.0, 4.0, 400001)
    theta, omega, accel = clock.evaluate(t)
    assert theta[0] == 0.0 and omega[0] == 0.0
    integral = np.concatenate(([0.0], np.cumsum(0.5 * (omega[1:] + omega[:-1]) * np.diff(t))))
    assert np.allclose(theta, integral, atol=1e-8)
    assert np.allclose(np.gradient(omega, t)[1:-1], accel[1:-1], atol=1e-3)
    assert omega[-1] == pytest.approx(2 * np.pi * 6.0)
    steady_theta, steady_omega, steady_accel = SpinUp(6.0).evaluate(t)
    assert np.allclose(steady_theta, 2 * np.pi * 6.0 * t) and not np.any(steady_accel)


def test_flapping_state_chain_rule() -> None:
    profile = flapping_profile(default_config('A').robot)
    clock = SpinUp(6.0, 0.5)
    t = np.linspace(0.1, 0.9, 2001)
    phi, rate, accel = flapping_state(profile, *clock.evaluate(t))
    assert np.allclose(np.gradient(phi, t)[2:-2], rate[2:-2], rtol=0, atol=2e-3 * abs(rate).max())
    assert np.allclose(np.gradient(rate, t)[2:-2], accel[2:-2], rtol=0,
                       atol=2e-3 * abs(accel).max())


def test_periodic_derivatives_are_spectral() -> None:
    n, period = 64, 0.25
    t = np.arange(n) * period / n
    w = 2 * np.pi / period
    x = np.exp(np.sin(w * t))                     # smooth, all harmonics present
    value, first, second = periodic_derivatives(x, period)
    assert value is x or np.array_equal(value, x)
    assert np.allclose(first, w * np.cos(w * t) * x, rtol=0, atol=1e-9 * w)
    exact2 = w * w * (np.cos(w * t) ** 2 - np.sin(w * t)) * x
    assert np.allclose(second, exact2, rtol=0, atol=1e-8 * w * w)
    low, d1, _ = periodic_derivatives(np.sin(w * t) + 0.1 * np.sin(20 * w * t), period, 5)
    assert np.allclose(low, np.sin(w * t), atol=1e-12)
    assert np.allclose(d1, w * np.cos(w * t), atol=1e-9 * w)


def test_periodic_derivatives_reject_bad_input() -> None:
    with pytest.raises(InputError, match=r'values\[2\]'):
        periodic_derivatives([0.0, 1.0, np.nan, 1.0], 1.0)
    with pytest.raises(InputError, match='period'):
        periodic_derivatives([0.0, 1.0, 0.0, 1.0], -1.0)


def test_sampled_signal_on_non_uniform_stamps() -> None:
    rng = np.random.default_rng(3)
    period = 1.0 / 6.0
    t = np.sort(rng.uniform(0.0, period, 120))
    w = 2 * np.pi / period
    x = np.cos(w * t) + 0.2 * np.sin(2 * w * t)
    periodic = SampledSignal(t, x, period=period)
    probe = np.linspace(0.0, 2 * period, 50)
    value, first, second = periodic.evaluate(probe)
    assert np.allclose(value, np.cos(w * probe) + 0.2 * np.sin(2 * w * probe), atol=1e-6)
    assert np.allclose(first, -w * np.sin(w * probe) + 0.4 * w * np.cos(2 * w * probe),
                       atol=1e-4 * w)
    assert np.allclose(second, -w * w * np.cos(w * probe) - 0.8 * w * w * np.sin(2 * w * probe),
                       atol=1e-2 * w * w)
    open_signal = SampledSignal(t, x)
    inner = np.linspace(t[5], t[-5], 20)
    assert np.allclose(open_signal.evaluate(inner)[1],
                       -w * np.sin(w * inner) + 0.4 * w * np.cos(2 * w * inner), atol=1e-3 * w)


def test_sampled_signal_rejects_out_of_order_stamps() -> None:
    t = np.array([0.0, 0.1, 0.3, 0.2, 0.4, 0.5, 0.6])
    with pytest.raises(InputError, match=r'time\[3\] = 0.2 does not increase'):
        SampledSignal(t, np.zeros(7))
    with pytest.raises(InputError, match='at least 6'):
        SampledSignal(t[:3], np.zeros(3))


def test_pitch_series_matches_the_papers_formula() -> None:
    rng = np.random.default_rng(0)
    pitch = dict(zip(PITCH_KEYS, rng.normal(size=15), strict=True))
    r = np.array([0.02, 0.07])
    theta = np.linspace(0.0, 6.0, 7)
    omega = 37.7
    eta, eta_rate = pitch_angle(pitch, r, theta, omega)

    def coefficient(letter: str, order: int, radius: float) -> float:
        return sum(pitch[f'{letter}{order}{j}'] * radius**j for j in (1, 2, 3))

    for i, radius in enumerate(r):
        a0, a1, b1 = (coefficient('A', 0, radius), coefficient('A', 1, radius),
                      coefficient('B', 1, radius))
        a2, b2 = coefficient('A', 2, radius), coefficient('B', 2, radius)
        expected = (a0 + a1 * np.cos(theta) + b1 * np.sin(theta) + a2 * np.cos(2 * theta)
                    + b2 * np.sin(2 * theta))
        rate = omega * (-a1 * np.sin(theta) + b1 * np.cos(theta) - 2 * a2 * np.sin(2 * theta)
                        + 2 * b2 * np.cos(2 * theta))
        assert np.allclose(eta[i], expected, rtol=1e-14, atol=1e-14)
        assert np.allclose(eta_rate[i], rate, rtol=1e-13, atol=1e-12)
