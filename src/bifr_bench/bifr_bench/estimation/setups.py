"""The two setups as strategies: what a cycle needs, its signals and its thrust.

- Fixed test (:class:`FixedSetup`): the robot on the load cell; a cycle needs the cell's
  samples past its end; its thrust is the mean tare-corrected force, T_k; γ ≡ 0, Δv ≡ 0;
  a zero read after the run completes the tare protocol (:class:`LoadCellTare`).
- Oscillatory test (:class:`PendulumSetup`): the robot on the pendulum; a cycle needs the
  Δv stream (the encoder's γ differentiated) past its end; its signals are the mean γ and
  the robot's Δv on the phase grid; its thrust is the moment balance about the hinge,
  T_k = (m + m_r/2)·g·sin γ̄_k (corrected for a compliant mount's static deflection,
  ``mean_thrust.hinge_thrust``). The load cell is unused.

  Which sensor gives Δv: on a rigid mount the robot is rigidly at l·d̂, so the encoder's
  Δv = l·γ̇ (1 kHz, quantized finely) *is* the robot's; on a compliant mount the encoder
  sees only the rod's line, and the robot's Δv comes from markers 1 & 2, which ride with
  it (:mod:`bifr_bench.estimation.robot_velocity`); the difference, markers − encoder, is
  the mount's part ("bending part") and is reported per cycle.
"""

from __future__ import annotations

import math
from typing import NamedTuple, Protocol

import numpy as np

from bifr_bench.estimation.differentiator import SavitzkyGolayDifferentiator
from bifr_bench.estimation.mean_thrust import MeanThrustAccumulator, hinge_thrust
from bifr_bench.estimation.robot_velocity import MarkerDeltaV
from bifr_bench.estimation.settings import EstimatorSettings
from bifr_bench.estimation.signals import SampleBuffer, interval_mean, resample
from bifr_bench.estimation.uncertainty import (
    LoadCellZero,
    ZeroCorrection,
    zero_correction,
    zero_standard_uncertainty,
)


class CycleSignals(NamedTuple):
    """One cycle's setup-specific signals.

    Attributes:
        pendulum_angle: rad, mean encoder γ over the cycle (0 in the fixed test).
        mean_thrust: N, mean tare-corrected load-cell force (NaN in the oscillatory test).
        thrust: N, load-cell thrust on the phase grid, shape (n,) (fixed) or (0,).
        delta_v: m/s, the robot's Δv on the phase grid, shape (n,) (zeros in the fixed
            test).
        complete: every value is finite (no stream had a hole in the cycle).
        hinge_delta_v: m/s, l·γ̇ from the encoder on the grid, shape (n,), when Δv is
            from the markers (a compliant mount); else shape (0,).
    """

    pendulum_angle: float
    mean_thrust: float
    thrust: np.ndarray
    delta_v: np.ndarray
    complete: bool
    hinge_delta_v: np.ndarray = np.empty(0)


class Setup(Protocol):
    """What the estimator asks of a setup."""

    @property
    def required(self) -> tuple[str, ...]:
        """Streams a cycle of this setup cannot be closed without."""

    @property
    def steady_angle_tolerance(self) -> float | None:
        """rad: the steady rule's γ tolerance (None: γ is not part of it)."""

    def add_load_cell(self, stamps: np.ndarray, force: np.ndarray) -> bool:
        """Keep (screened) load-cell samples (s, N; (k,) each); whether cycles may close
        on them."""

    def add_markers(self, stamps: np.ndarray, positions: np.ndarray) -> None:
        """Keep frames (s, (k,); (k, 6, 3) m by id) whose markers 1, 2, 5, 6 are usable."""

    def ready(self, end: float) -> bool:
        """Whether this setup's stream has delivered past ``end`` (s)."""

    def signals(self, start: float, end: float, grid_times: np.ndarray) -> CycleSignals:
        """The cycle's signals between ``start`` and ``end`` (s) on ``grid_times`` (s)."""

    def cycle_thrust(self, signals: CycleSignals) -> float:
        """T_k, N, of a complete cycle."""

    def zero_correction(self, accumulator: MeanThrustAccumulator) -> ZeroCorrection | None:
        """The load cell's zero correction of the mean's cycles (None: not used)."""

    def buffers(self) -> tuple[SampleBuffer, ...]:
        """This setup's own sample buffers (to trim and count)."""


