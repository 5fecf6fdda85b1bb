"""NI-DAQmx acquisition (``source:=daqmx``): blocks of hardware-timed samples in, stamped
calibrated samples out. Pure: no driver, no ROS (the driver's calls are in
bifr_bench.sources.daqmx_adapter).

Stamps from the sample clock. Sample k of a task is taken at t₀ + k/rate on the DAQ's
clock; t₀ is aligned to the host clock when the task starts, as the middle of the start
call (its error: half the call's length, measured and reported, plus the DAQ's own start
latency, ASSUMPTION below 1 ms for a software start of an M/X-series device). The DAQ's
timebase and the host's clock drift apart (both quartz: ASSUMPTION ≤ 100 ppm together,
0.36 s an hour); after each block the drift is measured as host time − the stamp the
sample clock gives the newest sample acquired (read + still in the buffer), and past
``max_clock_drift`` t₀ is realigned (counted): stamps never stray more than that from the
host clock, and between realignments they keep the DAQ's exact spacing.

Faults: a buffer overrun or a device error ends the task; the shell restarts it, the core
starts a new alignment (``restart``) and counts a gap — the samples in between are lost,
never invented.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bifr_bench.parameters import check_fields, out_of_range, setting

TERMINALS = ('differential', 'rse', 'nrse', 'pseudo_differential', 'default')


@dataclass(frozen=True)
class DaqmxTaskSettings:
    """The timing of a hardware-timed task."""

    block: float = setting(0.05, 'length of one read, s (rate × block samples)',
                           minimum=0.001, maximum=10.0)
    buffer: float = setting(10.0, "length of the driver's buffer, s (room for a busy "
                            'host before an overrun)', minimum=0.1, maximum=600.0)
    max_clock_drift: float = setting(0.002, 'realign t0 when the DAQ clock and the host '
                                     'clock differ by more, s', minimum=1e-5,
                                     maximum=1.0)
    restart_period: float = setting(1.0, 'wait before restarting a failed task, s',
                                    minimum=0.01, maximum=60.0)


@dataclass(frozen=True)
class DaqmxLoadCellSettings(DaqmxTaskSettings):
    """The load cell's analog-input channel and its calibration."""

    channel: str = setting('Dev1/ai0', 'the physical channel (NI MAX name)')
    measurement: str = setting('voltage', 'voltage (an amplified cell: N per V) or bridge '
                               '(a bare bridge: mV/V and capacity)',
                               choices=('voltage', 'bridge'))
    terminal: str = setting('differential', 'terminal configuration', choices=TERMINALS)
    range: float = setting(10.0, 'input range ±, V (voltage) or mV/V (bridge)',
                           minimum=1e-3, maximum=100.0)
    newtons_per_volt: float = setting(1.0, 'calibration of an amplified cell, N/V',
                                      minimum=-1e6, maximum=1e6)
    sensitivity: float = setting(2.0, 'rated output of a bridge, mV/V at capacity',
                                 minimum=1e-3, maximum=100.0)
    capacity: float = setting(10.0, 'rated capacity of a bridge, N', minimum=1e-3,
                              maximum=1e6)
    excitation: float = setting(10.0, 'bridge excitation voltage, V', minimum=0.1,
                                maximum=20.0)
    calibration_offset: float = setting(0.0, 'force at zero signal, N (the tare removes '
                                        'what remains)', minimum=-1e6, maximum=1e6)

    def __post_init__(self) -> None:
        check_fields(self, out_of_range('daqmx'))
        if self.measurement == 'voltage' and self.newtons_per_volt == 0:
            raise ValueError('daqmx newtons_per_volt = 0 is not allowed: allowed a non-zero '
                             'calibration, N/V')

    def force(self, raw: np.ndarray) -> np.ndarray:
        """Force, N, of raw readings (V, or V/V of a bridge)."""
        raw = np.asarray(raw, dtype=float)
        if self.measurement == 'voltage':
            return raw * self.newtons_per_volt + self.calibration_offset
        return raw * 1e3 / self.sensitivity * self.capacity + self.calibration_offset


