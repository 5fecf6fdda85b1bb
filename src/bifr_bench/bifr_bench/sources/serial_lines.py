"""Line-oriented serial instruments (``source:=serial``): bytes in, stamped readings out.
Pure: no port, no ROS.

A serial encoder or stroboscope/tachometer prints one reading per line (e.g. ``C:+001234``
or ``6.02 Hz``); a regular expression with a group named ``value`` takes the number out.
Stamps: the reading was taken before its line was sent, so a line whose last byte arrived
at t_end is stamped t_end − (its bytes × bits per byte)/baud rate − the device's own
latency (configured; ASSUMPTION 0 unless the device's manual states one). The arrival time
is that of the chunk the line ended in, less the bytes that came after it in the chunk.

A device that prints at a fixed rate (``line_rate``, e.g. an encoder streaming at 1 kHz) is
stamped from its own clock instead: line k was sent at t₀ + k/line_rate, t₀ being the
lowest (arrival − k/line_rate) of the last ``clock_window`` seconds (as the NatNet source
maps the tracker's clock): a host that reads late, and finds many lines waiting, stamps
them at their true spacing, not all at the moment of the read. A lost port starts a new
count.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from bifr_bench.parameters import check_fields, out_of_range, setting
from bifr_bench.sources.natnet_acquisition import CaptureClock

# 8N1: a start bit, 8 data bits, a stop bit.
BITS_PER_BYTE = 10
# The longest line a reading may take: a longer run without an end of line is garbage.
MAX_LINE = 256
BAUD_RATES = (1200, 2400, 4800, 9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600)


@dataclass(frozen=True)
class SerialSettings:
    """The port and the line format of a serial instrument."""

    port: str = setting('/dev/ttyUSB0', 'the device: a port or, better, its stable '
                        '/dev/serial/by-id/... link (kept across a replug)')
    baudrate: int = setting(115200, 'bits per second (8N1)', minimum=1200,
                            maximum=921600)
    pattern: str = setting(r'(?P<value>[-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?)',
                           'regular expression with a group "value" that takes the '
                           'reading out of a line (re.search)')
    device_latency: float = setting(0.0, 'time from the reading to the start of its line, '
                                    "s (the device's manual)", minimum=0.0, maximum=1.0)
    reconnect_period: float = setting(0.5, 'wait between attempts to reopen a lost port, s',
                                      minimum=0.01, maximum=60.0)
    line_rate: float = setting(0.0, "the device's fixed rate of lines, Hz, to stamp them "
                               'from its clock (0: no fixed rate, stamp on arrival)',
                               minimum=0.0, maximum=100000.0)
    clock_window: float = setting(5.0, "window of the device clock's offset estimate, s "
                                  '(with line_rate)', minimum=0.1, maximum=600.0)

    def __post_init__(self) -> None:
        check_fields(self, out_of_range('serial'))
        if self.baudrate not in BAUD_RATES:
            raise ValueError(f'serial baudrate = {self.baudrate!r} is not a standard rate: '
                             f'allowed one of {", ".join(map(str, BAUD_RATES))}')
        compile_pattern(self.pattern)


def compile_pattern(pattern: str) -> re.Pattern[str]:
    """The pattern, checked: valid and with a group named ``value``.

    Raises:
        ValueError: one line naming the problem.
    """
    try:
        compiled = re.compile(pattern)
    except re.error as error:
        raise ValueError(f'serial pattern = {pattern!r} is not a regular expression '
                         f'({error})') from error
    if 'value' not in compiled.groupindex:
        raise ValueError(f'serial pattern = {pattern!r} has no group named "value": allowed '
                         f'a regular expression with (?P<value>...)')
    return compiled


@dataclass(frozen=True)
class Reading:
    """One reading: the number of its line and when it was taken (s, the arrival clock)."""

    value: float
    stamp: float


class LineReader:
    """Splits the byte stream into lines and reads a number from each; counts the rest.

    Args:
        settings: the format and the baud rate.
    """

    def __init__(self, settings: SerialSettings):
        self.settings = settings
        self.pattern = compile_pattern(settings.pattern)
        self.byte_time = BITS_PER_BYTE / settings.baudrate
        self._pending = b''
        self.lines = 0
        self.malformed = 0
        self.last_malformed = ''
        self._clock = CaptureClock(settings.clock_window)
        self._count = 0

    def reset(self) -> None:
        """Forget a partial line (the port was lost in the middle of it), and the count."""
        if self._pending.strip():
            self.malformed += 1
            self.last_malformed = f'cut off by a lost port: {self._pending[:40]!r}'
        self._pending = b''
        self._clock = CaptureClock(self.settings.clock_window)
        self._count = 0

    def feed(self, chunk: bytes, arrival: float) -> list[Reading]:
        """The readings of the lines that ended in ``chunk``, which arrived at ``arrival``."""
        data = self._pending + chunk
        readings = []
        start = 0
        while (end := _line_end(data, start)) >= 0:
            line = data[start:end]
            after = len(data) - (end + 1)
            start = end + 1
            if not line.strip(b'\r\n'):
                continue
            sent = arrival - after * self.byte_time
            if self.settings.line_rate > 0:
                # Every line, good or not, is one tick of the device's clock.
                tick = self._count / self.settings.line_rate
                sent = tick + self._clock.offset(tick, sent)
                self._count += 1
            taken = sent - (len(line) + 1) * self.byte_time - self.settings.device_latency
            reading = self._read(line, taken)
            if reading is not None:
                readings.append(reading)
        self._pending = data[start:]
        if len(self._pending) > MAX_LINE:
            self.malformed += 1
            self.last_malformed = f'no end of line in {len(self._pending)} bytes'
            self._pending = b''
        return readings

    def _read(self, line: bytes, stamp: float) -> Reading | None:
        self.lines += 1
        text = line.decode('ascii', errors='replace').strip()
        match = self.pattern.search(text)
        try:
            if match is None:
                raise ValueError
            value = float(match.group('value'))
        except ValueError:
            self.malformed += 1
            self.last_malformed = f'{text[:40]!r} does not match the pattern'
            return None
        return Reading(value, stamp)


def _line_end(data: bytes, start: int) -> int:
    """Index of the next b'\\n' or b'\\r' at or after ``start`` (-1: none)."""
    ends = [k for k in (data.find(b'\n', start), data.find(b'\r', start)) if k >= 0]
    return min(ends) if ends else -1


@dataclass(frozen=True)
class SerialEncoderSettings(SerialSettings):
    """A serial encoder: what its number is, and the pendulum's zero."""

    pattern: str = setting(r'(?P<value>[-+]?\d+)', 'regular expression with a group '
                           '"value" that takes the reading out of a line (re.search)')
    quantity: str = setting('counts', 'what the number is: encoder counts (of '
                            'counts_per_revolution), degrees or radians',
                            choices=('counts', 'degrees', 'radians'))
    zero_offset: float = setting(0.0, 'the reading, as an angle, when the rod hangs at '
                                 'rest (γ = 0), rad', minimum=-7.0, maximum=7.0)
    direction: int = setting(1, '+1 if the reading grows as γ grows (the robot rises), else '
                             '-1', minimum=-1, maximum=1)

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.direction == 0:
            raise ValueError('serial direction = 0 is not allowed: allowed 1 or -1')


def encoder_angle(value: float, settings: SerialEncoderSettings,
                  counts_per_revolution: int) -> float:
    """The pendulum angle γ (rad) of an encoder reading."""
    scale = {'counts': 2 * 3.141592653589793 / counts_per_revolution,
             'degrees': 3.141592653589793 / 180, 'radians': 1.0}[settings.quantity]
    return settings.direction * (value * scale - settings.zero_offset)


@dataclass(frozen=True)
class SerialStroboscopeSettings(SerialSettings):
    """A stroboscope or tachometer with a serial output."""

    quantity: str = setting('hz', 'the unit of its number: flashes per second (hz) or per '
                            'minute (rpm)', choices=('hz', 'rpm'))

    def frequency(self, value: float) -> float:
        """The flapping frequency f (Hz) of a reading."""
        return value / 60.0 if self.quantity == 'rpm' else value
