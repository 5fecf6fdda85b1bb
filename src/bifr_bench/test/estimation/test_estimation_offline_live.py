"""One code path: the live feeding order and ``run_offline`` give identical numbers."""

import estimation_signals as sig
import numpy as np
import pytest

from bifr_bench.estimation import Estimator, run_offline


def live(settings, encoder, markers, stroboscope, load_cell):
    """Feed as a node would: per-stream bursts, markers late, polls on a wall-clock timer."""
    estimator = Estimator(settings)
    outputs = []
    deliveries = []   # (arrival time, order, feed)
    for t, g in zip(*encoder, strict=True):
        deliveries.append((np.floor(t / 0.01) * 0.01 + 0.01, 0, ('encoder', t, g)))
    for t, f in zip(*load_cell, strict=True):
        deliveries.append((np.floor(t / 0.004) * 0.004 + 0.007, 1, ('load_cell', t, f)))
    for t, p, v in zip(*markers, strict=True):
        deliveries.append((t + 0.03, 2, ('markers', t, p, v)))      # tracker latency
    for t, f in zip(*stroboscope, strict=True):
        deliveries.append((t + 0.002, 3, ('stroboscope', t, f)))
    deliveries.sort(key=lambda d: (d[0], d[1]))
    next_poll = 0.05
    for arrival, _, item in deliveries:
        while arrival > next_poll:
            outputs.append(estimator.poll(next_poll))
            next_poll += 0.05
        if item[0] == 'encoder':
            estimator.add_encoder(item[1], item[2])
        elif item[0] == 'load_cell':
            estimator.add_load_cell(item[1], item[2])
        elif item[0] == 'markers':
            estimator.add_markers(item[1], [1, 2, 3, 4, 5, 6], item[2], item[3])
        else:
            estimator.add_stroboscope(item[1], item[2])
    outputs.append(estimator.finish())
    return outputs


def assert_identical(a, b):
    """Same value, bit for bit (NaN equal to NaN), for dataclasses, arrays and floats."""
    if hasattr(a, '__dataclass_fields__'):
        assert type(a) is type(b)
        for name in a.__dataclass_fields__:
            assert_identical(getattr(a, name), getattr(b, name))
    elif isinstance(a, np.ndarray):
        assert a.dtype == b.dtype and np.array_equal(a, b, equal_nan=True)
    elif isinstance(a, float):
        assert (a == b) or (a != a and b != b), (a, b)
    else:
        assert a == b


def test_offline_and_live_give_the_same_numbers_bit_for_bit():
    run = sig.oscillatory_run(duration=6.0, seed=21)
    # With faults, so that the robustness paths are compared too.
    encoder_g = run.encoder[1].copy()
    encoder_g[[1000, 3000]] = np.nan
    keep = (run.encoder[0] < 3.5) | (run.encoder[0] >= 4.2)
    encoder = (run.encoder[0][keep], encoder_g[keep])
    times, positions, visible = (a.copy() for a in run.markers)
    visible[300:320, 2:4] = False
    positions[~visible] = np.nan
    markers = (times, positions, visible)
    settings = sig.settings()
    offline = sig.collect(run_offline(settings, encoder=encoder, markers=markers,
                                      stroboscope=run.stroboscope, load_cell=run.load_cell))
    online = sig.collect(live(settings, encoder, markers, run.stroboscope, run.load_cell))
    assert len(offline.cycles) > 20 and len(offline.means) > 5
    assert len(online.cycles) == len(offline.cycles)
    for a, b in zip(online.cycles, offline.cycles, strict=True):
        assert_identical(a, b)
    assert len(online.means) == len(offline.means)
    for a, b in zip(online.means, offline.means, strict=True):
        assert_identical(a, b)
    assert_identical(online.delta_v_time, offline.delta_v_time)
    assert_identical(online.delta_v, offline.delta_v)
    assert_identical(online.delta_v_angle, offline.delta_v_angle)
    a, b = online.diagnostics[-1], offline.diagnostics[-1]
    for name in a.streams:
        assert a.streams[name].accepted == b.streams[name].accepted
        assert a.streams[name].dropped == b.streams[name].dropped
        assert a.streams[name].gaps == b.streams[name].gaps
    assert (a.cycles_dropped, a.cycles_incomplete, a.marker_occlusions) == \
        (b.cycles_dropped, b.cycles_incomplete, b.marker_occlusions)
    assert_identical(a.pendulum_angle_disagreement_rms, b.pendulum_angle_disagreement_rms)


def test_poll_timing_changes_no_number():
    run = sig.oscillatory_run(duration=4.0, seed=22)
    kwargs = dict(encoder=run.encoder, markers=run.markers, stroboscope=run.stroboscope)
    often = sig.collect(run_offline(sig.settings(), poll_period=0.01, **kwargs))
    rarely = sig.collect(run_offline(sig.settings(), poll_period=1.0, **kwargs))
    for a, b in zip(often.cycles, rarely.cycles, strict=True):
        assert_identical(a, b)
    for a, b in zip(often.means, rarely.means, strict=True):
        assert_identical(a, b)
    assert_identical(often.delta_v, rarely.delta_v)


def test_run_offline_rejects_malformed_recordings_and_accepts_none():
    t = np.arange(10) * 1e-3
    with pytest.raises(ValueError, match='encoder'):
        run_offline(sig.settings(), encoder=(t, np.zeros(9)))
    with pytest.raises(ValueError, match='tuple of 2'):
        run_offline(sig.settings(), encoder=(t,))
    with pytest.raises(ValueError, match=r'\(n, 6, 3\)'):
        run_offline(sig.settings(), markers=(t, np.zeros((10, 5, 3)), np.ones((10, 5), bool)))
    with pytest.raises(ValueError, match='poll_period'):
        run_offline(sig.settings(), poll_period=0.0)
    (only,) = run_offline(sig.settings())
    assert only.delta_v is None and only.cycles == () and only.mean_thrust == ()
    assert 'encoder: no sample yet' in only.diagnostics.warnings


def test_memory_stays_bounded_on_a_long_run():
    run = sig.oscillatory_run(duration=12.0, seed=23)
    # The bound below counts the samples of a 0.5 s staleness timeout (the buffers keep
    # 2/min_frequency + staleness_timeout of every stream).
    outputs = run_offline(sig.settings(staleness_timeout=0.5), encoder=run.encoder,
                          markers=run.markers, stroboscope=run.stroboscope)
    sizes = [o.diagnostics.buffered_samples for o in outputs if o.diagnostics.time > 5.0]
    # 12 s hold 14 400 samples; about a second of them are needed at any time.
    assert max(sizes) < 4000
    assert max(sizes[len(sizes) // 2:]) <= max(sizes[:len(sizes) // 2]) + 300
