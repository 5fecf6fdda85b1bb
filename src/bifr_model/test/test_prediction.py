"""Per-cycle prediction from measured samples: spectral derivatives, convergence, errors."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from bifr_model.config import default_config
from bifr_model.errors import InputError
from bifr_model.kinematics import flapping_profile
from bifr_model.prediction import model_cycle, predict_cycle, uniform_phase


def _measured(model: str, n: int = 256):
    config = default_config(model)
    phase = uniform_phase(n)
    phi = flapping_profile(config.robot).evaluate(2 * np.pi * phase)[0]
    delta_v = 0.08 * np.sin(2 * np.pi * 2 * phase + 0.3) + 0.02 * np.cos(2 * np.pi * phase)
    return config, phase, phi, delta_v


@pytest.mark.parametrize('model', ['A', 'B'])
def test_sampled_phi_gives_the_analytic_prediction(model: str) -> None:
    config, phase, phi, delta_v = _measured(model)
    period = 1.0 / config.bench.flapping_frequency
    measured = predict_cycle(config, phase, phi, period, delta_v)
    analytic = model_cycle(config, 256, delta_v=delta_v)
    assert np.allclose(measured.ct0, analytic.ct0, rtol=0, atol=1e-10)
    assert np.allclose(measured.ctv, analytic.ctv, rtol=0, atol=1e-10)
    assert measured.relative_change == pytest.approx(
        (measured.mean_ctv - measured.mean_ct0) / measured.mean_ct0, rel=1e-15)
    assert measured.mean_ctv != measured.mean_ct0


@pytest.mark.parametrize('model', ['A', 'B'])
def test_zero_delta_v_gives_identical_coefficients(model: str) -> None:
    config, phase, phi, _ = _measured(model)
    zeros = predict_cycle(config, phase, phi, 1 / 6.0, np.zeros(phase.size))
    none = predict_cycle(config, phase, phi, 1 / 6.0)
    assert np.array_equal(zeros.ctv, zeros.ct0)
    assert np.array_equal(none.ct0, zeros.ct0)
    assert zeros.relative_change == 0.0


def test_prediction_is_bitwise_deterministic() -> None:
    config, phase, phi, delta_v = _measured('B')
    first = predict_cycle(config, phase, phi, 1 / 6.0, delta_v)
    second = predict_cycle(config, phase.copy(), phi.copy(), 1 / 6.0, delta_v.copy())
    assert np.array_equal(first.ctv, second.ctv) and first.mean_ctv == second.mean_ctv


@pytest.mark.parametrize('model', ['A', 'B'])
def test_doubling_the_blade_elements_changes_the_mean_by_less_than_half_a_percent(
        model: str) -> None:
    config = default_config(model)
    base = model_cycle(config, 256)
    aero = dataclasses.replace(config.aerodynamics,
                               blade_elements=2 * config.aerodynamics.blade_elements)
    fine = model_cycle(dataclasses.replace(config, aerodynamics=aero), 256)
    assert abs(fine.mean_ct0 / base.mean_ct0 - 1.0) < 0.005


def test_phase_grid_offset_is_allowed() -> None:
    config, phase, phi, _ = _measured('A')
    shifted = phase + 0.5 / phase.size
    phi_shifted = flapping_profile(config.robot).evaluate(2 * np.pi * shifted)[0]
    result = predict_cycle(config, shifted, phi_shifted, 1 / 6.0)
    # |rφ̇| has kinks at the stroke reversals, so the grid mean converges algebraically
    assert result.mean_ct0 == pytest.approx(model_cycle(config, 256).mean_ct0, rel=1e-6)


@pytest.mark.parametrize('phase, phi, period, delta_v, message', [
    (np.arange(8) / 8 + 0.5, np.zeros(8), 0.1, None, r'phase\[0\] = 0.5'),
    (np.r_[0.0, 0.1, 0.3, 0.45, 0.5, 0.6, 0.75, 0.875], np.zeros(8), 0.1, None, 'off the uniform'),
    (np.arange(8) / 8, np.zeros(7), 0.1, None, r'flapping_angle must have shape \(8,\)'),
    (np.arange(8) / 8, np.r_[np.zeros(7), np.nan], 0.1, None, r'flapping_angle\[7\] = nan'),
    (np.arange(8) / 8, np.zeros(8), 0.0, None, 'period = 0.0'),
    (np.arange(8) / 8, np.zeros(8), 0.1, np.zeros(3), r'delta_v must have shape'),
    (np.arange(2) / 2, np.zeros(2), 0.1, None, 'at least 4'),
])
def test_bad_input_is_named(phase, phi, period, delta_v, message) -> None:
    with pytest.raises(InputError, match=message):
        predict_cycle(default_config('A'), phase, phi, period, delta_v)
