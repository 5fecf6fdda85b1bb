"""What the four sensor nodes share: the source (virtual bench or lab file), the replay
clock, the configuration file, and diagnostics."""

from __future__ import annotations

import time
from abc import abstractmethod
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Any, TypeVar, cast

import numpy as np
from builtin_interfaces.msg import Time
from rclpy.node import Node
from rclpy.publisher import Publisher

from bifr_bench.config import config_parameters, node_section, resolve_config_path
from bifr_bench.message_batches import BENCH_STATE_ARRAYS, BenchStateBatch, CdrError
from bifr_bench.parameters import from_parameters
from bifr_bench.ros.diagnostics import (
    ERROR,
    OK,
    STALE,
    WARN,
    DiagnosticsPublisher,
    RateCounter,
    Status,
)
from bifr_bench.ros.intake import PolledIntake
from bifr_bench.ros.node_main import StartupError
from bifr_bench.ros.parameters import Parameter, declare_parameters
from bifr_bench.ros.qos import SENSOR_QOS
from bifr_bench.ros.queued import queued_messages
from bifr_bench.ros.time import to_stamp
from bifr_bench.small_batches import decode
from bifr_bench.sources.daqmx_acquisition import BlockStream
from bifr_bench.sources.errors import LabFileError
from bifr_bench.topics import BENCH_STATE
from bifr_msgs.msg import BenchState

T = TypeVar('T')

SOURCES = ('sim', 'csv', 'natnet', 'serial', 'daqmx', 'manual')
# Ground-truth messages one callback takes at most (1 s of /bench/state at 100 msg/s).
_TRUTH_DRAIN_LIMIT = 100
# The sensor nodes: the keys the config file's sensors section may have.
SENSOR_NAMES = ('load_cell', 'pendulum', 'mocap', 'stroboscope')

COMMON_PARAMETERS = [
    Parameter('source', 'sim', 'where samples come from: "sim" (the virtual bench on '
              '/bench/state), "csv" (replay of a lab export at its recorded timing), or the '
              'instrument itself: "natnet" (mocap), "serial" (pendulum, stroboscope), '
              '"daqmx" (load_cell, pendulum), "manual" (stroboscope); docs/instruments.md',
              choices=SOURCES),
    *config_parameters("; its sensors.<node> section gives this node's defaults"),
    Parameter('csv_file', '', 'lab export replayed when source is "csv"'),
    Parameter('seed', 0, "seed of the sensor's noise", minimum=0),
    Parameter('wait_for_subscribers', 0, 'with source "csv": start the replay once this many '
              'subscribers are matched (0: at once)', minimum=0, maximum=1000),
]


@dataclass(frozen=True)
class TruthState:
    """One ground-truth batch (bifr_msgs/BenchState) with only the arrays a sensor reads.

    Attributes:
        stamp_ns: header stamp, ns (the batch's first sample).
        flapping_frequency: f, Hz. sample_period: s. motor_time: s.
        count: samples in the batch.
        arrays: the per-sample arrays the sensor asked for (``SensorNode.TRUTH_ARRAYS``),
            by field name, each shape (count,); also readable as attributes.
    """

    stamp_ns: int
    flapping_frequency: float
    sample_period: float
    motor_time: float
    count: int
    arrays: dict[str, np.ndarray]

    def __getattr__(self, name: str) -> np.ndarray:
        try:
            return self.__dict__['arrays'][name]
        except KeyError:
            raise AttributeError(f'the truth of this sensor has no array {name!r} (add it to '
                                 'its TRUTH_ARRAYS)') from None


