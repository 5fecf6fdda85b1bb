"""Resampling, phase averaging and Fourier shifting of cycles."""

from __future__ import annotations

import numpy as np
import pytest
from bifr_model.cycles import fourier_shift, phase_average, resample_cycle
from bifr_model.errors import InputError


def _signal(p: np.ndarray) -> np.ndarray:
    return np.sin(2 * np.pi * p) + 0.3 * np.cos(6 * np.pi * p)


def test_fourier_shift_is_exact_for_band_limited_cycles() -> None:
    grid = np.arange(32) / 32
    assert np.allclose(fourier_shift(_signal(grid), 0.123), _signal(grid + 0.123), atol=1e-13)


def test_resample_non_uniform_cycle() -> None:
    rng = np.random.default_rng(2)
    p = rng.permutation(np.sort(rng.uniform(0, 1, 90)))
    got = resample_cycle(p, _signal(p), 50)
    assert np.allclose(got, _signal(np.arange(50) / 50), atol=1e-5)
    grid = np.arange(50) / 50
    assert np.array_equal(resample_cycle(grid, _signal(grid), 50), _signal(grid))
    with pytest.raises(InputError, match='share the phase'):
        resample_cycle(np.r_[grid, 0.5], np.r_[_signal(grid), 0.0], 50)


def test_phase_average_bins_many_cycles() -> None:
    period = 0.2
    t = np.arange(16 * 7) * period / 16
    noise = np.random.default_rng(0).normal(scale=1e-3, size=t.size)
    got = phase_average(t, _signal(t / period) + noise, period, 16)
    assert np.allclose(got, _signal(np.arange(16) / 16), atol=2e-3)
    with pytest.raises(InputError, match='has no sample'):
        phase_average(t[:5], t[:5], period, 16)
