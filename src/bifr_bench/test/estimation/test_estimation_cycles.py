"""Segmentation of φ(t) into cycles, sub-sample maxima, Fourier resampling on the grid."""

import numpy as np
import pytest

from bifr_bench.estimation.cycles import (
    CycleSegmenter,
    evaluate_periodic,
    fit_periodic,
    parabola_bias,
    phase_grid,
    refine_maximum,
)


def maxima(segmenter, times, values):
    found = [segmenter.add(t, v) for t, v in zip(times.tolist(), values.tolist(), strict=True)]
    return np.array([m.time for m in found if m is not None])


def test_refined_maximum_is_the_vertex_of_a_parabola():
    t = np.linspace(0.0, 0.03, 7)
    assert refine_maximum(t, 1 - (t - 0.0137) ** 2) == pytest.approx(0.0137, abs=1e-12)
    # Not concave: the discrete maximum is kept.
    assert refine_maximum(t, (t - 0.0137) ** 2) == pytest.approx(0.03)


def test_maxima_of_a_noisy_flapping_angle_are_found_once_each_and_precisely():
    rng = np.random.default_rng(4)
    t = np.arange(0.0, 10.0, 1 / 200) + 0.0013
    frequency = 6.0
    phi = 0.5 * np.cos(2 * np.pi * frequency * t) + rng.normal(0.0, 3e-3, t.size)
    found = maxima(CycleSegmenter(0.03), t, phi)
    truth = np.arange(1, 60) / frequency   # t = 0 sits on a maximum: not a confirmed one
    assert found.size == truth.size
    errors = found - truth
    assert np.max(np.abs(errors)) < 1e-3          # s, a fifth of a frame
    assert np.std(errors) < 3e-4


def test_noise_below_the_hysteresis_makes_no_false_maximum():
    rng = np.random.default_rng(5)
    t = np.arange(0.0, 5.0, 1 / 200)
    # Large noise (0.06 rad peak-to-peak ≈ 6 % of the stroke) on a slow stroke.
    phi = 0.5 * np.cos(2 * np.pi * 2.0 * t) + rng.uniform(-0.03, 0.03, t.size)
    # The hysteresis floor (used before the first swing) must exceed the noise too.
    found = maxima(CycleSegmenter(0.03, min_hysteresis=0.08), t, phi)
    assert found.size == 9
    np.testing.assert_allclose(found, np.arange(1, 10) / 2.0, atol=0.02)


def test_a_resting_wing_makes_no_cycle():
    rng = np.random.default_rng(6)
    t = np.arange(0.0, 3.0, 1 / 200)
    assert maxima(CycleSegmenter(0.03), t, 0.4 + rng.normal(0.0, 3e-3, t.size)).size == 0


def test_a_gap_starts_a_new_epoch_and_no_maximum_spans_it():
    t = np.arange(0.0, 4.0, 1 / 200)
    keep = (t < 1.05) | (t > 1.30)
    segmenter = CycleSegmenter(0.03)
    found = []
    for time, value in zip(t[keep], np.cos(2 * np.pi * 6 * t[keep]), strict=True):
        maximum = segmenter.add(time, value)
        if maximum is not None:
            found.append((maximum.time, segmenter.epoch))
    assert segmenter.epoch == 1
    before = [m for m, e in found if e == 0]
    after = [m for m, e in found if e == 1]
    np.testing.assert_allclose(before, np.arange(1, 7) / 6, atol=1e-3)
    # After the restart the first maximum counted is the first one *seen rising to*.
    np.testing.assert_allclose(after[0], 8 / 6, atol=1e-3)


def test_fourier_fit_reproduces_a_trigonometric_polynomial_and_its_rate():
    period, start = 0.17, 2.0
    t = start + np.sort(np.random.default_rng(7).uniform(0, period, 40))

    def signal(time):
        theta = 2 * np.pi * (time - start) / period
        return 0.1 + 0.5 * np.cos(theta) - 0.05 * np.sin(3 * theta)

    coefficients = fit_periodic(t, signal(t), start, period, 5)
    grid = phase_grid(64)
    values, rates = evaluate_periodic(coefficients, grid, period)
    theta = 2 * np.pi * grid
    np.testing.assert_allclose(values, signal(start + grid * period), atol=1e-12)
    expected = (2 * np.pi / period) * (-0.5 * np.sin(theta) - 0.15 * np.cos(3 * theta))
    np.testing.assert_allclose(rates, expected, atol=1e-10)


def test_phase_grid_is_periodic_and_starts_at_zero():
    grid = phase_grid(128)
    assert grid[0] == 0.0 and grid[-1] == pytest.approx(127 / 128) and grid.size == 128


def test_parabola_bias_on_an_asymmetric_stroke_is_measured_and_removable():
    frequency, dt = 6.0, 1 / 200

    def stroke(t):   # skewed about its maximum at t = 0: φ ≈ φ₀(1 − θ²/2 − 0.2 θ³)
        theta = 2 * np.pi * frequency * t
        return 0.5 * np.cos(theta + 0.4 * (1 - np.cos(theta)))

    true_peak = 0.0
    segmenter = CycleSegmenter(0.03)
    t = np.arange(-1.0, 0.5, dt) + 0.0021
    found = [m for m in (segmenter.add(a, b) for a, b in zip(t, stroke(t), strict=True))
             if m is not None]
    maximum = min(found, key=lambda m: abs(m.time - true_peak))
    period = 1 / frequency
    cycle = (t >= maximum.time) & (t <= maximum.time + period)
    coefficients = fit_periodic(t[cycle], stroke(t[cycle]), maximum.time, period, 5)
    bias = parabola_bias(coefficients, maximum.time, period, maximum.sample_times)
    assert abs(maximum.time - true_peak) > 2e-4     # the parabola alone is off…
    assert abs(maximum.time - bias - true_peak) < 2e-5   # …and the correction removes it