class LoadCellTare:
    """The load cell's zeros: the tare at the start and the zeros read at rest.

    The tare is the mean of the first ``tare_duration`` seconds of readings (robot at
    rest); zeros read later (bifr_msgs/LoadCellZero) are kept in the frame of the
    estimator's forces (``load_cell_offset`` and the tare subtracted).

    Args:
        settings: the estimator's settings.
    """

    def __init__(self, settings: EstimatorSettings):
        self.settings = settings
        self._start: float | None = None
        self._readings: list[float] = []
        self.tare: float | None = None
        self.zeros: list[LoadCellZero] = []

    def _completing(self, stamps: np.ndarray) -> int | None:
        """Index of the reading among ``stamps`` (s, (k,), increasing) that would complete
        the tare (None: none of them)."""
        if self.tare is not None or not stamps.size:
            return None
        start = self._start if self._start is not None else float(stamps[0])
        index = int(np.searchsorted(stamps, start + self.settings.tare_duration, side='left'))
        return index if index < stamps.size else None

    def add_readings(self, stamps: np.ndarray, force: np.ndarray) -> None:
        """Screened readings (s, N; (k,) each, stamps increasing) while the tare window is
        open: the readings before ``tare_duration`` are averaged at the first after it."""
        if self.tare is not None or not stamps.size:
            return
        if self._start is None:
            self._start = float(stamps[0])
        end = self._completing(stamps)
        self._readings.extend(force[:end].tolist())
        if end is not None:
            readings = np.array(self._readings)
            self.tare = float(readings.mean()) if readings.size else 0.0
            if readings.size:
                middle = self._start + 0.5 * self.settings.tare_duration
                self.zeros.append(LoadCellZero(middle, 0.0, zero_standard_uncertainty(readings)))
            self._readings = []

    def add_zero(self, stamp: float, residual: float, uncertainty: float) -> bool:
        """A zero read at rest (s, N, N); whether it was accepted (see Estimator)."""
        if not (math.isfinite(stamp) and math.isfinite(residual) and math.isfinite(uncertainty)
                and uncertainty >= 0.0) or (self.zeros and stamp <= self.zeros[-1].time):
            return False
        frame = self.settings.load_cell_offset + (self.tare or 0.0)
        self.zeros.append(LoadCellZero(stamp, residual - frame, uncertainty))
        return True

    def zero_at(self, start: float) -> float:
        """N: the zero subtracted from a cycle starting at ``start`` (NaN: in the tare)."""
        s = self.settings
        if self.tare is not None and self._start is not None \
                and start >= self._start + s.tare_duration:
            return s.load_cell_offset + self.tare
        return math.nan

    def correction(self, accumulator: MeanThrustAccumulator) -> ZeroCorrection:
        """The zero correction of the accumulated cycles: the zeros on their two sides."""
        before = next((z for z in reversed(self.zeros) if z.time <= accumulator.start_time),
                      None)
        after = next((z for z in self.zeros if z.time >= accumulator.end_time), None)
        return zero_correction(before, after, accumulator.mean_time,
                               self.settings.load_cell_drift_uncertainty)


class FixedSetup:
    """The fixed test: the robot clamped to the load cell.

    Args:
        settings: the estimator's settings.
        tare: the load cell's zeros.
    """

    required = ('load_cell', 'markers', 'flapping_angle')
    steady_angle_tolerance = None

    def __init__(self, settings: EstimatorSettings, tare: LoadCellTare):
        self.settings = settings
        self.tare = tare
        self.load_cell = SampleBuffer()

    def add_load_cell(self, stamps: np.ndarray, force: np.ndarray) -> bool:
        self.load_cell.extend(stamps, force)
        return True

    def add_markers(self, stamps: np.ndarray, positions: np.ndarray) -> None:
        return None

    def ready(self, end: float) -> bool:
        return self.load_cell.last_time >= end

    def signals(self, start: float, end: float, grid_times: np.ndarray) -> CycleSignals:
        s = self.settings
        zero = self.tare.zero_at(start)
        times, (values,) = self.load_cell.window(start, end)
        mean_thrust = interval_mean(times, values, start, end, s.load_cell_max_gap) - zero
        thrust = resample(times, values, grid_times, s.load_cell_max_gap) - zero
        complete = math.isfinite(mean_thrust) and bool(np.all(np.isfinite(thrust)))
        return CycleSignals(0.0, mean_thrust, thrust, np.zeros(grid_times.size), complete)

    def cycle_thrust(self, signals: CycleSignals) -> float:
        return signals.mean_thrust

    def zero_correction(self, accumulator: MeanThrustAccumulator) -> ZeroCorrection:
        return self.tare.correction(accumulator)

    def buffers(self) -> tuple[SampleBuffer, ...]:
        return (self.load_cell,)


class PendulumSetup:
    """The oscillatory test: the robot at the end of the free pendulum.

    Args:
        settings: the estimator's settings.
        encoder: the encoder's γ samples (shared with the cross-checks).
        differentiator: the encoder's γ̇ (Δv = l·γ̇) stream.
    """

    required = ('encoder', 'markers', 'flapping_angle')

    def __init__(self, settings: EstimatorSettings, encoder: SampleBuffer,
                 differentiator: SavitzkyGolayDifferentiator):
        self.settings = settings
        self.steady_angle_tolerance = settings.steady_angle_tolerance
        self.encoder = encoder
        self.differentiator = differentiator
        self.markers = MarkerDeltaV(settings) if settings.compliant else None

    def add_load_cell(self, stamps: np.ndarray, force: np.ndarray) -> bool:
        return False   # the pendulum's thrust is from γ: the cell is unused

    def add_markers(self, stamps: np.ndarray, positions: np.ndarray) -> None:
        if self.markers is not None:
            self.markers.add(stamps, positions)

    def ready(self, end: float) -> bool:
        return self.differentiator.output.last_time >= end

    def signals(self, start: float, end: float, grid_times: np.ndarray) -> CycleSignals:
        s = self.settings
        times, (values,) = self.encoder.window(start, end)
        pendulum_angle = interval_mean(times, values, start, end, s.encoder_max_gap)
        times, (_, rates) = self.differentiator.output.window(start, end)
        delta_v = s.rod_length * resample(times, rates, grid_times,
                                          1.5 * s.encoder_sample_period)
        complete = math.isfinite(pendulum_angle) and bool(np.all(np.isfinite(delta_v)))
        if self.markers is None:
            return CycleSignals(pendulum_angle, math.nan, np.empty(0), delta_v, complete)
        robot = self.markers.cycle(start, end, (grid_times - start) / (end - start))
        complete = complete and bool(np.all(np.isfinite(robot)))
        return CycleSignals(pendulum_angle, math.nan, np.empty(0), robot, complete, delta_v)

    def cycle_thrust(self, signals: CycleSignals) -> float:
        return hinge_thrust(signals.pendulum_angle, self.settings)

    def zero_correction(self, accumulator: MeanThrustAccumulator) -> None:
        return None

    def buffers(self) -> tuple[SampleBuffer, ...]:
        return () if self.markers is None else (self.markers.frames,)
