"""Serial line reading: lines split across chunks, stamps from the baud rate, malformed
lines counted; and the reader thread against a real pseudo-terminal, unplugged and
plugged in again."""

import time
from pathlib import Path

import numpy as np
import pytest

from bifr_bench.sources.serial_emulator import PtySerialDevice
from bifr_bench.sources.serial_lines import (
    LineReader,
    SerialEncoderSettings,
    SerialSettings,
    SerialStroboscopeSettings,
    encoder_angle,
)
from bifr_bench.sources.serial_link import SerialInstrument


def test_lines_across_chunks_are_stamped_back_from_their_last_byte() -> None:
    reader = LineReader(SerialSettings(baudrate=9600, pattern=r'C:(?P<value>[-+]?\d+)',
                                       device_latency=0.002))
    byte = 10 / 9600
    assert reader.feed(b'C:+0012', 100.0) == []
    readings = reader.feed(b'34\r\nC:-5\nC:7', 101.0)
    assert [r.value for r in readings] == [1234, -5]
    # "C:+001234\r": its \r arrived 9 bytes (\n, "C:-5\n", "C:7") before the chunk's end
    assert readings[0].stamp == pytest.approx(101.0 - 9 * byte - 10 * byte - 0.002)
    assert readings[1].stamp == pytest.approx(101.0 - 3 * byte - 5 * byte - 0.002)
    assert [r.value for r in reader.feed(b'\n', 102.0)] == [7]
    assert reader.malformed == 0 and reader.lines == 3


def test_a_fixed_rate_device_read_late_keeps_its_spacing() -> None:
    reader = LineReader(SerialSettings(baudrate=921600, line_rate=1000.0))
    line = 8 * 10 / 921600
    # 1 kHz lines; the host reads them on time for a while, then 30 at once, 30 ms late
    stamps = []
    for k in range(100):
        stamps += [r.stamp for r in reader.feed(b'%07d\n' % k, 50.0 + k / 1000 + line + 2e-4)]
    stamps += [r.stamp for r in reader.feed(b''.join(b'%07d\n' % k for k in range(100, 130)),
                                            50.0 + 0.129 + 0.030)]
    np.testing.assert_allclose(np.diff(stamps), 1e-3, atol=1e-9)
    assert stamps[0] == pytest.approx(50.0 + 2e-4, abs=1e-9)


def test_garbage_is_counted_never_raised() -> None:
    reader = LineReader(SerialSettings(pattern=r'^(?P<value>\d+)$'))
    assert [r.value for r in reader.feed(b'12\nxx\n\xff\xfe\n1e999x\n13\n', 0.0)] == [12, 13]
    assert reader.malformed == 3
    reader.feed(b'9' * 300, 1.0)                     # no end of line: an overrun
    assert reader.malformed == 4 and 'no end of line' in reader.last_malformed
    reader.feed(b'14', 2.0)
    reader.reset()                                   # the port was lost mid-line
    assert reader.malformed == 5


def test_encoder_and_stroboscope_units() -> None:
    counts = SerialEncoderSettings(zero_offset=0.1, direction=-1)
    assert encoder_angle(1024, counts, 4096) == pytest.approx(-(np.pi / 2 - 0.1))
    degrees = SerialEncoderSettings(quantity='degrees')
    assert encoder_angle(90.0, degrees, 4096) == pytest.approx(np.pi / 2)
    assert SerialStroboscopeSettings(quantity='rpm').frequency(361.2) == pytest.approx(6.02)


@pytest.mark.parametrize('bad, word', [
    ({'baudrate': 12345}, 'baudrate'), ({'pattern': r'(\d+'}, 'pattern'),
    ({'pattern': r'(\d+)'}, 'value'), ({'direction': 0}, 'direction'),
    ({'quantity': 'turns'}, 'quantity')])
def test_settings_are_refused_in_one_line(bad: dict, word: str) -> None:
    with pytest.raises(ValueError, match=word) as caught:
        SerialEncoderSettings(**bad)
    assert '\n' not in str(caught.value)


def _wait(predicate, what: str, timeout: float = 30.0) -> None:
    deadline = time.monotonic() + timeout
    while not predicate():
        assert time.monotonic() < deadline, what
        time.sleep(0.01)


def _collect(instrument: SerialInstrument, readings: list, count: int, what: str) -> None:
    def enough() -> bool:
        readings.extend(instrument.readings())
        return len(readings) >= count
    _wait(enough, what)


def test_a_pty_device_unplugged_and_plugged_in_again(tmp_path: Path) -> None:
    link = tmp_path / 'ttyENC'
    with PtySerialDevice(link) as device:
        instrument = SerialInstrument(SerialSettings(port=str(link), reconnect_period=0.05))
        try:
            readings = []
            _wait(lambda: instrument.link.connected, 'the port opened')
            device.write(b'1\r\n2\r\nnot a number\r\n3\r\n')
            _collect(instrument, readings, 3, 'three readings')
            device.write(b'4')                     # a line the unplug cuts off
            _wait(lambda: not instrument.link.chunks.empty(), 'the partial line read')
            device.unplug()
            _wait(lambda: instrument.link.disconnections == 1, 'the unplug seen')
            assert 'lost' in instrument.problem()
            device.plug()
            _wait(lambda: instrument.link.connected, 'the port opened again')
            device.write(b'5\r\n')
            _collect(instrument, readings, 4, 'the reading after the replug')
            assert [r.value for r in readings] == [1, 2, 3, 5]
            assert instrument.reader.malformed == 2      # "not a number", and the cut "4"
            assert all(np.diff([r.stamp for r in readings]) > 0)
        finally:
            instrument.close()
