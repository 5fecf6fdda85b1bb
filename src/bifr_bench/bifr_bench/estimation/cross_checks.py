"""Cross-checks between independent sensors: they never change a number, they warn.

- Pendulum angle: γ from markers 1, 2, 5, 6 against the encoder's γ at the same stamp
  (linear interpolation between encoder samples no farther apart than its ``max_gap``).
- Flapping frequency: the mean frequency of the last cycles against the stroboscope's.
"""

from __future__ import annotations

import bisect
import math
from collections import deque

import numpy as np

from bifr_bench.estimation.settings import EstimatorSettings
from bifr_bench.estimation.signals import SampleBuffer


class CrossChecks:
    """Marker-vs-encoder γ and cycle-vs-stroboscope f.

    Args:
        settings: the estimator's settings (windows and tolerances).
    """

    def __init__(self, settings: EstimatorSettings):
        self.settings = settings
        self._comparisons: deque[tuple[float, float]] = deque(maxlen=10_000)
        self._disagreements: deque[float] = deque(maxlen=settings.disagreement_window)
        self._cycle_frequencies: deque[float] = deque(maxlen=settings.steady_cycles)
        self.frequency_disagreement = math.nan
        self._statistics: tuple[float, float, int] | None = None

    @property
    def waiting(self) -> int:
        """Marker frames waiting for the encoder to reach their stamp."""
        return len(self._comparisons)

    def add_marker_angles(self, encoder: SampleBuffer, stamps: np.ndarray,
                          pendulum_angle: np.ndarray, data_time: float) -> None:
        """Queue the markers' γ (rad, (m,)) of frames at ``stamps`` (s, (m,), increasing)
        for comparison, and compare those the encoder has already passed.

        Args:
            encoder: the encoder's γ samples.
            stamps, pendulum_angle: the frames, newer than every frame queued before.
            data_time: s, the newest stamp of any fast stream after the last frame.
        """
        if not self._comparisons:
            # Frames the encoder has passed are compared at once (one by one, each would be
            # compared as it came), before a long batch could push them out of the queue.
            passed = int(np.searchsorted(stamps, encoder.last_time, side='right'))
            for stamp, angle in zip(stamps[:passed].tolist(), pendulum_angle[:passed].tolist(),
                                    strict=True):
                self._compare(encoder, stamp, angle)
            stamps, pendulum_angle = stamps[passed:], pendulum_angle[passed:]
        self._comparisons.extend(zip(stamps.tolist(), pendulum_angle.tolist(), strict=True))
        self.encoder_advanced(encoder, np.array([encoder.last_time]), np.array([data_time]))

    def encoder_advanced(self, encoder: SampleBuffer, times: np.ndarray,
                         data_times: np.ndarray) -> None:
        """Pair marker γ with the encoder's γ at the same stamp, as the encoder reaches
        them; the frames it will not reach in time (it stopped) are not compared.

        The encoder's samples arrived in a batch: after its sample i (stamp ``times[i]``,
        the newest stamp of any fast stream then ``data_times[i]``), a queued frame is
        compared once the encoder has reached it and forgotten once it is older than
        ``data_times[i] - staleness_timeout`` — computed for the batch at once, as sample
        by sample (every frame the encoder reached interpolated in the complete buffer,
        which around it holds what it held then).

        Args:
            encoder: the encoder's γ samples, ``times`` included.
            times: s, shape (k,), increasing.
            data_times: s, shape (k,), non-decreasing.
        """
        if not self._comparisons:
            return
        queued = np.array([stamp for stamp, _ in self._comparisons])
        reached = np.searchsorted(queued, times, side='right')
        expired = np.searchsorted(queued, data_times - self.settings.staleness_timeout,
                                  side='left')
        # Frames [0, gone[i]) have left the queue after sample i; frame j left at the
        # first sample whose gone exceeds j, compared if the encoder had reached it.
        gone = np.maximum.accumulate(np.maximum(reached, expired))
        leaving = int(gone[-1])
        if not leaving:
            return
        at = np.searchsorted(gone, np.arange(leaving), side='right')
        compared = reached[at] > np.arange(leaving)
        for was_compared in compared.tolist():
            stamp, marker_angle = self._comparisons.popleft()
            if was_compared:
                self._compare(encoder, stamp, marker_angle)

    def _compare(self, encoder: SampleBuffer, stamp: float, marker_angle: float) -> None:
        """Marker γ − the encoder's γ at ``stamp`` (interpolated between encoder samples no
        farther apart than its max_gap), into the disagreements."""
        times = encoder.times
        right = bisect.bisect_left(times, stamp)
        if right < len(times) and times[right] == stamp:
            encoder_angle = encoder.columns[0][right]
        elif 0 < right < len(times) and times[right] - times[right - 1] <= \
                self.settings.encoder_max_gap:
            t0, t1 = times[right - 1], times[right]
            g0, g1 = encoder.columns[0][right - 1], encoder.columns[0][right]
            encoder_angle = g0 + (g1 - g0) * (stamp - t0) / (t1 - t0)
        else:
            return
        self._disagreements.append(marker_angle - encoder_angle)
        self._statistics = None

    def add_cycle(self, frequency: float, stroboscope: float) -> None:
        """A closed cycle's 1/τ (Hz) and the stroboscope's reading at its end (Hz, NaN)."""
        self._cycle_frequencies.append(frequency)
        if math.isfinite(stroboscope):
            cycle_frequency = sum(self._cycle_frequencies) / len(self._cycle_frequencies)
            self.frequency_disagreement = (cycle_frequency - stroboscope) / stroboscope

    @property
    def cycle_frequency(self) -> float:
        """Hz: mean frequency of the last cycles (NaN before the first)."""
        return (sum(self._cycle_frequencies) / len(self._cycle_frequencies)
                if self._cycle_frequencies else math.nan)

    def angle_disagreement(self) -> tuple[float, float, int]:
        """(RMS, mean, count) of marker γ − encoder γ over the last frames, rad."""
        # Asked at every poll: computed again only after new comparisons.
        if self._statistics is None:
            differences = np.array(self._disagreements)
            rms = float(np.sqrt(np.mean(differences ** 2))) if differences.size else math.nan
            bias = float(np.mean(differences)) if differences.size else math.nan
            self._statistics = (rms, bias, int(differences.size))
        return self._statistics

    def warnings(self) -> list[str]:
        """The disagreements beyond their tolerances, one line each."""
        s = self.settings
        warnings = []
        rms = self.angle_disagreement()[0]
        if rms > s.angle_disagreement_tolerance:
            warnings.append(f'pendulum angle: markers and encoder disagree by {rms:.4f} rad RMS')
        if abs(self.frequency_disagreement) > s.frequency_disagreement_tolerance:
            warnings.append('flapping frequency: cycles and stroboscope disagree by '
                            f'{100 * self.frequency_disagreement:+.2f} %')
        return warnings