@dataclass(frozen=True)
class DaqmxEncoderSettings(DaqmxTaskSettings):
    """The pendulum's quadrature encoder on a counter's angular-encoder channel."""

    counter: str = setting('Dev1/ctr0', 'the counter (NI MAX name)')
    decoding: str = setting('x4', 'quadrature decoding', choices=('x1', 'x2', 'x4'))
    z_index: bool = setting(False, 'reset the angle at the Z index pulse')
    z_index_angle: float = setting(0.0, 'the angle the Z index resets to, rad',
                                   minimum=-7.0, maximum=7.0)
    sample_clock: str = setting('', 'terminal of the sample clock (a counter has none of '
                                'its own: e.g. /Dev1/ai/SampleClock of a running AI task, '
                                "or a counter output); empty: the driver's default")

    def __post_init__(self) -> None:
        check_fields(self, out_of_range('daqmx'))


class SampleClock:
    """Stamps of a hardware-timed task: t₀ + k/rate, t₀ realigned when the drift is too big.

    Args:
        rate: samples per second, Hz.
        max_drift: s.
    """

    def __init__(self, rate: float, max_drift: float):
        self.rate = rate
        self.max_drift = max_drift
        self.t0: float | None = None
        self.index = 0
        self.alignment_error = float('nan')
        self.drift = 0.0
        self.realignments = 0
        self.gaps = 0
        self.lost_samples_estimate = 0

    def start(self, before: float, after: float) -> None:
        """The task started between host times ``before`` and ``after`` (s)."""
        if self.t0 is not None:
            self.gaps += 1
            # What the gap cost: the samples the old clock would have stamped meanwhile.
            self.lost_samples_estimate += max(0, int((before - self.t0) * self.rate)
                                              - self.index)
        self.t0 = 0.5 * (before + after)
        self.alignment_error = 0.5 * (after - before)
        self.index = 0

    def stamps(self, count: int, host_now: float, available: int) -> np.ndarray:
        """Stamps (s) of the next ``count`` samples, read at ``host_now`` with ``available``
        samples still in the driver's buffer."""
        assert self.t0 is not None, 'start() first'
        stamps = self.t0 + (self.index + np.arange(count)) / self.rate
        self.index += count
        newest = self.t0 + (self.index + available - 1) / self.rate
        # The newest sample was taken at most one sample period before host_now.
        self.drift = host_now - newest - 0.5 / self.rate
        if abs(self.drift) > self.max_drift:
            self.t0 += self.drift
            self.realignments += 1
        return stamps


class BlockStream:
    """A task's events (start, block, fault; bifr_bench.sources.daqmx_adapter.Event) →
    stamped blocks; faults counted.

    Args:
        rate: samples per second, Hz.
        max_drift: s (SampleClock).
    """

    def __init__(self, rate: float, max_drift: float):
        self.clock = SampleClock(rate, max_drift)
        self.faults = 0
        self.last_fault = ''
        self.samples = 0
        self._reported = 0

    def handle(self, kind: str, values: np.ndarray | None, times: tuple[float, float],
               message: str = '') -> tuple[np.ndarray, np.ndarray] | None:
        """(stamps s, values) of a block; None for a start or a fault."""
        if kind == 'start':
            self.clock.start(*times)
        elif kind == 'fault':
            self.faults += 1
            self.last_fault = message
        elif kind == 'block' and values is not None and self.clock.t0 is not None:
            values = np.asarray(values, dtype=float).ravel()
            self.samples += len(values)
            return self.clock.stamps(len(values), times[0], int(times[1])), values
        return None

    def problem(self) -> str:
        """The faults since the last call (empty: none)."""
        new = self.faults - self._reported
        self._reported = self.faults
        return f'{new} DAQ faults, task restarted (last: {self.last_fault})' if new else ''

    def status(self) -> dict[str, object]:
        c = self.clock
        return {'daqmx_samples': self.samples, 'daqmx_faults': self.faults,
                'daqmx_gaps': c.gaps, 'daqmx_lost_samples_estimate': c.lost_samples_estimate,
                'daqmx_clock_drift_s': c.drift, 'daqmx_realignments': c.realignments,
                'daqmx_alignment_error_s': c.alignment_error}
