"""The oscillatory test end to end on a synthetic pendulum: T̄, Δv, f, spin-up, γ check."""

import estimation_signals as sig
import numpy as np
import pytest

from bifr_bench.estimation import run_offline


@pytest.fixture(scope='module')
def run():
    return sig.oscillatory_run(duration=10.0)


@pytest.fixture(scope='module')
def result(run):
    return sig.collect(run_offline(sig.settings(), encoder=run.encoder, markers=run.markers,
                                   load_cell=run.load_cell, stroboscope=run.stroboscope))


def test_mean_thrust_is_the_moment_balance_of_the_true_mean_angle(result):
    final = result.means[-1]
    truth = sig.true_mean_thrust(0.3)
    assert final.thrust == pytest.approx(truth, rel=0.01)
    assert final.thrust == pytest.approx(truth, rel=1e-3)   # measured: ~1e-4
    assert final.mean_pendulum_angle == pytest.approx(0.3, abs=3e-4)
    assert final.thrust_coefficient == pytest.approx(sig.thrust_coefficient(truth, 6.0), rel=0.01)
    assert 0 < final.thrust_standard_error < 1e-3 * truth
    assert final.thrust_coefficient_standard_error > 0
    assert final.setup == 'oscillatory' and final.robot_model == 'A'
    # Published per steady cycle as running values.
    assert [m.cycle_count for m in result.means] == list(range(1, len(result.means) + 1))
    assert [m.last_cycle_index for m in result.means] == [c.index for c in result.cycles
                                                          if c.steady]


def test_frequency_from_the_cycle_periods(result):
    final = result.means[-1]
    assert final.flapping_frequency == pytest.approx(6.0, rel=0.005)
    assert final.flapping_frequency == pytest.approx(6.0, rel=5e-4)   # measured: ~3e-6
    assert final.stroboscope_frequency == 6.0
    assert abs(result.diagnostics[-1].frequency_disagreement) < 0.005
    # The rigid pendulum's Δv is the encoder's l·γ̇ (for the predicted change's u).
    assert result.diagnostics[-1].key_values()['delta_v.source'] == 'encoder'
    for cycle in result.cycles:
        assert cycle.frequency == pytest.approx(6.0, rel=0.01)


def test_spin_up_cycles_are_flagged_and_left_out_of_the_means(run, result):
    steady = [c for c in result.cycles if c.steady]
    first = steady[0]
    # Every cycle before the first steady one is not steady, and the pendulum was still
    # visibly rising then: the mean angle of the first cycles is far from γ₀.
    assert all(not c.steady for c in result.cycles if c.index < first.index)
    assert result.cycles[0].mean_pendulum_angle < 0.2
    assert first.start_time > 4 * 0.4   # several rise times
    assert all(c.steady for c in result.cycles if c.index > first.index)
    assert result.means[-1].cycle_count == len(steady)
    assert result.diagnostics[-1].mean_resets == 0
    # The mean only contains settled cycles: their angles are within the tolerance.
    angles = np.array([c.mean_pendulum_angle for c in steady])
    assert np.ptp(angles) < 2e-3


def test_delta_v_profile_on_the_phase_grid_matches_the_analytic_one(run, result):
    starts = run.cycle_starts()
    worst = 0.0
    for cycle in (c for c in result.cycles if c.steady):
        k = int(np.argmin(np.abs(starts - cycle.start_time)))
        # Against the truth on the *true* cycle: segmentation errors count too.
        times = starts[k] + cycle.phase * (starts[k + 1] - starts[k])
        truth = run.delta_v(times)
        worst = max(worst, np.sqrt(np.mean((cycle.delta_v - truth) ** 2)) / np.max(np.abs(truth)))
    assert worst < 0.05     # measured: ~0.02


def test_cycles_start_at_the_maximum_of_the_flapping_angle(run, result):
    starts = run.cycle_starts()
    errors = np.array([c.start_time - starts[np.argmin(np.abs(starts - c.start_time))]
                       for c in result.cycles])
    assert np.max(np.abs(errors)) < 1e-3          # s; the cycle is 167 ms
    for cycle in result.cycles[-5:]:
        assert cycle.flapping_angle[0] == pytest.approx(sig.PHI_0, abs=0.01)
        assert np.argmax(cycle.flapping_angle) in (0, cycle.phase.size - 1)
        # Down-stroke first: φ falls from t/τ = 0 to 0.5.
        assert cycle.flapping_angle[cycle.phase.size // 2] == pytest.approx(-sig.PHI_0, abs=0.01)
        assert cycle.flapping_rate[cycle.phase.size // 4] == pytest.approx(
            -sig.PHI_0 * 2 * np.pi * 6.0, rel=0.03)
        assert cycle.thrust.size == 0 and np.isnan(cycle.mean_thrust)


def test_delta_v_stream_is_latency_compensated_and_accurate(run, result):
    later = result.delta_v_time > 3.0
    truth = run.delta_v(result.delta_v_time[later])
    error = result.delta_v[later] - truth
    assert np.sqrt(np.mean(error ** 2)) < 0.01 * np.max(np.abs(truth))   # measured: 0.4 %
    np.testing.assert_allclose(np.diff(result.delta_v_time), 1e-3, atol=1e-9)
    np.testing.assert_allclose(result.delta_v_angle, run.pendulum_angle(result.delta_v_time),
                               atol=1e-4)   # 2 % of the 5 mrad vibration


def test_marker_angle_agrees_with_the_encoder_within_the_sensor_noise(result):
    diagnostics = result.diagnostics[-1]
    # Noise of γ from markers: σ√2 (1/b_rod² + 1/b_horizon²)^½ with b = 0.2 m, σ = 0.1 mm;
    # the encoder's quantization (2.8e-5 rad RMS) is negligible beside it.
    expected = sig.MARKER_NOISE * np.sqrt(2) * np.sqrt(2 / 0.2 ** 2)
    assert diagnostics.pendulum_angle_comparisons == 200
    assert diagnostics.pendulum_angle_disagreement_rms == pytest.approx(expected, rel=0.25)
    assert abs(diagnostics.pendulum_angle_disagreement_mean) < 3 * expected / np.sqrt(200)
    assert diagnostics.warnings == ()


def test_a_new_operating_point_starts_a_new_mean():
    # The motor is turned up at 6 s: the pendulum rises from 0.3 to 0.34 rad.
    run = sig.Run('oscillatory', 12.0, 6.0, 0.3, 0.4, 5e-3, 0.0, 0.0, 0.0, 0.0, 3,
                  step_time=6.0, gamma_1=0.34)
    result = sig.collect(run_offline(sig.settings(), encoder=run.encoder, markers=run.markers))
    assert result.diagnostics[-1].mean_resets == 1
    before = [m for m in result.means if m.stamp < 6.0][-1]
    final = result.means[-1]
    assert before.thrust == pytest.approx(sig.true_mean_thrust(0.3), rel=0.01)
    assert final.thrust == pytest.approx(sig.true_mean_thrust(0.34), rel=0.01)
    # The new mean holds exactly the steady cycles of the new point; the transition is
    # not steady.
    assert final.cycle_count == sum(1 for c in result.cycles if c.steady and c.start_time > 6.0)
    assert all(not c.steady for c in result.cycles if 6.0 < c.start_time < 6.0 + 4 * 0.4)
