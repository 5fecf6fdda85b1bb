"""The thin adapter to NI's ``nidaqmx`` package: create the task, read blocks on a thread,
restart after a fault. Every call to the driver is here; the numbers are handled by
bifr_bench.sources.daqmx_acquisition.

``nidaqmx`` is NI's Python API; it calls NI's NI-DAQmx driver (a C library NI ships for
Windows and some Linux distributions). Without the driver nothing can be read: the node
then refuses to start with one line naming what to install.
"""

from __future__ import annotations

import queue
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from bifr_bench.sources.daqmx_acquisition import (
    DaqmxEncoderSettings,
    DaqmxLoadCellSettings,
    DaqmxTaskSettings,
)

INSTALL_HINT = ('install NI-DAQmx (NI\'s driver, "ni-daqmx" from NI\'s Linux repository or '
                'the Windows installer) on the DAQ computer; docs/instruments.md')


class DaqmxUnavailable(RuntimeError):
    """The nidaqmx package or NI's driver is missing (one line, with what to install)."""


def check_driver() -> str:
    """The NI-DAQmx driver's version.

    Raises:
        DaqmxUnavailable: the package or the driver is missing.
    """
    try:
        import nidaqmx.system
        from nidaqmx.errors import DaqNotFoundError
    except ImportError as error:
        raise DaqmxUnavailable(f'source daqmx needs the nidaqmx package ({error}); '
                               f'pip install nidaqmx, and {INSTALL_HINT}') from error
    try:
        version = nidaqmx.system.System.local().driver_version
    except (DaqNotFoundError, OSError) as error:
        raise DaqmxUnavailable(f'source daqmx: the NI-DAQmx driver is not installed '
                               f'({str(error).splitlines()[0]}); {INSTALL_HINT}') from error
    return f'{version.major_version}.{version.minor_version}.{version.update_version}'


def _load_cell_channel(task: Any, settings: DaqmxLoadCellSettings) -> None:
    from nidaqmx.constants import (
        BridgeConfiguration,
        BridgeUnits,
        ExcitationSource,
        TerminalConfiguration,
    )

    if settings.measurement == 'voltage':
        terminal = {'differential': 'DIFF', 'rse': 'RSE', 'nrse': 'NRSE',
                    'pseudo_differential': 'PSEUDO_DIFF', 'default': 'DEFAULT'}
        task.ai_channels.add_ai_voltage_chan(
            settings.channel, terminal_config=TerminalConfiguration[terminal[settings.terminal]],
            min_val=-settings.range, max_val=settings.range)
    else:
        task.ai_channels.add_ai_bridge_chan(
            settings.channel, min_val=-settings.range * 1e-3, max_val=settings.range * 1e-3,
            units=BridgeUnits.VOLTS_PER_VOLT, bridge_config=BridgeConfiguration.FULL_BRIDGE,
            voltage_excit_source=ExcitationSource.INTERNAL,
            voltage_excit_val=settings.excitation)


def _encoder_channel(task: Any, settings: DaqmxEncoderSettings,
                     counts_per_revolution: int) -> None:
    from nidaqmx.constants import AngleUnits, EncoderType

    per_pulse = {'x1': 1, 'x2': 2, 'x4': 4}[settings.decoding]
    task.ci_channels.add_ci_ang_encoder_chan(
        settings.counter, decoding_type=EncoderType[f'X_{per_pulse}'],
        zidx_enable=settings.z_index, zidx_val=settings.z_index_angle,
        units=AngleUnits.RADIANS, pulses_per_rev=counts_per_revolution // per_pulse)


def encoder_pulses(settings: DaqmxEncoderSettings, counts_per_revolution: int) -> int:
    """Pulses per revolution of the encoder's disc.

    Raises:
        ValueError: the counts are not a whole number of pulses at this decoding.
    """
    per_pulse = {'x1': 1, 'x2': 2, 'x4': 4}[settings.decoding]
    if counts_per_revolution % per_pulse:
        raise ValueError(f'counts_per_revolution = {counts_per_revolution} is not a multiple '
                         f'of {per_pulse} ({settings.decoding} decoding counts {per_pulse} '
                         f'edges per pulse)')
    return counts_per_revolution // per_pulse


@dataclass(frozen=True)
class Event:
    """What the reader thread saw: a start, a block, or a fault.

    Attributes:
        kind: 'start' (times: before, after), 'block' (values, times: host time, samples
            still in the buffer) or 'fault' (message).
    """

    kind: str
    values: np.ndarray | None = None
    times: tuple[float, float] = (0.0, 0.0)
    message: str = ''


class DaqmxReader:
    """Runs one hardware-timed task on a thread: start, read blocks, restart on a fault.

    Args:
        settings: timing.
        rate: samples per second, Hz.
        add_channel: adds the task's channel (called with the new task).
    """

    def __init__(self, settings: DaqmxTaskSettings, rate: float,
                 add_channel: Callable[[Any], None], clock_source: str = ''):
        self.settings = settings
        self.rate = rate
        self.add_channel = add_channel
        self.clock_source = clock_source
        self.events: queue.SimpleQueue[Event] = queue.SimpleQueue()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name='daqmx', daemon=True)
        self._thread.start()

    def _run(self) -> None:
        import nidaqmx
        from nidaqmx.constants import AcquisitionType
        from nidaqmx.errors import DaqError

        block = max(1, int(round(self.settings.block * self.rate)))
        while not self._stop.is_set():
            try:
                with nidaqmx.Task() as task:
                    self.add_channel(task)
                    task.timing.cfg_samp_clk_timing(
                        self.rate, source=self.clock_source,
                        sample_mode=AcquisitionType.CONTINUOUS,
                        samps_per_chan=int(self.settings.buffer * self.rate))
                    before = time.time()
                    task.start()
                    self.events.put(Event('start', times=(before, time.time())))
                    while not self._stop.is_set():
                        values = np.asarray(task.read(number_of_samples_per_channel=block,
                                                      timeout=10 * self.settings.block + 1),
                                            dtype=float)
                        self.events.put(Event('block', values, (
                            time.time(), float(task.in_stream.avail_samp_per_chan))))
            except DaqError as error:
                # Overrun (-200279), device removed (-50405, -201003), ...: restart.
                self.events.put(Event('fault', message=str(error).splitlines()[0]))
                self._stop.wait(self.settings.restart_period)

    def drain(self) -> list[Event]:
        out = []
        while True:
            try:
                out.append(self.events.get_nowait())
            except queue.Empty:
                return out

    def close(self) -> None:
        self._stop.set()
        self._thread.join(timeout=10 * self.settings.block + 2)


def load_cell_reader(settings: DaqmxLoadCellSettings, rate: float) -> DaqmxReader:
    """The load cell's task, sampled at ``rate`` (Hz) (call check_driver first)."""
    return DaqmxReader(settings, rate, lambda task: _load_cell_channel(task, settings))


def encoder_reader(settings: DaqmxEncoderSettings, rate: float,
                   counts_per_revolution: int) -> DaqmxReader:
    """The encoder's task, sampled at ``rate`` (Hz) (call check_driver first)."""
    encoder_pulses(settings, counts_per_revolution)
    return DaqmxReader(settings, rate,
                       lambda task: _encoder_channel(task, settings, counts_per_revolution),
                       clock_source=settings.sample_clock)