def truth_states(raw: list[bytes], arrays: tuple[str, ...]) -> list[TruthState]:
    """The ground-truth batches of serialized bifr_msgs/BenchState messages ``raw``, decoded
    together, with only the per-sample ``arrays`` (bifr_bench.message_batches names).

    Raises:
        CdrError: a message that is not a BenchState.
    """
    batch = cast(BenchStateBatch, decode('bifr_msgs/msg/BenchState', raw, arrays=arrays))
    frequency, period = batch.flapping_frequency.tolist(), batch.sample_period.tolist()
    motor, counts = batch.motor_time.tolist(), batch.counts.tolist()
    offsets = {name: values.offsets.tolist() for name, values in batch.arrays.items()}
    return [TruthState(stamp, frequency[i], period[i], motor[i], counts[i],
                       {name: values.values[offsets[name][i]:offsets[name][i + 1]]
                        for name, values in batch.arrays.items()})
            for i, stamp in enumerate(batch.header.stamp_ns.tolist())]


class SensorNode(Node):
    """Base of a sensor node.

    Subclasses give their parameters, turn ground-truth batches into messages
    (``publish_truth``) and replay lab files (``load_file``, ``publish_replayed``). The
    ground truth is taken raw and decoded in bulk, only the arrays of ``TRUTH_ARRAYS``: a
    sensor does not pay for the fields it does not measure.

    Args:
        name: node name, also the section of the config file (``sensors.<name>``).
        parameters: the sensor's own parameters.
    """

    #: The BenchState arrays ``publish_truth`` reads (bifr_bench.message_batches names).
    TRUTH_ARRAYS: tuple[str, ...] = BENCH_STATE_ARRAYS
    #: The sensor's readings' publisher (each subclass makes it in ``setup_sensor``).
    publisher: Publisher

    def __init__(self, name: str, parameters: list[Parameter]):
        super().__init__(name)
        self.daqmx: Any = None   # a DaqmxReader (read_daqmx; its module loads NI's driver)
        self.blocks: BlockStream | None = None
        common = declare_parameters(self, COMMON_PARAMETERS)
        self.config_path = resolve_config_path(common['robot_model'], common['config_file'])
        where = f'config_file {str(self.config_path)!r}: sensors'
        unknown = sorted(str(k) for k in node_section(self.config_path, 'sensors')
                         if k not in SENSOR_NAMES)
        if unknown:
            raise StartupError(f'{where}.{unknown[0]} is not a sensor node (allowed keys: '
                               f'{", ".join(SENSOR_NAMES)})')
        section = (f'{where}.{name}', node_section(self.config_path, 'sensors', name))
        self.settings: dict[str, Any] = {
            **common, **declare_parameters(self, parameters, section=section)}
        self.published = RateCounter()
        self.invalid_samples = 0
        # Samples are handled in float seconds since this integer-nanosecond origin.
        self.origin_ns: int | None = None
        self.last_sample_wall: float | None = None
        self.configured_rate = float(self.settings.get('rate', 0.0))
        self.setup_sensor()
        if common['source'] == 'sim':
            poll_period = self.truth_poll_period()
            if poll_period is None:
                self._truth = self.create_subscription(
                    BenchState, BENCH_STATE, self._on_truth_data, SENSOR_QOS, raw=True)
            else:   # taken on a timer: no wake-up per ground-truth message (ros/intake.py)
                self._intake = PolledIntake(self, f'{name}_intake')
                self._intake.subscribe(BENCH_STATE, BenchState, SENSOR_QOS)
                self.create_timer(poll_period, self._take_truth)
        elif common['source'] != 'csv':
            if common['source'] not in self.LIVE_SOURCES:
                raise StartupError(
                    f'parameter \'source\' = {common["source"]!r} is not a source of {name}: '
                    f'allowed {", ".join(repr(s) for s in ("sim", "csv") + self.LIVE_SOURCES)}')
            # Live samples carry absolute stamps (s, the system clock): the origin is now.
            self.origin_ns = self.get_clock().now().nanoseconds
            self.setup_live_source(common['source'])
        else:
            if not common['csv_file']:
                raise StartupError("parameter 'csv_file' must name a file when source is "
                                   '"csv"')
            try:
                self._replay_times = self.load_file(Path(common['csv_file']))
            except LabFileError as error:
                raise StartupError(str(error)) from error
            times = self._replay_times
            if len(times) > 1 and times[-1] > times[0]:
                self.configured_rate = (len(times) - 1) / (times[-1] - times[0])
            self._replay_index = 0
            self._replay_start_wall: float | None = None
            self.create_timer(0.005, self._on_replay_timer)
        DiagnosticsPublisher(self, self._status)

    def settings_of(self, cls: type[T], prefix: str = '') -> T:
        """The settings dataclass ``cls`` made of this node's parameters ``prefix`` + field
        (bifr_bench.parameters.from_parameters); StartupError if ``cls`` refuses them."""
        try:
            return from_parameters(cls, self.settings, prefix)
        except ValueError as error:
            raise StartupError(str(error)) from error

    # The instrument sources this sensor has besides "sim" and "csv".
    LIVE_SOURCES: tuple[str, ...] = ()

    def setup_live_source(self, source: str) -> None:
        """Open the instrument of ``source`` (one of LIVE_SOURCES); raise StartupError."""
        raise StartupError(f'source {source!r} is not implemented by {self.get_name()}')

    def live_seconds(self, absolute: float) -> float:
        """A live sample's time (s, system clock) as seconds since the origin."""
        assert self.origin_ns is not None
        return absolute - self.origin_ns * 1e-9

    def source_problem(self) -> str:
        """What went wrong with the instrument since the last status (empty: nothing);
        a problem makes the status ERROR."""
        return self.blocks.problem() if self.blocks is not None else ''

    def read_daqmx(self, reader: Any, max_clock_drift: float, period: float,
                   publish: Callable[[np.ndarray, np.ndarray], int]) -> None:
        """Publish the blocks of an NI-DAQmx task (``reader``: a daqmx_adapter.DaqmxReader),
        taken every ``period`` s, each stamped on the task's sample clock at ``rate``
        (BlockStream, realigned past ``max_clock_drift`` s), by ``publish(stamps s since the
        origin, values) -> count``. The task's faults are the source problem, its clock's
        figures in the status; it is closed with the node."""
        self.daqmx = reader
        self.blocks = BlockStream(self.settings['rate'], max_clock_drift)
        self.create_timer(period, partial(self._on_daqmx, publish))

    def _on_daqmx(self, publish: Callable[[np.ndarray, np.ndarray], int]) -> None:
        assert self.daqmx is not None and self.blocks is not None
        for event in self.daqmx.drain():
            block = self.blocks.handle(event.kind, event.values, event.times, event.message)
            if block is not None:
                stamps, values = block
                self._published(publish(np.array([self.live_seconds(t) for t in stamps]),
                                        values))

    @abstractmethod
    def setup_sensor(self) -> None:
        """Create the sensor models and ``self.publisher`` from ``self.settings``."""

    def stamp(self, seconds: float) -> Time:
        """The stamp of a sample at ``seconds`` after the node's origin."""
        assert self.origin_ns is not None
        return to_stamp(seconds, self.origin_ns)

    @abstractmethod
    def publish_truth(self, times: np.ndarray, state: TruthState) -> int:
        """Publish what the sensor measures of one ground-truth batch (``times``: s since
        the origin); return the count."""

    @abstractmethod
    def load_file(self, path: Path) -> np.ndarray:
        """Read the lab export; return its sample times (s from the file's start)."""

    @abstractmethod
    def publish_replayed(self, indices: range, stamps: np.ndarray) -> int:
        """Publish file samples ``indices`` at ``stamps`` (s since the origin); return the
        count."""

    def valid_samples(self, stamps: np.ndarray, values: np.ndarray,
                      valid: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Keep the samples of a lab file that are usable (finite, or ``valid``); count the
        others in the diagnostics' invalid samples."""
        good = np.isfinite(values) if valid is None else valid
        self.invalid_samples += int(np.count_nonzero(~good))
        return stamps[good], values[good]

    def truth_poll_period(self) -> float | None:
        """None: handle each ground-truth message as it arrives (a sensor that publishes
        per truth batch). A period (s): take the ground truth on a timer of that period
        instead (a slow sensor, whose readings may be that much late)."""
        return None

    def destroy_node(self) -> None:
        """Close the NI-DAQmx task and the ground-truth intake (if any), then the node."""
        if self.daqmx is not None:
            self.daqmx.close()
        intake = getattr(self, '_intake', None)
        if intake is not None:
            intake.destroy()
        super().destroy_node()

    def _take_truth(self) -> None:
        raw = self._intake.take(BENCH_STATE, 10 * _TRUTH_DRAIN_LIMIT)
        if raw:
            self._truth_batch(raw)

    def _on_truth_data(self, data: bytes) -> None:
        # This batch and those queued behind it, decoded together.
        self._truth_batch([data, *queued_messages(self._truth, _TRUTH_DRAIN_LIMIT)])

    def _truth_batch(self, raw: list[bytes]) -> None:
        try:
            states = truth_states(raw, self.TRUTH_ARRAYS)
        except CdrError:
            self.invalid_samples += len(raw)   # not from bench_sim: nothing to measure
            return
        for state in states:
            self._on_truth(state)

    def _on_truth(self, state: TruthState) -> None:
        count = state.count
        if count == 0:
            return
        first_ns = state.stamp_ns
        if self.origin_ns is None:
            self.origin_ns = first_ns
        times = (first_ns - self.origin_ns) * 1e-9 + np.arange(count) * state.sample_period
        published = self.publish_truth(times, state)
        self._published(published)

    def _on_replay_timer(self) -> None:
        if self._replay_start_wall is None:
            if self.publisher.get_subscription_count() < self.settings['wait_for_subscribers']:
                return
            self._replay_start_wall = time.monotonic()
            self.origin_ns = self.get_clock().now().nanoseconds
        elapsed = time.monotonic() - self._replay_start_wall
        times = self._replay_times
        end = int(np.searchsorted(times, times[0] + elapsed, side='right'))
        if end > self._replay_index:
            indices = range(self._replay_index, end)
            stamps = times[self._replay_index:end] - times[0]
            self._published(self.publish_replayed(indices, stamps))
            self._replay_index = end

    def _published(self, count: int) -> None:
        if count:
            self.published.add(count)
            self.last_sample_wall = time.monotonic()

    def _status(self, period: float) -> Status:
        rate = self.published.rate(period)
        age = (time.monotonic() - self.last_sample_wall) if self.last_sample_wall else None
        values: dict[str, object] = {
            'source': self.settings['source'],
            'seed': self.settings['seed'],    # the noise's seed: recorded with the run
            'configured_rate_hz': self.configured_rate,
            'achieved_rate_hz': rate,
            'published_samples': self.published.total,
            'invalid_samples': self.invalid_samples,
            'last_sample_age_s': age if age is not None else 'none yet',
        }
        values.update(self.extra_status())
        problem = self.source_problem()
        if problem:
            return Status(ERROR, problem, values)
        if age is None or age > 1.0:
            return Status(STALE, 'no samples' if age is None else f'no sample for {age:.1f} s',
                          values)
        # 5 %, but at least one sample per window: a slow sensor's count in a window
        # is ±1 by where its samples fall.
        tolerance = max(0.05 * self.configured_rate, 1.0 / period if period > 0 else 0.0)
        if self.configured_rate and abs(rate - self.configured_rate) > tolerance:
            return Status(WARN, f'rate {rate:.1f} Hz, configured {self.configured_rate:g} Hz',
                          values)
        return Status(OK, 'ok', values)

    def extra_status(self) -> dict[str, object]:
        """Sensor-specific diagnostics values (here: the NI-DAQmx task's, if any)."""
        return self.blocks.status() if self.blocks is not None else {}
