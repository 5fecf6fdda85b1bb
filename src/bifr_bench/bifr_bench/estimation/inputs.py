"""The estimator's inputs: every stream's samples, one by one or in batches, routed to its
parts (see :mod:`bifr_bench.estimation.estimator`).

Each ``add_*_batch`` applies the rules of its stream to a batch at once, vectorized, with
the numbers — every output and every counter — of feeding the batch's samples one by one
in order; the one-sample ``add_*`` is the batch of one. So any split of a stream into
batches gives the same results, bit for bit: the live node feeds what arrived since its
last poll, the offline path what was recorded between two polls.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Sequence

import numpy as np

from bifr_bench.estimation.closing import CycleCloser
from bifr_bench.estimation.cross_checks import CrossChecks
from bifr_bench.estimation.cycles import CycleSegmenter, PeriodGate
from bifr_bench.estimation.diagnostics import DropReason
from bifr_bench.estimation.differentiator import SavitzkyGolayDifferentiator
from bifr_bench.estimation.intake import StreamIntake, columns, marker_frame, one
from bifr_bench.estimation.settings import EstimatorSettings
from bifr_bench.estimation.setups import FixedSetup, LoadCellTare, PendulumSetup, Setup
from bifr_bench.estimation.signals import SampleBuffer


class EstimatorInputs(ABC):
    """The parts of an estimator and the samples fed to them (the base of ``Estimator``,
    which closes the cycles: ``_advance``).

    Args:
        settings: validated settings (bench constants, methods, robustness limits).

    Raises:
        TypeError: ``settings`` is not an ``EstimatorSettings``.
    """

    def __init__(self, settings: EstimatorSettings):
        if not isinstance(settings, EstimatorSettings):
            raise TypeError(f'settings must be EstimatorSettings, got {type(settings).__name__}')
        self.settings = s = settings
        self._intake = StreamIntake(s)
        self._encoder = SampleBuffer()
        self._differentiator = SavitzkyGolayDifferentiator(
            s.encoder_sample_period, s.differentiator_window, s.differentiator_order,
            s.encoder_max_gap)
        self._flapping = SampleBuffer()
        self._stroboscope = SampleBuffer()
        self._tare = LoadCellTare(s)
        self._setup: Setup = (PendulumSetup(s, self._encoder, self._differentiator)
                              if s.setup == 'oscillatory' else FixedSetup(s, self._tare))
        self._segmenter = CycleSegmenter(s.marker_max_gap, s.hysteresis_fraction,
                                         s.min_hysteresis)
        self._gate = PeriodGate(s.min_frequency, s.max_frequency, s.max_period_deviation)
        self._checks = CrossChecks(s)
        self._closer = CycleCloser(s, self._setup, self._flapping, self._stroboscope,
                                   self._checks)
        self._finishing = False

    # ------------------------------------------------------------------ inputs

    @abstractmethod
    def _advance(self) -> None:
        """Close the cycles that became ready (``Estimator``)."""

    def add_encoder(self, stamp: float, pendulum_angle: float) -> bool:
        """Feed one encoder sample: ``add_encoder_batch`` of one (stamp s, γ rad)."""
        sample = self._intake.floats('encoder', stamp, pendulum_angle)
        return sample is not None and bool(self.add_encoder_batch(*one(sample))[0])

    def add_encoder_batch(self, stamps: np.ndarray, pendulum_angle: np.ndarray) -> np.ndarray:
        """Feed encoder samples in order, with the numbers of feeding them one by one.

        Args:
            stamps: s, capture times, shape (n,).
            pendulum_angle: γ, rad, shape (n,).

        Returns:
            Per sample (n,), whether it was accepted (else it was counted as dropped).
        """
        stamps, pendulum_angle = columns(stamps, pendulum_angle)
        data_time = self._intake.data_time
        accepted = self._intake.screen_batch('encoder', stamps, np.isfinite(pendulum_angle))
        if accepted.any():
            times, angle = stamps[accepted], pendulum_angle[accepted]
            self._encoder.extend(times, angle)
            self._differentiator.add_batch(times, angle)
            self._checks.encoder_advanced(self._encoder, times, np.maximum(data_time, times))
            self._advance()
        return accepted

    def add_load_cell(self, stamp: float, force: float) -> bool:
        """Feed one load-cell sample: ``add_load_cell_batch`` of one (stamp s, force N)."""
        sample = self._intake.floats('load_cell', stamp, force)
        return sample is not None and bool(self.add_load_cell_batch(*one(sample))[0])

    def add_load_cell_batch(self, stamps: np.ndarray, force: np.ndarray) -> np.ndarray:
        """Feed load-cell samples in order, with the numbers of feeding them one by one.

        Args:
            stamps: s, capture times, shape (n,).
            force: N, along the cell's axis, > 0 in the thrust direction (raw: the
                estimator subtracts ``load_cell_offset`` and the tare), shape (n,).

        Returns:
            Per sample (n,), whether it was accepted.
        """
        stamps, force = columns(stamps, force)
        accepted = self._intake.screen_batch('load_cell', stamps, np.isfinite(force))
        times, force = stamps[accepted], force[accepted]
        # The tare may complete inside the batch, before cycles close at its end: those the
        # batch closes end after the reading that completes it (they wait for the cell to
        # pass their end), or start in its window and have no zero either way.
        self._tare.add_readings(times, force)
        if times.size and self._setup.add_load_cell(times, force):
            self._advance()
        return accepted

    def add_load_cell_zero(self, stamp: float, residual: float, uncertainty: float) -> bool:
        """Feed a zero of the load cell read with the motor off (a tare, or the check after
        the run; bifr_msgs/LoadCellZero).

        A zero after the cycles of the current mean completes the tare protocol: the mean
        is corrected linearly for the drift between the zero before and this one, and the
        corrected estimate is queued at once.

        Args:
            stamp: s, middle of the window of readings at rest.
            residual: N, mean of the readings as published after this zero (0 after a
                tare; the drift since the tare for a check).
            uncertainty: N, standard uncertainty of that mean.

        Returns:
            Whether the zero was accepted (finite numbers, u >= 0, stamps in order).
        """
        try:
            stamp, residual, uncertainty = float(stamp), float(residual), float(uncertainty)
        except (TypeError, ValueError):
            return False
        if not self._tare.add_zero(stamp, residual, uncertainty):
            return False
        self._closer.on_zero(stamp)
        return True

    def add_markers(self, stamp: float, ids: Sequence[int] | np.ndarray | None,
                    positions: np.ndarray, visible: Sequence[bool] | np.ndarray) -> bool:
        """Feed one motion-capture frame: ordered by id, ``add_markers_batch`` of one.

        Args:
            stamp: s, capture time.
            ids: marker ids, shape (k,) (None: 1..6 in order). Missing ids count as
                occluded; unknown or repeated ids make the frame malformed.
            positions: m, tracker frame, shape (k, 3).
            visible: shape (k,); an invisible marker's position is ignored.

        Returns:
            Whether the frame was accepted (its derived γ and φ may still be dropped).
        """
        frame = marker_frame(ids, positions, visible)
        sample = self._intake.floats('markers', stamp, 0.0) if frame is not None else None
        if frame is None or sample is None:
            # Counted once, as malformed (floats has counted an unreadable stamp).
            if frame is None:
                return bool(self.add_markers_batch(
                    np.full(1, np.nan), np.full((1, 6, 3), np.nan), np.zeros((1, 6), bool),
                    malformed=np.ones(1, dtype=bool))[0])
            return False
        return bool(self.add_markers_batch(np.array([sample[0]]), frame[0][None],
                                           frame[1][None])[0])

    def add_markers_batch(self, stamps: np.ndarray, positions: np.ndarray,
                          visible: np.ndarray, malformed: np.ndarray | None = None
                          ) -> np.ndarray:
        """Feed motion-capture frames in order, with the numbers of feeding them one by one.

        Args:
            stamps: s, capture times, shape (n,).
            positions: m, tracker frame, ordered by id 1..6, shape (n, 6, 3).
            visible: shape (n, 6); an invisible marker's position is ignored.
            malformed: per frame (n,), frames that came malformed (dropped and counted as
                such; None: none).

        Returns:
            Per frame (n,), whether it was accepted (its derived γ and φ may still be
            dropped).
        """
        stamps, = columns(stamps)
        positions, visible = np.asarray(positions, dtype=float), np.asarray(visible, dtype=bool)
        if positions.shape != (stamps.size, 6, 3) or visible.shape != (stamps.size, 6):
            raise ValueError(f'markers: positions (n, 6, 3) and visible (n, 6) for n = '
                             f'{stamps.size} stamps, got {positions.shape}, {visible.shape}')
        data_time = self._intake.data_time
        frames = self._intake.markers(stamps, positions, visible, malformed)
        if frames.pendulum.any():
            times = frames.stamp[frames.pendulum]
            self._checks.add_marker_angles(self._encoder, times,
                                           frames.pendulum_angle[frames.pendulum],
                                           max(data_time, float(times[-1])))
            self._setup.add_markers(times, frames.positions[frames.pendulum])
        if frames.flapping.any():
            times, angles = frames.stamp[frames.flapping], frames.flapping_angle[frames.flapping]
            self._flapping.extend(times, angles)
            for time, angle in zip(times.tolist(), angles.tolist(), strict=True):
                maximum = self._segmenter.add(time, angle)
                if maximum is not None:
                    self._gate.add(maximum, self._segmenter.epoch)
        if frames.stamp.size:
            self._advance()
        return frames.accepted

    def add_stroboscope(self, stamp: float, frequency: float) -> bool:
        """Feed one stroboscope reading: ``add_stroboscope_batch`` of one (s, f Hz)."""
        sample = self._intake.floats('stroboscope', stamp, frequency)
        return sample is not None and bool(self.add_stroboscope_batch(*one(sample))[0])

    def add_stroboscope_batch(self, stamps: np.ndarray, frequency: np.ndarray) -> np.ndarray:
        """Feed stroboscope readings in order, as one by one.

        Args:
            stamps: s, times of the readings, shape (n,).
            frequency: f, Hz (> 0), shape (n,).

        Returns:
            Per reading (n,), whether it was accepted.
        """
        stamps, frequency = columns(stamps, frequency)
        valid = np.isfinite(frequency)
        out_of_range = valid & (frequency <= 0) & np.isfinite(stamps)
        accepted = self._intake.screen_batch(
            'stroboscope', stamps, valid,
            (DropReason.OUT_OF_RANGE, out_of_range) if out_of_range.any() else None)
        self._stroboscope.extend(stamps[accepted], frequency[accepted])
        return accepted

    # ----------------------------------------------------------------- outputs
