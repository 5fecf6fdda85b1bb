"""The real world: NaN, occlusions, disorder, duplicates, outages, no stroboscope.

Each case injects one kind of fault into a clean synthetic oscillatory run and checks that
nothing raises, that the counters count exactly what was injected, and that the clean
cycles after the fault are the clean run's cycles.
"""

import math

import estimation_signals as sig
import numpy as np
import pytest

from bifr_bench.estimation import Estimator, run_offline


@pytest.fixture(scope='module')
def run():
    return sig.oscillatory_run(duration=8.0, seed=11)


def streams(run):
    return {'encoder': run.encoder, 'markers': run.markers, 'stroboscope': run.stroboscope}


def estimate(**kwargs):
    return sig.collect(run_offline(sig.settings(), **kwargs))


@pytest.fixture(scope='module')
def clean(run):
    return estimate(**streams(run))


def by_index(cycles):
    return {c.index: c for c in cycles}


def assert_same_cycles_after(result, clean, after: float):
    """Cycles starting after ``after`` are the clean run's (same index, start, values)."""
    reference = by_index(clean.cycles)
    later = [c for c in result.cycles if c.start_time > after]
    assert later, 'no cycle after the fault'
    for cycle in later:
        twin = reference[cycle.index]
        assert cycle.start_time == pytest.approx(twin.start_time, abs=1e-9)
        assert cycle.mean_pendulum_angle == pytest.approx(twin.mean_pendulum_angle, abs=1e-9)
        np.testing.assert_allclose(cycle.delta_v, twin.delta_v, atol=1e-9)
        np.testing.assert_allclose(cycle.flapping_angle, twin.flapping_angle, atol=1e-9)


def assert_final_mean_correct(result):
    final = result.means[-1]
    assert final.thrust == pytest.approx(sig.true_mean_thrust(0.3), rel=0.01)
    assert final.flapping_frequency == pytest.approx(6.0, rel=0.005)


def dropped(result, stream):
    return result.diagnostics[-1].streams[stream].dropped


def test_clean_run_drops_nothing(clean):
    diagnostics = clean.diagnostics[-1]
    for name, status in diagnostics.streams.items():
        assert status.dropped == {} and status.gaps == 0, name
    assert diagnostics.cycles_dropped == {} and diagnostics.cycles_incomplete == 0


def test_nan_samples_are_dropped_and_counted(run, clean):
    encoder_t, encoder_g = run.encoder[0], run.encoder[1].copy()
    encoder_g[[3000, 4500, 4501, 6000]] = np.nan
    encoder_t = encoder_t.copy()
    encoder_t[6500] = np.nan                       # a NaN stamp is a NaN sample too
    times, positions, visible = (a.copy() for a in run.markers)
    positions[[900, 1300], 1] = np.nan             # marker 2 visible, position NaN
    positions[1100, 3, 2] = np.inf
    strobe_t, strobe_f = run.stroboscope[0], run.stroboscope[1].copy()
    strobe_f[5] = np.nan
    result = estimate(encoder=(encoder_t, encoder_g), markers=(times, positions, visible),
                      stroboscope=(strobe_t, strobe_f))
    assert dropped(result, 'encoder') == {'nan': 5}
    assert dropped(result, 'markers') == {}
    assert result.diagnostics[-1].marker_invalid == (0, 2, 0, 1, 0, 0)
    assert dropped(result, 'flapping_angle') == {'nan': 3}
    assert dropped(result, 'marker_pendulum_angle') == {'nan': 2}
    assert dropped(result, 'stroboscope') == {'nan': 1}
    assert result.diagnostics[-1].streams['encoder'].gaps == 0   # bridged, not a gap
    assert_same_cycles_after(result, clean, after=6.6)
    assert_final_mean_correct(result)
    # Single missing samples are interpolated: the cycles around them stay accurate.
    reference = by_index(clean.cycles)
    for cycle in result.cycles:
        np.testing.assert_allclose(cycle.delta_v, reference[cycle.index].delta_v, atol=2e-3)


