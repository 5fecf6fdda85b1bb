"""The estimator on the compliant mount (the config's preset), offline: physics → sensor
models → estimator, no DDS (the real-process version is in test/test_estimator_graph.py).

- Δv at the robot from markers 1 & 2 (which ride with the robot's deflection q) within 5 %
  RMS of the true Δv = (l·γ̇ + q̇)·cos β, pooled over the steady cycles;
- its bending part (markers − encoder) is the mount's, q̇, and is reported;
- T̄ from the moment balance about the hinge, corrected for the static deflection, within
  its stated uncertainty of the truth, and without the correction the truth would be
  missed by the 2 % the correction removes.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import virtual_runs as vr

from bifr_bench.estimation.mean_thrust import hinge_thrust, pendulum_thrust

SEEDS = (1, 2)


@pytest.fixture(scope='module', params=['A', 'B'])
def physics(request: pytest.FixtureRequest) -> vr.Physics:
    return vr.integrate(request.param, 'oscillatory', 10.0, mount='spring')


def _steady(run: vr.RunResult) -> list:
    return [c for c in run.cycles if c.steady]


@pytest.mark.parametrize('seed', SEEDS)
def test_delta_v_from_the_markers_is_the_robots(physics: vr.Physics, seed: int) -> None:
    assert physics.settings.compliant
    run = vr.oscillatory_run(physics, seed, feed_from=4.0)
    steady = _steady(run)
    assert len(steady) >= 10
    samples = physics.samples
    errors, truths, bending, hinge_truth = [], [], [], []
    for cycle in steady:
        grid = cycle.start_time + cycle.phase * cycle.period
        true = np.interp(grid, samples.time, samples.delta_v)
        errors.append(cycle.delta_v - true)
        truths.append(true)
        bending.append(cycle.delta_v - cycle.hinge_delta_v)
        hinge_truth.append(np.interp(grid, samples.time, samples.mount_deflection_rate))
    rms = float(np.sqrt(np.mean(np.square(truths))))
    error = float(np.sqrt(np.mean(np.square(errors))))
    assert error < 0.05 * rms, f'Δv error {error / rms:.2%} of its RMS'
    # The bending part is the mount's own velocity q̇ (β = 0), seen by the markers only.
    bending_error = float(np.sqrt(np.mean(np.square(np.subtract(bending, hinge_truth)))))
    assert bending_error < 0.05 * float(np.sqrt(np.mean(np.square(hinge_truth))))


@pytest.mark.parametrize('seed', SEEDS)
def test_mean_thrust_closes_on_the_truth_within_its_uncertainty(physics: vr.Physics,
                                                                seed: int) -> None:
    run = vr.oscillatory_run(physics, seed, feed_from=4.0)
    terms = dict(run.estimate.budget)
    assert terms['mount_stiffness'] > 0
    assert abs(run.normalized_error) <= 1.0, (
        f'T̄ {run.estimate.thrust:.6g} N, truth {run.truth:.6g} N, '
        f'u {run.estimate.thrust_uncertainty:.3g} N')


def test_the_static_deflection_correction_is_what_the_truth_needs(physics: vr.Physics) -> None:
    """With the true constants the corrected T̄ meets the truth to 0.1 %; the paper's
    uncorrected formula misses it by 1.5–2.5 % (the deflection's weight moment)."""
    exact = dataclasses.replace(physics.settings, robot_mass_uncertainty=0.0,
                                rod_mass_uncertainty=0.0, gravity_uncertainty=0.0,
                                pendulum_zero_uncertainty=0.0)
    run = vr.oscillatory_run(dataclasses.replace(physics, settings=exact), 1, feed_from=4.0)
    assert run.estimate.thrust == pytest.approx(run.truth, rel=1e-3)
    s = exact
    gamma_0 = run.estimate.mean_pendulum_angle
    paper = float(pendulum_thrust(gamma_0, s.robot_mass, s.rod_mass, s.gravity))
    assert hinge_thrust(gamma_0, s) == pytest.approx(run.estimate.thrust, rel=1e-12)
    assert -0.025 < paper / run.truth - 1 < -0.015


def test_the_bending_part_is_in_the_diagnostics(physics: vr.Physics) -> None:
    from bifr_bench.estimation import run_offline

    samples = physics.samples
    feed = samples.time >= 4.0
    time = samples.time[feed]
    markers = vr._markers(physics, time, samples.pendulum_angle[feed],
                          samples.flapping_angle[feed], 1, samples.mount_deflection[feed])
    outputs = run_offline(physics.settings, encoder=(time, samples.pendulum_angle[feed]),
                          markers=markers)
    diagnostics = outputs[-1].diagnostics
    values = diagnostics.key_values()
    assert float(values['delta_v.bending_rms']) == pytest.approx(diagnostics.delta_v_bending_rms,
                                                                rel=1e-5)
    true = float(np.sqrt(np.mean(samples.mount_deflection_rate[feed][-2000:] ** 2)))
    assert diagnostics.delta_v_bending_rms == pytest.approx(true, rel=0.1)
    # The sensor Δv came from, for the predicted change's u (experiments.results).
    assert values['delta_v.source'] == 'markers'
