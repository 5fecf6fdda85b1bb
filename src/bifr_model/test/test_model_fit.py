"""Parameter identification on synthetic thrust histories of known parameters."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from bifr_model.config import PITCH_KEYS, BenchModelConfig, default_config, load_config
from bifr_model.errors import InputError
from bifr_model.fit import _Problem, fit_thrust
from bifr_model.kinematics import flapping_profile, periodic_derivatives
from bifr_model.prediction import model_cycle, uniform_phase


def _truth(model: str) -> tuple[BenchModelConfig, BenchModelConfig]:
    config = default_config(model)
    rng = np.random.default_rng(11)
    length = config.robot.wing_length
    pitch = {k: config.aerodynamics.pitch[k] * 1.15 + rng.normal(scale=0.05) / length ** int(k[2])
             for k in PITCH_KEYS}
    changes = dict(pitch=pitch, translational_coefficient=1.5, rotational_coefficient=2.2)
    if model == 'B':
        changes.update(fling_coefficient=2.8, peel_chord_fraction=0.6)
    truth = config.replace(aerodynamics=dataclasses.replace(config.aerodynamics, **changes))
    return config, truth


def _history(config: BenchModelConfig, n: int = 256):
    phase = uniform_phase(n)
    phi = flapping_profile(config.robot).evaluate(2 * np.pi * phase)[0]
    return phase, phi, model_cycle(config, n).thrust0


@pytest.mark.parametrize('model', ['A', 'B'])
def test_fit_recovers_a_synthetic_history_deterministically(model: str) -> None:
    start, truth = _truth(model)
    phase, phi, thrust = _history(truth)
    messages: list[str] = []
    result = fit_thrust(start, phase, phi, thrust, 1 / 6.0, starts=2, progress=messages.append)
    assert result.r_squared > 0.999
    assert result.rms < 0.03 * np.sqrt(np.mean(thrust**2))
    assert len(messages) == 2 and 'evaluations' in messages[-1]
    again = fit_thrust(start, phase, phi, thrust, 1 / 6.0, starts=2)
    assert again.parameters == result.parameters
    assert np.array_equal(again.model_thrust, result.model_thrust)
    # the written coefficients reproduce the fitted history
    refit = model_cycle(result.config, 256).thrust0
    assert np.allclose(refit, result.model_thrust, rtol=0, atol=1e-12)
    if model == 'A':
        assert result.parameters['translational_coefficient'] == pytest.approx(1.5, rel=1e-3)


def test_analytic_jacobian_matches_finite_differences() -> None:
    start, truth = _truth('B')
    phase, phi, thrust = _history(truth, 128)
    phi, rate, accel = periodic_derivatives(phi, 1 / 6.0)
    problem = _Problem(start, phase, phi, rate, accel, 1 / 6.0, thrust, fit_peel=False)
    x = problem.vector(start.aerodynamics)
    jac = problem.jacobian(x)
    numeric = np.empty_like(jac)
    for i in range(x.size):
        step = np.zeros_like(x)
        step[i] = 1e-6 * max(1.0, abs(x[i]))
        numeric[:, i] = (problem.residual(x + step) - problem.residual(x - step)) / (2 * step[i])
    assert np.max(np.abs(jac - numeric)) < 1e-6 * np.max(np.abs(jac))
    assert np.allclose(problem.residual(x) * problem.scale + thrust,
                       problem.thrust(start.aerodynamics), rtol=0, atol=1e-15)


def test_peel_columns_equal_central_differences_of_the_whole_model() -> None:
    """The φ_int and κ columns, taken through the interaction alone, are the central
    differences of the full model (section_loads) at the same steps."""
    start, truth = _truth('B')
    phase, phi, thrust = _history(truth, 128)
    phi, rate, accel = periodic_derivatives(phi, 1 / 6.0)
    problem = _Problem(start, phase, phi, rate, accel, 1 / 6.0, thrust, fit_peel=True)
    x = problem.vector(truth.aerodynamics)
    jac = problem.jacobian(x)
    assert jac.shape == (128, 20)
    for index, step in ((18, 0.05), (19, 1e-4)):
        high, low = x.copy(), x.copy()
        high[index] += step
        low[index] -= step
        numeric = (problem.thrust(problem.aerodynamics(high))
                   - problem.thrust(problem.aerodynamics(low))) / (2 * step) / problem.scale
        assert np.max(np.abs(numeric)) > 1e-3
        # rounding of two (n_t,) model differences, divided by the step
        assert np.max(np.abs(jac[:, index] - numeric)) < 1e-13 / step


# The early stop may change R² by no more than this (see test_analysis_fit).
R_SQUARED_TOLERANCE = 1e-9


@pytest.mark.parametrize('model', ['A', 'B'])
def test_stopping_the_starts_early_keeps_r_squared(model: str) -> None:
    start, truth = _truth(model)
    phase, phi, thrust = _history(truth)
    messages: list[str] = []
    early = fit_thrust(start, phase, phi, thrust, 1 / 6.0, progress=messages.append)
    every = fit_thrust(start, phase, phi, thrust, 1 / 6.0, agreement=0.0)
    assert early.starts == 2 and every.starts == 4 and 'agree' in messages[-1]
    assert early.evaluations < every.evaluations
    assert abs(early.r_squared - every.r_squared) <= R_SQUARED_TOLERANCE
    with pytest.raises(InputError, match='agreement'):
        fit_thrust(start, phase, phi, thrust, 1 / 6.0, agreement=-1.0)


def test_fitted_configuration_is_written_and_loads(tmp_path: Path) -> None:
    from bifr_model.config import save_config
    start, truth = _truth('A')
    phase, phi, thrust = _history(truth, 64)
    result = fit_thrust(start, phase, phi, thrust, 1 / 6.0, starts=1)
    save_config(result.config, tmp_path / 'fitted.yaml')
    assert load_config(tmp_path / 'fitted.yaml') == result.config


def test_fit_rejects_bad_input() -> None:
    config = default_config('A')
    phase = uniform_phase(16)
    with pytest.raises(InputError, match=r'thrust\[15\] = nan is not finite'):
        fit_thrust(config, phase, np.zeros(16), np.r_[np.zeros(15), np.nan], 0.1)
    with pytest.raises(InputError, match='starts'):
        fit_thrust(config, phase, np.zeros(16), np.zeros(16), 0.1, starts=0)