def test_wing_markers_occluded_for_a_cycle(run, clean):
    times, positions, visible = (a.copy() for a in run.markers)
    hidden = (times >= 5.05) & (times < 5.05 + 1 / 6)
    visible[np.ix_(hidden, [2, 3])] = False
    positions[~visible] = np.nan
    result = estimate(encoder=run.encoder, markers=(times, positions, visible),
                      stroboscope=run.stroboscope)
    n = int(np.count_nonzero(hidden))
    diagnostics = result.diagnostics[-1]
    assert diagnostics.marker_occlusions == (0, 0, n, n, 0, 0)
    assert dropped(result, 'flapping_angle') == {'occluded': n}
    assert dropped(result, 'marker_pendulum_angle') == {}
    assert diagnostics.streams['flapping_angle'].gaps == 1
    # The two cycles the occlusion touched are lost, and counted; indices stay on time.
    assert diagnostics.cycles_dropped == {'phase_gap': 2}
    assert {c.index for c in clean.cycles} - {c.index for c in result.cycles} == {29, 30}
    assert_same_cycles_after(result, clean, after=5.3)
    # The mean never joins the cycles on the two sides of the lost ones: it restarts.
    assert diagnostics.mean_resets == diagnostics.gap_restarts == 1
    assert result.means[-1].first_cycle_index > 30
    assert_final_mean_correct(result)


def test_out_of_order_stamps_are_dropped_and_counted(run, clean):
    order = np.arange(run.encoder[0].size)
    order[[6000, 6001]] = order[[6001, 6000]]
    frames = np.arange(run.markers[0].size)
    frames[[1000, 1001]] = frames[[1001, 1000]]
    result = estimate(encoder=(run.encoder[0][order], run.encoder[1][order]),
                      markers=tuple(a[frames] for a in run.markers),
                      stroboscope=run.stroboscope)
    assert dropped(result, 'encoder') == {'out_of_order': 1}
    assert dropped(result, 'markers') == {'out_of_order': 1}
    assert dropped(result, 'flapping_angle') == {}     # the frame never got that far
    assert result.diagnostics[-1].streams['encoder'].gaps == 0
    assert_same_cycles_after(result, clean, after=5.3)
    assert_final_mean_correct(result)


def test_duplicated_stamps_are_dropped_and_counted(run, clean):
    def duplicate(series, index):
        return tuple(np.insert(a, index, a[index], axis=0) for a in series)

    result = estimate(encoder=duplicate(run.encoder, 7000),
                      markers=duplicate(duplicate(run.markers, 800), 1200),
                      stroboscope=duplicate(run.stroboscope, 3))
    assert dropped(result, 'encoder') == {'duplicate_stamp': 1}
    assert dropped(result, 'markers') == {'duplicate_stamp': 2}
    assert dropped(result, 'stroboscope') == {'duplicate_stamp': 1}
    assert_same_cycles_after(result, clean, after=0.0)   # nothing else changed
    assert_final_mean_correct(result)


def test_encoder_stopping_for_two_seconds_and_restarting(run, clean):
    keep = (run.encoder[0] < 4.0) | (run.encoder[0] >= 6.0)
    # Stale after 0.5 s, well inside the 2 s stop (the default, 2 s, is sized for streams
    # lagging live on a loaded machine, docs/estimator.md).
    outputs = run_offline(sig.settings(staleness_timeout=0.5),
                          encoder=(run.encoder[0][keep], run.encoder[1][keep]),
                          markers=run.markers, stroboscope=run.stroboscope)
    result = sig.collect(outputs)
    during = [d for d in result.diagnostics if 5.0 < d.time < 6.0]
    assert during and all(d.streams['encoder'].stale for d in during)
    assert all(d.streams['encoder'].age > 1.0 for d in during if d.time > 5.1)
    assert any('encoder: stale' in w for w in during[-1].warnings)
    final = result.diagnostics[-1]
    assert not final.streams['encoder'].stale and final.warnings == ()
    assert final.streams['encoder'].gaps == 1
    # The hole, by the stamps: from the last sample before 4 s to the first at 6 s.
    period = float(np.median(np.diff(run.encoder[0])))
    assert final.streams['encoder'].gap_time == pytest.approx(2.0 + period, abs=1e-9)
    assert final.streams['encoder'].dropped == {}
    # Cycles the outage touched are reported incomplete and not steady; none other is.
    latency = 0.015
    incomplete = {c.index for c in result.cycles if math.isnan(c.mean_pendulum_angle)
                  or np.isnan(c.delta_v).any()}
    assert incomplete and final.cycles_incomplete == len(incomplete)
    for cycle in result.cycles:
        touched = cycle.end_time > 4.0 - latency and cycle.start_time < 6.0 + latency
        assert (cycle.index in incomplete) == touched
        if touched:
            assert not cycle.steady
    assert final.cycles_dropped == {}
    assert_same_cycles_after(result, clean, after=6.2)
    # The running mean restarted at the hole: it holds the steady cycles after it only.
    assert final.mean_resets == 1
    assert result.means[-1].cycle_count == len(
        [c for c in result.cycles if c.steady and c.start_time > 6.0
         and c.index <= result.means[-1].last_cycle_index])
    assert_final_mean_correct(result)
    # Steady again after K clean cycles.
    first_back = min(c.index for c in result.cycles if c.start_time > 6.0 + latency)
    assert [c.steady for c in result.cycles if first_back <= c.index < first_back + 6] == \
        [False] * 4 + [True] * 2


