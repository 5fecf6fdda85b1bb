"""The serial transport (pyserial): a thread that reads the port, stamps each chunk's
arrival, and reopens the port after an unplug. No ROS.

pyserial reports an unplugged USB adapter (and a pseudo-terminal whose other side closed)
as a SerialException on read; the thread then closes the port, counts a disconnection, and
tries to open the same path again every ``reconnect_period`` — a /dev/serial/by-id/ link
comes back at the same path when the adapter is plugged in again.
"""

from __future__ import annotations

import queue
import threading
import time

import serial

from bifr_bench.sources.serial_lines import LineReader, Reading, SerialSettings

READ_TIMEOUT = 0.05    # s: how often the thread looks at the stop request


class SerialLink:
    """Reads ``settings.port`` on a thread of its own.

    Args:
        settings: port, baud rate, reconnect period.

    Attributes:
        chunks: (bytes, arrival s time.time()) in arrival order; ('', nan) marks a lost port.
        connected: the port is open now.
        disconnections: how often an open port was lost.
        last_error: the last failure to open or read.
    """

    LOST = b''

    def __init__(self, settings: SerialSettings):
        self.settings = settings
        self.chunks: queue.SimpleQueue[tuple[bytes, float]] = queue.SimpleQueue()
        self.connected = False
        self.disconnections = 0
        self.open_failures = 0
        self.last_error = ''
        self.lost_error = ''
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name='serial', daemon=True)
        self._thread.start()

    def _open(self) -> serial.Serial | None:
        try:
            port = serial.Serial(self.settings.port, self.settings.baudrate,
                                 timeout=READ_TIMEOUT)
        except (serial.SerialException, OSError, ValueError) as error:
            self.open_failures += 1
            self.last_error = f'cannot open {self.settings.port}: {error}'
            return None
        self.connected = True
        return port

    def _run(self) -> None:
        while not self._stop.is_set():
            port = self._open()
            if port is None:
                self._stop.wait(self.settings.reconnect_period)
                continue
            try:
                while not self._stop.is_set():
                    data = port.read(max(1, port.in_waiting))
                    if data:
                        self.chunks.put((data, time.time()))
            except (serial.SerialException, OSError) as error:
                self.disconnections += 1
                self.last_error = self.lost_error = f'{self.settings.port} lost: {error}'
                self.chunks.put((self.LOST, float('nan')))
            finally:
                self.connected = False
                port.close()

    def drain(self) -> list[tuple[bytes, float]]:
        """Everything the thread read since the last call."""
        out = []
        while True:
            try:
                out.append(self.chunks.get_nowait())
            except queue.Empty:
                return out

    def close(self) -> None:
        """Stop the thread (it closes the port)."""
        self._stop.set()
        self._thread.join(timeout=2 * READ_TIMEOUT + 1.0)


class SerialInstrument:
    """A serial instrument: the port's thread and the line reader, with its faults counted.

    Args:
        settings: port and line format.
    """

    def __init__(self, settings: SerialSettings):
        self.settings = settings
        self.reader = LineReader(settings)
        self.link = SerialLink(settings)
        self._reported = (0, 0)

    def readings(self) -> list[Reading]:
        """The readings since the last call."""
        out: list[Reading] = []
        for chunk, arrival in self.link.drain():
            if chunk == SerialLink.LOST:
                self.reader.reset()
            else:
                out += self.reader.feed(chunk, arrival)
        return out

    def problem(self) -> str:
        """What went wrong since the last call (empty: nothing)."""
        now = (self.reader.malformed, self.link.disconnections)
        new_malformed, new_lost = now[0] - self._reported[0], now[1] - self._reported[1]
        self._reported = now
        problems = []
        if new_lost:
            problems.append(f'{self.link.lost_error} ({new_lost}x since the last status)')
        if not self.link.connected:
            problems.append(f'not open: {self.link.last_error or "not yet"}')
        if new_malformed:
            problems.append(f'{new_malformed} malformed lines (last: '
                            f'{self.reader.last_malformed})')
        return '; '.join(problems)

    def status(self) -> dict[str, object]:
        """Diagnostics values."""
        return {'serial_port': self.settings.port, 'serial_connected': self.link.connected,
                'serial_lines': self.reader.lines,
                'serial_malformed_lines': self.reader.malformed,
                'serial_disconnections': self.link.disconnections,
                'serial_open_failures': self.link.open_failures}

    def close(self) -> None:
        self.link.close()
