"""The offline path gives the live nodes' per-cycle numbers on the same recorded samples."""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
import pytest

from bifr_bench.config import bench_config_path, load_model_config
from bifr_bench.experiments.offline import (
    REPLAY_POLL_PERIOD,
    by_start,
    recorded_outputs,
    replay_bag,
)
from bifr_bench.ros.messages import message_to_dict

BAGS = Path(__file__).resolve().parents[3] / 'bags'


def _bits(value: object) -> object:
    """A message's values with every float as its IEEE bytes (NaN equals NaN, -0 not 0)."""
    if isinstance(value, dict):
        return {k: _bits(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_bits(v) for v in value]
    if isinstance(value, float):
        return struct.pack('<d', value)
    return value


@pytest.mark.parametrize('setup, model', [('fixed', 'A'), ('fixed', 'B'),
                                          ('oscillatory', 'A'), ('oscillatory', 'B')])
def test_sample_bag_replayed_offline_equals_live(setup: str, model: str) -> None:
    bag = BAGS / f'{setup}_{model}'
    offline = replay_bag(bag, load_model_config(bench_config_path(model)), setup)
    live = recorded_outputs(bag)
    live_cycles, offline_cycles = by_start(live.cycles), by_start(offline.cycles)
    # The recorder and the live estimator did not start at the same sample: the first
    # cycles of one lack samples the other has. Once both runs are steady, their inputs are
    # the same samples and the numbers agree to rounding: the differentiator's uniform grid
    # starts at each run's first encoder sample, which moves the last bits (~1e-12 of the
    # profile's amplitude; which bits, depends on the machine's numpy kernels). A value
    # near a zero crossing is judged on the profile's scale, not its own.
    common = sorted(k for k in set(live_cycles) & set(offline_cycles)
                    if live_cycles[k].steady and offline_cycles[k].steady)
    assert len(common) >= 10
    for start in common:
        a, b = live_cycles[start], offline_cycles[start]
        assert a.period == b.period
        assert a.mean_thrust == pytest.approx(b.mean_thrust, rel=1e-9, nan_ok=True)
        assert a.mean_pendulum_angle == pytest.approx(b.mean_pendulum_angle, rel=1e-9)
        for field in ('phase', 'flapping_angle', 'flapping_rate', 'delta_v', 'thrust'):
            expected = np.asarray(getattr(b, field))
            scale = np.max(np.abs(expected), initial=0.0)
            np.testing.assert_allclose(getattr(a, field), expected, rtol=1e-9,
                                       atol=1e-10 * scale, err_msg=field)
    live_predictions, offline_predictions = by_start(live.predictions), by_start(
        offline.predictions)
    predicted = sorted(set(live_predictions) & set(offline_predictions) & set(common))
    assert len(predicted) >= 10
    for start in predicted:
        a, b = live_predictions[start], offline_predictions[start]
        expected = np.asarray(b.thrust_coefficient_with_vibration)
        np.testing.assert_allclose(a.thrust_coefficient_with_vibration, expected, rtol=1e-9,
                                   atol=1e-10 * np.max(np.abs(expected), initial=0.0))
        assert a.mean_thrust_coefficient_no_vibration == pytest.approx(
            b.mean_thrust_coefficient_no_vibration, rel=1e-9)
        assert a.relative_change == pytest.approx(b.relative_change, rel=1e-6, abs=1e-12)


@pytest.mark.parametrize('setup, model', [('fixed', 'A'), ('fixed', 'B'),
                                          ('oscillatory', 'A'), ('oscillatory', 'B')])
def test_the_final_mean_and_its_budget_replay_identically(setup: str, model: str) -> None:
    # The tare protocol's zeros are in the bag (/load_cell/zero): the drift-corrected mean,
    # its budget and its zeros come out of the offline path as they were published live.
    bag = BAGS / f'{setup}_{model}'
    offline = replay_bag(bag, load_model_config(bench_config_path(model)), setup)
    live, replayed = recorded_outputs(bag).mean_thrust[-1], offline.mean_thrust[-1]
    assert live.drift_corrected == replayed.drift_corrected == (setup == 'fixed')
    for field in ('thrust', 'thrust_uncertainty', 'thrust_statistical_uncertainty',
                  'thrust_coefficient_uncertainty', 'drift_rate', 'drift_correction',
                  'zero_before', 'zero_after', 'cycle_count'):
        assert getattr(live, field) == pytest.approx(getattr(replayed, field), rel=1e-9,
                                                     nan_ok=True), field
    assert list(live.budget_terms) == list(replayed.budget_terms)
    np.testing.assert_allclose(live.budget_values, replayed.budget_values, rtol=1e-9)


@pytest.mark.parametrize('setup, model', [('fixed', 'A'), ('fixed', 'B'),
                                          ('oscillatory', 'A'), ('oscillatory', 'B')])
def test_bulk_decoding_replays_bit_for_bit_as_message_by_message(setup: str, model: str
                                                                 ) -> None:
    """The bulk path (raw records, numpy decoding) publishes the messages of the path that
    deserializes and feeds one message object at a time, every float to the bit."""
    bag = BAGS / f'{setup}_{model}'
    config = load_model_config(bench_config_path(model))
    bulk = replay_bag(bag, config, setup)
    reference = replay_bag(bag, config, setup, bulk=False)
    for name in ('cycles', 'mean_thrust', 'predictions'):
        ours, theirs = getattr(bulk, name), getattr(reference, name)
        assert len(ours) == len(theirs) > 0, name
        assert [_bits(message_to_dict(m)) for m in ours] == \
            [_bits(message_to_dict(m)) for m in theirs], name
    assert bulk.rejected_predictions == reference.rejected_predictions


@pytest.mark.parametrize('setup, model', [('fixed', 'A'), ('fixed', 'B'),
                                          ('oscillatory', 'A'), ('oscillatory', 'B')])
def test_a_replay_polled_as_often_as_the_node_gives_the_same_bits(setup: str, model: str
                                                                 ) -> None:
    """The replay's default poll period (REPLAY_POLL_PERIOD) against the node's 0.02 s and
    a rare 1 s: every output message the same, to the bit."""
    bag = BAGS / f'{setup}_{model}'
    config = load_model_config(bench_config_path(model))
    runs = [replay_bag(bag, config, setup, poll_period=p)
            for p in (REPLAY_POLL_PERIOD, 0.02, 1.0)]
    for name in ('cycles', 'mean_thrust', 'predictions'):
        ours, *others = ([_bits(message_to_dict(m)) for m in getattr(run, name)] for run in runs)
        assert ours, name
        assert all(other == ours for other in others), name


def test_odd_marker_frames_are_fed_in_batches_as_one_by_one() -> None:
    """Frames with their markers shuffled, some missing, or an id repeated (malformed) give
    the estimator, through EstimatorIO.batch_feeder, what EstimatorIO.feed gives it."""
    from rclpy.serialization import serialize_message

    from bifr_bench.estimation import Estimator
    from bifr_bench.ros.estimator_io import EstimatorIO, config_uncertainty, estimator_settings
    from bifr_bench.small_batches import decode
    from bifr_msgs.msg import Marker, MarkerFrame

    rng = np.random.default_rng(7)
    config = load_model_config(bench_config_path('A'))
    settings = estimator_settings(config, 'oscillatory',
                                  **config_uncertainty(bench_config_path('A'), config))
    frames = []
    for k in range(40):
        ids = rng.permutation(6) + 1 if k % 3 else np.arange(1, 7)
        if k % 7 == 1:
            ids = ids[:4]                      # two markers missing
        if k % 11 == 5:
            ids[0] = ids[1]                    # a repeated id: malformed
        frame = MarkerFrame()
        frame.header.stamp.sec, frame.header.stamp.nanosec = 1_000_000, 5_000_000 * k
        for marker_id in ids.tolist():
            marker = Marker(id=marker_id, visible=bool(rng.random() > 0.1))
            marker.position.x, marker.position.y, marker.position.z = rng.normal(size=3)
            frame.markers.append(marker)
        frames.append(frame)
    one = EstimatorIO(Estimator(settings))
    expected = [one.feed('mocap/markers', frame) for frame in frames]
    batched = EstimatorIO(Estimator(settings))
    batch = decode('bifr_msgs/msg/MarkerFrame', [serialize_message(f) for f in frames])
    stamps, feed = batched.batch_feeder('mocap/markers', batch)
    times = batched.time_array(stamps)
    accepted = np.concatenate([feed(a, b, times[a:b]) for a, b in ((0, 13), (13, 14), (14, 40))])
    assert accepted.tolist() == expected and not all(expected) and any(expected)
    ours, theirs = batched.estimator.poll(), one.estimator.poll()
    assert ours.diagnostics == theirs.diagnostics
    assert ours.diagnostics.streams['markers'].dropped == {'malformed': 4}