def test_markers_stopping_for_two_seconds_and_restarting(run, clean):
    keep = (run.markers[0] < 4.0) | (run.markers[0] >= 6.0)
    result = estimate(encoder=run.encoder, markers=tuple(a[keep] for a in run.markers),
                      stroboscope=run.stroboscope)
    final = result.diagnostics[-1]
    for name in ('markers', 'flapping_angle', 'marker_pendulum_angle'):
        assert final.streams[name].gaps == 1 and final.streams[name].dropped == {}, name
    # Last maximum before: 23/6 s; first one counted after: 37/6 s: 14 cycles lost.
    assert final.cycles_dropped == {'phase_gap': 14}
    assert_same_cycles_after(result, clean, after=6.1)
    assert_final_mean_correct(result)


def test_no_stroboscope(run, clean):
    result = estimate(encoder=run.encoder, markers=run.markers)
    final = result.diagnostics[-1]
    assert final.streams['stroboscope'].accepted == 0
    assert final.streams['stroboscope'].stale
    assert 'stroboscope: no sample yet' in final.warnings
    assert math.isnan(final.frequency_disagreement)
    assert all(math.isnan(m.stroboscope_frequency) for m in result.means)
    # The stroboscope is only a cross-check: the numbers are the clean run's, bit for bit.
    assert [m.thrust for m in result.means] == [m.thrust for m in clean.means]
    assert [m.flapping_frequency for m in result.means] == \
        [m.flapping_frequency for m in clean.means]


def test_stroboscope_disagreement_is_reported(run):
    result = estimate(encoder=run.encoder, markers=run.markers,
                      stroboscope=(run.stroboscope[0], np.full(run.stroboscope[0].size, 6.5)))
    final = result.diagnostics[-1]
    assert final.frequency_disagreement == pytest.approx((6.0 - 6.5) / 6.5, rel=0.01)
    assert any('stroboscope disagree' in w for w in final.warnings)
    assert result.means[-1].stroboscope_frequency == 6.5


def test_garbage_is_counted_never_raised():
    estimator = Estimator(sig.settings())
    good = sig.marker_positions(np.array([0.1]), np.array([0.2]))[0]
    assert not estimator.add_encoder('soon', 0.1)            # type: ignore[arg-type]
    assert not estimator.add_encoder(0.0, None)              # type: ignore[arg-type]
    assert not estimator.add_load_cell(0.0, [1.0, 2.0])      # type: ignore[arg-type]
    assert not estimator.add_markers(0.0, [1, 2, 3], good, np.ones(6, bool))
    assert not estimator.add_markers(0.0, [1, 1, 2, 3, 4, 5], good, np.ones(6, bool))
    assert not estimator.add_markers(0.0, [0, 1, 2, 3, 4, 5], good, np.ones(6, bool))
    assert not estimator.add_markers(0.0, None, good[:5], np.ones(5, bool))
    assert not estimator.add_markers(0.0, None, 'frame', np.ones(6, bool))
    assert not estimator.add_stroboscope(0.0, 0.0)
    assert not estimator.add_stroboscope(0.0, -6.0)
    assert not estimator.add_stroboscope(0.0, 'six')         # type: ignore[arg-type]
    # Markers in any order, or one missing (counted as occluded), are fine.
    order = [4, 2, 6, 1, 3, 5]
    assert estimator.add_markers(0.0, order, good[np.array(order) - 1], np.ones(6, bool))
    assert estimator.add_markers(0.005, [1, 2, 3, 4, 5], good[:5], np.ones(5, bool))
    diagnostics = estimator.poll(0.005).diagnostics
    assert diagnostics.streams['encoder'].dropped == {'malformed': 2}
    assert diagnostics.streams['load_cell'].dropped == {'malformed': 1}
    assert diagnostics.streams['markers'].dropped == {'malformed': 5}
    assert diagnostics.streams['stroboscope'].dropped == {'out_of_range': 2, 'malformed': 1}
    assert diagnostics.marker_occlusions == (0, 0, 0, 0, 0, 1)
    assert diagnostics.streams['flapping_angle'].accepted == 1
    assert diagnostics.streams['flapping_angle'].dropped == {'occluded': 1}


