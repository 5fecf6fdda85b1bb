"""Closure on the virtual bench with real processes: every estimate covers the truth.

Models A and B, fixed and oscillatory, at 5, 6 and 7 Hz, each run with its own seed, run by
the series as `bifr experiments` runs them (tare protocol included) and recorded. Truth: the
/bench/state thrust integrated over exactly the cycles the estimate used. Every run must
close within 3 u_c, and every robot and frequency's measured change must agree with the
model-predicted change within 3 u of their difference. The pendulum is the rigid one
(`mount:=rigid`), whose path through the estimator this keeps testing; the compliant
preset (the launch files' default) is tested in test_estimator_graph.py and
test_estimation_compliant.py.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from bifr_bench.bag.reader import read_messages
from bifr_bench.estimation.signals import interval_mean
from bifr_bench.experiments.results import ExperimentResult, ModelComparison
from bifr_bench.experiments.series import ExperimentPlan, run_experiment
from bifr_bench.ros.time import to_nanoseconds

pytestmark = pytest.mark.slow

CYCLES = 12
FREQUENCIES = (5.0, 6.0, 7.0)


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
    assert len({r.seed for r in results.values()}) == len(results)   # independent runs
    for (model, setup, frequency), result in results.items():
        error = result.thrust - truth(result)
        assert abs(error) <= 3 * result.thrust_uncertainty, (model, setup, frequency, error)
        # (A loaded machine may drop samples: the mean then restarts after the gap, which
        # gap_restarts reports, and the truth is taken over the cycles after it.)
        if setup == 'fixed':
            assert result.drift_corrected
    for model in ('A', 'B'):
        for frequency in FREQUENCIES:
            row = ModelComparison(model, results[model, 'fixed', frequency],
                                  results[model, 'oscillatory', frequency])
            print(f'{model} {frequency:g} Hz: measured {100 * row.measured_change:+.3f} ± '
                  f'{100 * row.measured_change_uncertainty:.3f} %, predicted '
                  f'{100 * row.modelled_change:+.3f} ± {100 * row.modelled_change_uncertainty:.3f}'
                  f' %, difference {row.difference / row.difference_uncertainty:+.2f} u')
            assert abs(row.difference) <= 3 * row.difference_uncertainty
