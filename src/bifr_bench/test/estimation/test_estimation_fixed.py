"""The fixed test end to end: tare, spin-up of the frequency, mean of the load cell."""

import estimation_signals as sig
import numpy as np
import pytest

from bifr_bench.estimation import run_offline


@pytest.fixture(scope='module')
def run():
    return sig.fixed_run(duration=8.0)


@pytest.fixture(scope='module')
def result(run):
    return sig.collect(run_offline(sig.settings('fixed', tare_duration=0.8),
                                   load_cell=run.load_cell, markers=run.markers,
                                   stroboscope=run.stroboscope))


def test_mean_thrust_is_the_true_mean_force_after_the_tare(result):
    final = result.means[-1]
    assert final.thrust == pytest.approx(0.07, rel=0.01)
    assert final.thrust == pytest.approx(0.07, rel=3e-3)   # measured: ~1e-3
    assert final.mean_pendulum_angle == 0.0 and final.setup == 'fixed'
    assert final.flapping_frequency == pytest.approx(6.0, rel=0.005)
    assert final.thrust_coefficient == pytest.approx(sig.thrust_coefficient(0.07, 6.0), rel=0.01)


def test_without_tare_the_offset_is_in_the_mean_and_a_known_offset_removes_it(run):
    outputs = run_offline(sig.settings('fixed'), load_cell=run.load_cell, markers=run.markers)
    assert sig.collect(outputs).means[-1].thrust == pytest.approx(0.07 + 0.15, rel=0.01)
    outputs = run_offline(sig.settings('fixed', load_cell_offset=0.15), load_cell=run.load_cell,
                          markers=run.markers)
    assert sig.collect(outputs).means[-1].thrust == pytest.approx(0.07, rel=0.01)


def test_fixed_test_is_steady_once_the_frequency_is(run, result):
    steady = [c for c in result.cycles if c.steady]
    assert not result.cycles[0].steady
    assert result.cycles[0].frequency < 5.7        # still spinning up
    for cycle in steady:
        assert cycle.frequency == pytest.approx(6.0, rel=0.01)
    assert result.means[-1].cycle_count == len(steady) >= 25


def test_thrust_profile_and_cycle_means(run, result):
    starts = run.cycle_starts()
    for cycle in (c for c in result.cycles if c.steady):
        k = int(np.argmin(np.abs(starts - cycle.start_time)))
        times = starts[k] + cycle.phase * (starts[k + 1] - starts[k])
        truth = run.force(times)
        assert np.sqrt(np.mean((cycle.thrust - truth) ** 2)) < 0.03 * 0.07
        assert cycle.mean_thrust == pytest.approx(0.07, rel=0.01)
        np.testing.assert_array_equal(cycle.delta_v, 0.0)
        assert cycle.mean_pendulum_angle == 0.0


def test_load_cell_stopping_for_two_seconds_and_restarting(run, result):
    keep = (run.load_cell[0] < 4.0) | (run.load_cell[0] >= 6.0)
    # Stale after 0.5 s, well inside the 2 s stop (the default, 2 s, is sized for streams
    # lagging live on a loaded machine, docs/estimator.md).
    outputs = run_offline(sig.settings('fixed', tare_duration=0.8, staleness_timeout=0.5),
                          load_cell=(run.load_cell[0][keep], run.load_cell[1][keep]),
                          markers=run.markers, stroboscope=run.stroboscope)
    faulty = sig.collect(outputs)
    final = faulty.diagnostics[-1]
    assert final.streams['load_cell'].gaps == 1 and final.streams['load_cell'].dropped == {}
    assert any(d.streams['load_cell'].stale for d in faulty.diagnostics if 4.6 < d.time < 6.0)
    incomplete = {c.index for c in faulty.cycles if np.isnan(c.mean_thrust)}
    assert final.cycles_incomplete == len(incomplete) > 0
    for cycle in faulty.cycles:
        touched = cycle.end_time > 4.0 and cycle.start_time < 6.0
        assert (cycle.index in incomplete) == touched and not (touched and cycle.steady)
    reference = {c.index: c for c in result.cycles}
    for cycle in (c for c in faulty.cycles if c.start_time > 6.0):
        assert cycle.mean_thrust == reference[cycle.index].mean_thrust
    assert faulty.means[-1].thrust == pytest.approx(0.07, rel=0.01)
    # The running mean restarted at the hole: it holds the steady cycles after it only,
    # and says so.
    assert final.mean_resets == 1 and final.gap_restarts == faulty.means[-1].gap_restarts == 1
    after = [c for c in faulty.cycles if c.steady and c.start_time > 6.0
             and c.index <= faulty.means[-1].last_cycle_index]
    assert faulty.means[-1].cycle_count == len(after)
    assert faulty.means[-1].start_time > 6.0
    assert all(m.stamp < 4.0 or m.start_time > 6.0 for m in faulty.means)