def test_diagnostics_flatten_for_the_node(run):
    result = estimate(encoder=run.encoder, markers=run.markers)
    final = result.diagnostics[-1]
    values = final.key_values()
    assert not final.ok                      # no stroboscope
    assert values['encoder.accepted'] == str(run.encoder[0].size)
    assert values['stroboscope.stale'] == 'true' and values['stroboscope.age'] == 'inf'
    assert values['cycles.completed'] == str(final.cycles_completed)
    assert values['marker_3.occluded'] == '0'
    assert float(values['pendulum_angle.disagreement_rms']) == pytest.approx(
        final.pendulum_angle_disagreement_rms, rel=1e-5)
    assert all(isinstance(k, str) and isinstance(v, str) for k, v in values.items())


@pytest.mark.parametrize('seed', [1, 2])
def test_random_faults_everywhere_never_raise_and_every_sample_is_accounted_for(seed):
    rng = np.random.default_rng(seed)
    run = sig.oscillatory_run(duration=5.0, seed=seed)

    def mangle(series, rate):
        """Random NaN values, duplicates and swaps, in the recorded order."""
        arrays = [a.copy() for a in series]
        n = arrays[0].size
        nan = rng.random(n) < rate
        arrays[1][nan] = np.nan
        order = np.arange(n)
        for k in np.flatnonzero(rng.random(n - 1) < rate):
            order[[k, k + 1]] = order[[k + 1, k]]
        order = np.repeat(order, 1 + (rng.random(n) < rate))   # duplicates, in place
        return tuple(a[order] for a in arrays)

    encoder = mangle(run.encoder, 0.01)
    load_cell = mangle(run.load_cell, 0.01)
    times, positions, visible = mangle(run.markers, 0.01)
    visible &= rng.random(visible.shape) > 0.02
    positions[~visible] = np.nan
    outputs = run_offline(sig.settings(), encoder=encoder, load_cell=load_cell,
                          markers=(times, positions, visible),
                          stroboscope=mangle(run.stroboscope, 0.1))
    final = outputs[-1].diagnostics
    fed = {'encoder': encoder[0].size, 'load_cell': load_cell[0].size,
           'markers': times.size, 'stroboscope': None}
    for name, count in fed.items():
        status = final.streams[name]
        if count is not None:
            assert status.accepted + status.dropped_total == count, name
    frames = final.streams['markers'].accepted
    for name in ('flapping_angle', 'marker_pendulum_angle'):
        status = final.streams[name]
        assert status.accepted + status.dropped_total == frames, name
    means = [m for o in outputs for m in o.mean_thrust]
    assert means and means[-1].thrust == pytest.approx(sig.true_mean_thrust(0.3), rel=0.005)


def test_a_clock_that_goes_back_is_reported_not_followed(run):
    t, g = run.encoder
    restarted = (np.concatenate([t[:3000], t[:1000]]), np.concatenate([g[:3000], g[:1000]]))
    final = estimate(encoder=restarted, markers=tuple(a[:600] for a in run.markers)) \
        .diagnostics[-1]
    assert final.streams['encoder'].dropped == {'out_of_order': 1000}
    assert final.streams['encoder'].backward_run == 1000
    assert any('clock went back' in w for w in final.warnings)
