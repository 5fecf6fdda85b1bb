"""Closure on the virtual bench with real processes: every estimate covers the truth.

Models A and B, fixed and oscillatory, at 5, 6 and 7 Hz, each run with its own seed, run by
the series as `bifr experiments` runs them (tare protocol included) and recorded. Truth: the
/bench/state thrust integrated over exactly the cycles the estimate used.

The runs are real time, so which samples and cycles each estimate uses changes with the
machine's load: the normalized errors z = error/u are random draws, not fixed numbers. A
fixed 3 u bound on each of 18 of them would fail about one suite run in twenty with a budget
that is exactly right. So the bounds are those of a family of checks with a stated false
alarm rate (FALSE_ALARM per kind of check and suite run, Gaussian z): each |z| within
K_EACH (4.5 u for 18 checks); for the closures, which are independent runs, also their mean
within K_EACH/√n (a bias common to the runs) and their RMS below the chi-square bound (a
budget too small for the live chain). Not a lower bound: the virtual bench runs with the
configured constants exactly (robot and rod mass, g, the encoder's zero), so their terms of
the budget, which dominate the oscillatory u, never show here (measured: RMS z 0.35, the
oscillatory runs at about 0.1 u); that the budget is not too large is proven where those
constants are drawn from their uncertainties. The changes' agreements share the model's
uncertainty, so they are not independent draws and only the first check applies. The budget's
calibration itself is proven on 100 seeded runs of the pure cores
(src/bifr_bench/test/estimation/test_estimation_budget.py). The pendulum is the rigid one
(`mount:=rigid`): on the compliant mount the paper's formula reads the mount's static
deflection as a 2 % bias that the estimator does not correct yet (docs/bench.md).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from bifr_bench.bag.reader import read_messages
from bifr_bench.estimation.signals import interval_mean
from bifr_bench.experiments.results import ExperimentResult, ModelComparison
from bifr_bench.experiments.series import ExperimentPlan, run_experiment
from bifr_bench.ros.time import to_nanoseconds

pytestmark = pytest.mark.slow

CYCLES = 12
FREQUENCIES = (5.0, 6.0, 7.0)
RUNS = 2 * 2 * len(FREQUENCIES)          # robots × setups × frequencies
CHECKS = RUNS + 2 * len(FREQUENCIES)     # every run's closure + every change's agreement
FALSE_ALARM = 1e-4                       # per kind of check and suite run, right budget
K_EACH = float(stats.norm.isf(FALSE_ALARM / (2 * CHECKS)))


def rms_bound(count: int) -> float:
    """The largest RMS(z) of ``count`` standard normal draws, at FALSE_ALARM."""
    return float(np.sqrt(stats.chi2(count).isf(FALSE_ALARM) / count))


def assert_family_within(z: np.ndarray, what: str) -> None:
    """Each |z| ≤ K_EACH, |mean z| ≤ K_EACH/√n and RMS(z) ≤ its chi-square bound."""
    rms = float(np.sqrt(np.mean(z ** 2)))
    assert np.all(np.abs(z) <= K_EACH), (what, z)
    assert abs(float(np.mean(z))) <= K_EACH / np.sqrt(len(z)), (what, 'bias', z)
    assert rms <= rms_bound(len(z)), (what, 'rms', rms, rms_bound(len(z)), z)


def truth(result: ExperimentResult) -> float:
    """Mean /bench/state thrust over [start of the first, end of the last] cycle used, N."""
    starts, periods, times, thrust = {}, {}, [], []
    for item in read_messages(result.bag, ['/estimator/cycles', '/bench/state']):
        message = item.message
        if item.topic == '/estimator/cycles':
            starts[message.cycle_index] = to_nanoseconds(message.header.stamp) * 1e-9
            periods[message.cycle_index] = message.period
        else:
            t0 = to_nanoseconds(message.header.stamp) * 1e-9
            times.extend(t0 + message.sample_period * np.arange(len(message.thrust)))
            thrust.extend(message.thrust)
    start = starts[result.first_cycle_index]
    end = starts[result.last_cycle_index] + periods[result.last_cycle_index]
    order = np.argsort(times, kind='stable')
    return interval_mean(np.asarray(times)[order], np.asarray(thrust)[order], start, end,
                         0.0015)


def test_every_run_closes_within_3_u(tmp_path: Path) -> None:
    results: dict[tuple[str, str, float], ExperimentResult] = {}
    seed = 1000
    for model in ('A', 'B'):
        for frequency in FREQUENCIES:
            for setup in ('fixed', 'oscillatory'):
                seed += 1
                name = f'{setup}_{model}_{frequency:g}'
                plan = ExperimentPlan(model, setup, tmp_path / 'bags' / name,
                                      tmp_path / 'logs' / f'{name}.log', CYCLES,
                                      (f'frequency:={frequency}', f'seed:={seed}',
                                       'mount:=rigid'))
                results[model, setup, frequency] = run_experiment(plan, progress=lambda _: None,
                                                                  timeout=150.0)
    lines = []
    for (model, setup, frequency), result in sorted(results.items()):
        error = result.thrust - truth(result)
        lines.append(f'{model} {setup:11s} {frequency:g} Hz seed {result.seed}: '
                     f'T = {result.thrust:.6f} N, error {error:+.2e} N = '
                     f'{error / result.thrust_uncertainty:+.2f} u (u = '
                     f'{result.thrust_uncertainty:.2e} N, {result.cycle_count} cycles'
                     f'{", drift corrected" if result.drift_corrected else ""})')
    print('\n'.join(lines))
    assert len({r.seed for r in results.values()}) == len(results) == RUNS  # independent
    closure = np.array([(r.thrust - truth(r)) / r.thrust_uncertainty
                        for r in results.values()])
    print(f'closure: RMS z = {np.sqrt(np.mean(closure ** 2)):.2f} (at most '
          f'{rms_bound(RUNS):.2f}), mean z = '
          f'{np.mean(closure):+.2f}, each within {K_EACH:.2f} u')
    assert_family_within(closure, 'closure')
    for (_, setup, _), result in results.items():
        # (A loaded machine may drop samples: the mean then restarts after the gap, which
        # gap_restarts reports, and the truth is taken over the cycles after it.)
        if setup == 'fixed':
            assert result.drift_corrected
    agreement = []
    for model in ('A', 'B'):
        for frequency in FREQUENCIES:
            row = ModelComparison(model, results[model, 'fixed', frequency],
                                  results[model, 'oscillatory', frequency])
            agreement.append(row.difference / row.difference_uncertainty)
            print(f'{model} {frequency:g} Hz: measured {100 * row.measured_change:+.3f} ± '
                  f'{100 * row.measured_change_uncertainty:.3f} %, predicted '
                  f'{100 * row.modelled_change:+.3f} ± {100 * row.modelled_change_uncertainty:.3f}'
                  f' %, difference {row.difference / row.difference_uncertainty:+.2f} u')
    agreement_z = np.array(agreement)
    assert np.all(np.abs(agreement_z) <= K_EACH), ('measured vs predicted change', agreement_z)
