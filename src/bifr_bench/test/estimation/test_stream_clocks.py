"""The stamp-offset check between streams, on synthetic stamps (no ROS)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bifr_bench.estimation.stream_clocks import (
    StreamClocks,
    alignment_tolerance,
    check_alignment,
    key_values,
)

# Epoch-sized times, as the stamps are (float seconds: 0.24 µs steps).
EPOCH = 1.8e9
ALIGNED = ('load_cell/wrench', 'pendulum/joint_states', 'mocap/markers')


def _feed(clocks: StreamClocks, rng: np.random.Generator, duration: float,
          clock_offsets: dict[str, float], latencies: dict[str, float],
          rate: float = 500.0) -> float:
    """Samples of each stream over ``duration`` s; returns the last receipt time.

    A stream's host clock is ``clock_offsets[name]`` s ahead of this host's; its samples
    leave ``latencies[name]`` s after capture (acquisition), then wait an exponential
    transport + queueing delay (mean 0.4 ms: jitter, some samples far later).
    """
    receipt = EPOCH
    for k in range(int(duration * rate)):
        receipt = EPOCH + k / rate
        for name, ahead in clock_offsets.items():
            delay = rng.exponential(4e-4) + (0.02 if rng.random() < 0.05 else 0.0)
            sent_local = receipt - delay               # this host's clock
            capture_local = sent_local - latencies[name]
            clocks.add(name, capture_local + ahead, receipt, sent_local + ahead, receipt)
    return receipt


def test_the_tolerance_is_one_step_of_the_phase_grid():
    assert alignment_tolerance(6.0, 128) == pytest.approx(1.302e-3, rel=1e-3)


def test_a_stream_30_ms_off_is_detected_and_reported():
    rng = np.random.default_rng(3)
    clocks = StreamClocks(window=5.0)
    offsets = {'load_cell/wrench': 0.0, 'pendulum/joint_states': 0.0, 'mocap/markers': 0.030}
    latencies = {'load_cell/wrench': 0.0, 'pendulum/joint_states': 0.0, 'mocap/markers': 0.02}
    now = _feed(clocks, rng, 6.0, offsets, latencies)
    report = clocks.report(now)
    # The tracker's host is 30 ms ahead: its DDS times are 30 ms early on this clock,
    # within the network's floor (the smallest of thousands of exponential delays).
    assert report['mocap/markers'].clock_offset == pytest.approx(-0.030, abs=1e-4)
    assert report['load_cell/wrench'].clock_offset == pytest.approx(0.0, abs=1e-4)
    # The stamp offset also holds its 20 ms of acquisition latency.
    assert report['mocap/markers'].stamp_offset == pytest.approx(-0.010, abs=1e-4)
    alignment = check_alignment(report, ALIGNED, alignment_tolerance(6.0, 128))
    assert alignment.basis == 'clock'
    assert alignment.differences['load_cell/wrench', 'mocap/markers'] == \
        pytest.approx(0.030, abs=2e-4)
    # Two pairs with the tracker beyond the tolerance; its stamps and DDS times ahead.
    assert len(alignment.warnings) == 4, alignment.warnings
    assert all('mocap/markers' in w for w in alignment.warnings)
    values = key_values(report, alignment)
    assert float(values['clock_offset_ms.mocap/markers']) == pytest.approx(-30.0, abs=0.1)
    assert float(values['offset_difference_ms.load_cell/wrench|mocap/markers']) == \
        pytest.approx(30.0, abs=0.2)
    assert values['stamp_alignment_tolerance_ms'] == '1.30208'


def test_jitter_and_acquisition_latency_do_not_warn():
    rng = np.random.default_rng(4)
    clocks = StreamClocks(window=5.0)
    offsets = dict.fromkeys(ALIGNED, 0.0)
    # A NatNet frame leaves 20 ms after its exposure, a DAQ block's last sample at once.
    latencies = {'load_cell/wrench': 0.0, 'pendulum/joint_states': 0.001, 'mocap/markers': 0.02}
    now = _feed(clocks, rng, 6.0, offsets, latencies)
    report = clocks.report(now)
    alignment = check_alignment(report, ALIGNED, alignment_tolerance(6.0, 128))
    assert alignment.warnings == ()
    assert max(abs(d) for d in alignment.differences.values()) < 1e-4
    # The stamp offsets tell the latencies apart (not a clock problem).
    assert report['mocap/markers'].stamp_offset - report['load_cell/wrench'].stamp_offset \
        == pytest.approx(0.02, abs=2e-4)
    # The mean is late by the jitter (0.4 ms exponential, 5 % of samples 20 ms late).
    spread = report['load_cell/wrench'].stamp_offset_mean - report['load_cell/wrench'].stamp_offset
    assert 1e-3 < spread < 2e-3


def test_without_dds_times_the_stamps_are_compared():
    clocks = StreamClocks(window=2.0)
    for k in range(100):
        receipt = EPOCH + 0.01 * k
        clocks.add('load_cell/wrench', receipt - 1e-4, receipt)
        clocks.add('mocap/markers', receipt - 0.03, receipt, 0, 0)
    alignment = check_alignment(clocks.report(receipt), ALIGNED, 1e-3)
    assert alignment.basis == 'stamp'
    assert alignment.differences['load_cell/wrench', 'mocap/markers'] == \
        pytest.approx(-0.0299, abs=1e-6)
    assert len(alignment.warnings) == 1 and 'stamp offsets' in alignment.warnings[0]


def test_the_window_slides_and_forgets():
    clocks = StreamClocks(window=1.0, bins=10)
    # 30 ms off for a while, then the clock is fixed: after one window only the fix counts.
    for k in range(300):
        receipt = EPOCH + 0.01 * k
        ahead = 0.03 if k < 100 else 0.0
        clocks.add('mocap/markers', receipt - 1e-4 + ahead, receipt)
    report = clocks.report(receipt)['mocap/markers']
    assert report.stamp_offset == pytest.approx(1e-4, abs=1e-6)
    assert report.samples == pytest.approx(100, abs=10)
    assert math.isnan(report.clock_offset)
    # Nothing received for longer than the window: no estimate, nothing judged.
    late = clocks.report(receipt + 5.0)['mocap/markers']
    assert late.samples == 0 and math.isnan(late.stamp_offset)
    assert check_alignment({'mocap/markers': late}, ALIGNED, 1e-3).warnings == ()


def test_no_frequency_yet_judges_nothing_and_bad_times_are_ignored():
    clocks = StreamClocks()
    clocks.add('mocap/markers', math.nan, EPOCH)
    clocks.add('mocap/markers', EPOCH + 1.0, EPOCH)   # 1 s ahead
    clocks.add('load_cell/wrench', EPOCH, EPOCH)
    report = clocks.report(EPOCH)
    assert report['mocap/markers'].samples == 1
    alignment = check_alignment(report, ALIGNED, alignment_tolerance(math.nan, 128))
    assert alignment.warnings == () and alignment.differences
    assert 'ahead' in check_alignment(report, ALIGNED, 1e-3).warnings[-1]


@pytest.mark.parametrize('window, bins', [(0.0, 10), (math.inf, 10), (1.0, 0)])
def test_bad_settings_name_the_setting(window, bins):
    with pytest.raises(ValueError, match='window|bins'):
        StreamClocks(window=window, bins=bins)


def test_without_a_receipt_the_dds_reception_time_is_the_receipt():
    clocks = StreamClocks()
    # A busy reader takes the sample 0.3 s after it arrived: the arrival counts.
    clocks.add('mocap/markers', EPOCH - 0.02, None, EPOCH - 1e-4, EPOCH)
    clocks.add('mocap/markers', EPOCH, None, 0, 0)   # neither: ignored
    report = clocks.report(EPOCH + 0.3)['mocap/markers']
    assert report.samples == 1
    assert report.stamp_offset == pytest.approx(0.02, abs=1e-6)
    assert report.clock_offset == pytest.approx(1e-4, abs=1e-6)


def test_stamps_on_another_time_base_leave_only_the_clock_offsets():
    clocks = StreamClocks()
    clocks.add('mocap/markers', None, None, EPOCH - 2e-4, EPOCH)   # simulated time
    report = clocks.report(EPOCH)['mocap/markers']
    assert report.samples == 1 and math.isnan(report.stamp_offset)
    assert report.clock_offset == pytest.approx(2e-4, abs=1e-6)
    values = key_values({'mocap/markers': report},
                        check_alignment({'mocap/markers': report}, ALIGNED, 1e-3))
    assert values['stamp_offset_ms.mocap/markers'] == 'nan'
