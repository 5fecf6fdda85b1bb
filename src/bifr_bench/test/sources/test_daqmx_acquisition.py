"""The DAQmx acquisition core on real sample blocks (the chain's own numbers, produced as a
DAQ would deliver them): sample-clock stamps, drift bounded by realignment, restarts as
counted gaps, calibration. The driver itself cannot be reached here (see
test/test_daqmx_without_driver.py for what the node does without it)."""

import numpy as np
import pytest

from bifr_bench.sensors.load_cell import LoadCellModel, LoadCellSettings
from bifr_bench.sources.daqmx_acquisition import (
    BlockStream,
    DaqmxEncoderSettings,
    DaqmxLoadCellSettings,
    SampleClock,
)
from bifr_bench.sources.daqmx_adapter import encoder_pulses

RATE = 1000.0


def _blocks(seconds: float, block: int, clock_error_ppm: float, start: float = 1000.0):
    """(values, host time at the read, samples left in the buffer) of a DAQ whose clock
    runs ``clock_error_ppm`` fast against the host's; the reads come one block late."""
    count = int(seconds * RATE)
    force = LoadCellModel(LoadCellSettings(), seed=3).read(
        np.arange(count) / RATE, np.full(count, 0.02))
    true_times = start + np.arange(count) / (RATE * (1 + clock_error_ppm * 1e-6))
    for first in range(0, count - 2 * block, block):
        host = true_times[first + 2 * block - 1] + 0.5 / RATE
        yield force[first:first + block], true_times[first:first + block], host, block


def test_stamps_follow_the_sample_clock_and_drift_stays_bounded() -> None:
    stream = BlockStream(RATE, max_drift=0.002)
    stream.handle('start', None, (999.9999, 1000.0001))
    worst = 0.0
    for values, truth, host, left in _blocks(60.0, 50, clock_error_ppm=200.0):
        stamps, got = stream.handle('block', values, (host, left))
        np.testing.assert_array_equal(got, values)
        assert np.allclose(np.diff(stamps), 1 / RATE)
        worst = max(worst, np.max(np.abs(stamps - truth)))
    # 200 ppm over 60 s is 12 ms; realigned at 2 ms, the stamps stay within it (+1 sample)
    assert worst <= 0.002 + 1 / RATE
    assert stream.clock.realignments >= 5 and stream.clock.alignment_error == pytest.approx(1e-4)


def test_a_fault_and_restart_is_a_counted_gap_not_invented_samples() -> None:
    stream = BlockStream(RATE, max_drift=0.002)
    stream.handle('start', None, (0.0, 0.0))
    stamps, _ = stream.handle('block', np.zeros(100), (0.1, 0))
    stream.handle('fault', None, (0.0, 0.0), 'DaqError -200279: buffer overwritten')
    assert 'restarted' in stream.problem() and stream.problem() == ''
    stream.handle('start', None, (2.0, 2.002))
    again, _ = stream.handle('block', np.zeros(10), (2.011, 0))
    assert again[0] == pytest.approx(2.001) and stream.clock.gaps == 1
    assert stream.clock.lost_samples_estimate == 1900
    assert stream.samples == 110 and stream.faults == 1


def test_calibrations() -> None:
    voltage = DaqmxLoadCellSettings(newtons_per_volt=0.5, calibration_offset=0.01)
    np.testing.assert_allclose(voltage.force([0.0, 2.0]), [0.01, 1.01])
    bridge = DaqmxLoadCellSettings(measurement='bridge', sensitivity=2.0, capacity=5.0)
    np.testing.assert_allclose(bridge.force([0.002, 0.001]), [5.0, 2.5])   # V/V


def test_settings_are_refused_in_one_line() -> None:
    for bad, word in (({'terminal': 'diff'}, 'terminal'), ({'newtons_per_volt': 0.0},
                                                          'newtons_per_volt'),
                      ({'block': 0.0}, 'block')):
        with pytest.raises(ValueError, match=word) as caught:
            DaqmxLoadCellSettings(**bad)
        assert '\n' not in str(caught.value)
    with pytest.raises(ValueError, match='multiple of 4'):
        encoder_pulses(DaqmxEncoderSettings(decoding='x4'), 4098)
    assert encoder_pulses(DaqmxEncoderSettings(decoding='x2'), 4096) == 2048


def test_clock_needs_a_start() -> None:
    with pytest.raises(AssertionError):
        SampleClock(RATE, 0.002).stamps(1, 0.0, 0)
