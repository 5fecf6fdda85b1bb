"""The online Savitzky–Golay differentiator: latency, noise gain, pass band, gaps."""

import numpy as np
import pytest

from bifr_bench.estimation.differentiator import SavitzkyGolayDifferentiator


def feed(differentiator, times, values):
    for t, v in zip(times.tolist(), values.tolist(), strict=True):
        differentiator.add(t, v)
    times, (smoothed, rate) = differentiator.output.take_new()
    return times, smoothed, rate


def test_cubic_is_differentiated_exactly_with_compensated_stamps():
    differentiator = SavitzkyGolayDifferentiator(1e-3, 31, 3, 0.005)
    t = np.arange(0.0, 0.5, 1e-3)
    times, smoothed, rate = feed(differentiator, t, 2 * t ** 3 - t ** 2 + 0.5 * t)
    assert differentiator.latency == pytest.approx(0.015)
    # The output for time t leaves once t + latency has been fed.
    assert times[0] == pytest.approx(0.015) and times[-1] == pytest.approx(t[-1] - 0.015)
    np.testing.assert_allclose(smoothed, 2 * times ** 3 - times ** 2 + 0.5 * times, atol=1e-12)
    np.testing.assert_allclose(rate, 6 * times ** 2 - 2 * times + 0.5, atol=1e-9)


def test_noise_gain_is_the_measured_noise_of_the_derivative():
    differentiator = SavitzkyGolayDifferentiator(1e-3, 31, 3, 0.005)
    rng = np.random.default_rng(0)
    t = np.arange(0.0, 20.0, 1e-3)
    sigma = 1e-4
    _, _, rate = feed(differentiator, t, rng.normal(0.0, sigma, t.size))
    assert differentiator.noise_gain == pytest.approx(50.39, rel=1e-3)  # 1/s, N = 31
    assert np.std(rate) == pytest.approx(differentiator.noise_gain * sigma, rel=0.03)


def test_pass_band_matches_a_measured_sinusoid():
    differentiator = SavitzkyGolayDifferentiator(1e-3, 31, 3, 0.005)
    t = np.arange(0.0, 2.0, 1e-3)
    for frequency in (12.0, 24.0):
        differentiator.reset()
        _, _, rate = feed(differentiator, t, np.sin(2 * np.pi * frequency * t))
        expected = differentiator.derivative_gain(frequency) * 2 * np.pi * frequency
        assert np.max(np.abs(rate)) == pytest.approx(expected, rel=2e-3)
        differentiator.output.clear()
    assert differentiator.derivative_gain(np.array([12.0]))[0] > 0.996
    assert differentiator.derivative_gain(np.array([24.0]))[0] > 0.95


def test_jitter_and_a_missing_sample_are_absorbed_by_the_grid():
    differentiator = SavitzkyGolayDifferentiator(1e-3, 31, 3, 0.005)
    rng = np.random.default_rng(1)
    t = np.arange(0.0, 1.0, 1e-3) + rng.uniform(-2e-4, 2e-4, 1000)
    keep = np.ones(t.size, dtype=bool)
    keep[[300, 301, 600]] = False
    times, _, rate = feed(differentiator, t[keep], np.sin(2 * np.pi * 6 * t[keep]))
    np.testing.assert_allclose(np.diff(times), 1e-3, atol=1e-12)
    np.testing.assert_allclose(rate, 2 * np.pi * 6 * np.cos(2 * np.pi * 6 * times), atol=0.05)
    assert differentiator.restarts == 0


def test_a_gap_restarts_the_filter_without_bridging_it():
    differentiator = SavitzkyGolayDifferentiator(1e-3, 31, 3, 0.005)
    t = np.concatenate([np.arange(0.0, 0.2, 1e-3), np.arange(0.3, 0.5, 1e-3)])
    times, _, rate = feed(differentiator, t, 3 * t)
    assert differentiator.restarts == 1
    assert not np.any((times > 0.2 - 0.015) & (times < 0.3 + 0.015))
    np.testing.assert_allclose(rate, 3.0, atol=1e-9)


def test_a_stamp_that_does_not_advance_is_ignored():
    differentiator = SavitzkyGolayDifferentiator(1e-3, 5, 3, 0.005)
    for t in (0.0, 0.001, 0.002, 0.002, 0.001, 0.003, 0.004, 0.005):
        differentiator.add(t, t)
    times, _ = differentiator.output.take_new()
    np.testing.assert_allclose(times, [0.002, 0.003])


def test_invalid_parameters_are_rejected():
    with pytest.raises(ValueError, match='odd'):
        SavitzkyGolayDifferentiator(1e-3, 30, 3, 0.005)
    with pytest.raises(ValueError, match='max_gap'):
        SavitzkyGolayDifferentiator(1e-3, 31, 3, 1e-4)
