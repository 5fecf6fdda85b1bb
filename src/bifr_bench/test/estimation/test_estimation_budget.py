"""The uncertainty budget covers the truth on the virtual bench — neither too small nor too large.

Whole runs through the pure cores (bifr_model physics → sensor models → estimator, no
DDS; virtual_runs.py): the fixed test with the tare protocol, the oscillatory test with the
measured constants and the encoder's zero drawn from their stated uncertainties. The truth
is the physics' thrust over exactly the cycles each estimate used.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import virtual_runs as vr

from bifr_bench.estimation.uncertainty import (
    LoadCellZero,
    correlated_standard_error,
    relative_change_uncertainty,
    zero_correction,
    zero_standard_uncertainty,
)
from bifr_bench.sensors.load_cell import LoadCellSettings, tare_window

RUNS = 100                 # per setup; seeds 0..99
STEADY_CYCLES = 15
CYCLE = 1.0 / 6.0
# Motor time: spin-up 1 s, the steady rule's 5 cycles, the measured cycles, a margin.
FIXED_MOTOR = 1.0 + 5 * CYCLE + STEADY_CYCLES * CYCLE + 0.3
# The pendulum settles for ~4 s after a 1 s spin-up; the estimator is fed from 3 s.
OSCILLATORY_DURATION = 3.0 + 6 * CYCLE + STEADY_CYCLES * CYCLE + 2.5


def coverage(errors: np.ndarray) -> tuple[float, float]:
    """Fractions of |error/u| within 1 and within 2."""
    return float(np.mean(np.abs(errors) <= 1.0)), float(np.mean(np.abs(errors) <= 2.0))


@pytest.fixture(scope='module')
def fixed_physics() -> vr.Physics:
    return vr.integrate('A', 'fixed', FIXED_MOTOR)


@pytest.fixture(scope='module')
def fixed_runs(fixed_physics: vr.Physics) -> list[vr.RunResult]:
    return [vr.fixed_run(fixed_physics, seed)[0] for seed in range(RUNS)]


@pytest.fixture(scope='module')
def oscillatory_runs() -> list[vr.RunResult]:
    physics = vr.integrate('A', 'oscillatory', OSCILLATORY_DURATION)
    return [vr.oscillatory_run(physics, seed) for seed in range(RUNS)]


def test_fixed_mean_thrust_is_calibrated(fixed_runs: list[vr.RunResult]) -> None:
    z = np.array([r.normalized_error for r in fixed_runs])
    within_1, within_2 = coverage(z)
    # Measured (100 runs): 1 u 0.71, 2 u 0.97.
    assert 0.58 <= within_1 <= 0.78, within_1
    assert 0.90 <= within_2 <= 1.00, within_2
    for run in fixed_runs:
        e = run.estimate
        assert e.cycle_count >= STEADY_CYCLES and e.zero is not None and e.zero.drift_corrected
        terms = dict(e.budget)
        assert set(terms) == {'statistical', 'zero', 'drift'}
        assert e.thrust_uncertainty == pytest.approx(math.sqrt(sum(u * u for u in terms.values())))
        assert e.thrust_statistical_uncertainty == terms['statistical']


def test_oscillatory_mean_thrust_is_calibrated(oscillatory_runs: list[vr.RunResult]) -> None:
    z = np.array([r.normalized_error for r in oscillatory_runs])
    within_1, within_2 = coverage(z)
    # Measured (100 runs): 1 u 0.64, 2 u 0.94.
    assert 0.58 <= within_1 <= 0.78, within_1
    assert 0.90 <= within_2 <= 1.00, within_2
    for run in oscillatory_runs:
        terms = dict(run.estimate.budget)
        assert {'statistical', 'robot_mass', 'rod_mass', 'gravity', 'pendulum_zero',
                'encoder_quantization'} == set(terms)
        assert run.estimate.zero is None


def test_a_budget_too_large_or_too_small_fails_the_calibration(
        fixed_runs: list[vr.RunResult], oscillatory_runs: list[vr.RunResult]) -> None:
    # The test above can fail both ways: twice or half the budget leaves its bounds.
    for runs in (fixed_runs, oscillatory_runs):
        z = np.array([r.normalized_error for r in runs])
        assert coverage(z / 2.0)[0] > 0.78 or coverage(z / 2.0)[1] > 1.0 - 1e-12
        assert coverage(z * 2.0)[1] < 0.90 or coverage(z * 2.0)[0] < 0.58


def test_the_drift_correction_closes_a_ten_times_larger_drift(
        fixed_physics: vr.Physics) -> None:
    drift = 10 * LoadCellSettings().drift
    corrected, biased, expected = [], [], []
    for seed in range(6):
        run = vr.fixed_run(fixed_physics, seed, drift=drift)[0]
        u = run.estimate.thrust_uncertainty
        assert abs(run.error) <= 3 * u
        assert run.estimate.zero.drift_rate == pytest.approx(drift, rel=0.5)
        corrected.append(run.error / u)
        # Without the zero after the run, the drift since the tare stays in the mean:
        # drift × (mean cycle time − time of the zero before).
        alone = vr.fixed_run(fixed_physics, seed, drift=drift, zero_after=False)[0]
        assert not alone.estimate.zero.drift_corrected
        middle = 0.5 * (run.estimate.stamp + run.estimate.start_time)
        biased.append(alone.error / u)
        expected.append(drift * (middle - alone.estimate.zero.before.time) / u)
    # Averaged over the seeds (σ of a mean of 6 normalized errors: 0.41): the corrected
    # runs are unbiased, the uncorrected ones off by the drift, ~4 u.
    assert abs(np.mean(corrected)) < 1.2
    assert np.mean(biased) == pytest.approx(np.mean(expected), abs=1.2)
    assert np.mean(biased) > 3.0


def test_a_load_cell_gap_of_3_s_restarts_the_mean_and_is_reported() -> None:
    physics = vr.integrate('A', 'fixed', 1.0 + 2.0 + 3.0 + 5 * CYCLE + 12 * CYCLE + 0.3)
    gap = (3.0, 6.0)            # s after the motor start
    rest = 1.0
    final, estimates = vr.fixed_run(physics, 3, gap=gap)
    assert final.estimate.gap_restarts >= 1
    assert final.estimate.start_time >= rest + gap[1]
    for estimate in estimates:
        # No mean spans the gap: it ends before it or starts after it.
        assert estimate.stamp <= rest + gap[0] or estimate.start_time >= rest + gap[1]
    assert any(e.stamp <= rest + gap[0] for e in estimates)      # there was a mean before
    assert abs(final.error) <= 3 * final.estimate.thrust_uncertainty


def test_correlated_standard_error_on_white_and_correlated_noise() -> None:
    rng = np.random.default_rng(4)
    white = rng.normal(0.0, 1.0, (400, 200))
    ratios = [correlated_standard_error(x) / (np.std(x, ddof=1) / np.sqrt(x.size))
              for x in white]
    assert 1.0 <= np.mean(ratios) < 1.15              # never below s/√N, near it
    # AR(1), ρ = 0.8: the true standard error of the mean is s/√N·√((1+ρ)/(1−ρ)) = 3 s/√N.
    errors, means = [], []
    for _ in range(400):
        e = rng.normal(0.0, 1.0, 400)
        x = np.empty_like(e)
        x[0] = e[0] / np.sqrt(1 - 0.64)
        for k in range(1, x.size):
            x[k] = 0.8 * x[k - 1] + e[k]
        errors.append(correlated_standard_error(x))
        means.append(x.mean())
    assert np.mean(errors) == pytest.approx(np.std(means), rel=0.15)
    assert math.isnan(correlated_standard_error(np.array([1.0])))


def test_zero_uncertainty_and_linear_correction() -> None:
    rng = np.random.default_rng(2)
    noise = 5e-4
    zeros = [rng.normal(0.0, noise, 1000) for _ in range(500)]
    u = np.mean([zero_standard_uncertainty(z) for z in zeros])
    assert u == pytest.approx(noise / np.sqrt(1000), rel=0.05)
    assert np.std([z.mean() for z in zeros]) == pytest.approx(u, rel=0.1)
    # A linear drift is removed exactly at any time between the zeros.
    before, after = LoadCellZero(1.0, 0.0, 1e-5), LoadCellZero(11.0, 2e-5, 2e-5)
    correction = zero_correction(before, after, 6.0, 2e-6)
    assert correction.correction == pytest.approx(1e-5)
    assert correction.drift_rate == pytest.approx(2e-6)
    assert correction.zero_uncertainty == pytest.approx(math.hypot(0.5e-5, 1e-5))
    assert correction.drift_uncertainty == 0.0 and correction.drift_corrected
    alone = zero_correction(before, None, 6.0, 2e-6)
    assert alone.correction == 0.0 and alone.drift_uncertainty == pytest.approx(1e-5)


def test_the_tare_window_makes_the_zero_a_third_of_the_run_error() -> None:
    # White noise: 4.5 × the run's length, whatever σ and the rate.
    assert tare_window(5e-4, 1000.0, 5e-4 / math.sqrt(1000.0 * 5.0)) == pytest.approx(22.5)
    # Two zeros of that window at the run's middle: √(½)·σ/√n = u_run/3.
    n = 22.5 * 1000.0
    assert math.sqrt(0.5) * 5e-4 / math.sqrt(n) == pytest.approx(
        5e-4 / math.sqrt(5000.0) / 3.0)


def test_what_both_tests_share_cancels_in_the_change() -> None:
    # The change's u has only the terms of T̄ and f: the normalization's geometry is not
    # a term (it is the same factor in both C_T).
    change = 0.01
    u = relative_change_uncertainty(change, [1e-3, 2e-3, 0.0, 0.0])
    assert u == pytest.approx(1.01 * math.hypot(1e-3, 2e-3))
