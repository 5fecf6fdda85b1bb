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

    @property
    def waiting(self) -> int:
        """Marker frames waiting for the encoder to reach their stamp."""
        return len(self._comparisons)

    def add_marker_angle(self, stamp: float, pendulum_angle: float) -> None:
        """Queue the markers' γ (rad) of a frame at ``stamp`` (s) for comparison."""
        self._comparisons.append((stamp, pendulum_angle))

    def compare(self, encoder: SampleBuffer, data_time: float) -> None:
        """Pair marker γ with the encoder's γ at the same stamp, once the encoder is there.

        Args:
            encoder: the encoder's γ samples.
            data_time: s, the newest stamp of any fast stream.
        """
        if not self._comparisons:
            return
        times = encoder.times
        while self._comparisons and self._comparisons[0][0] <= encoder.last_time:
            stamp, marker_angle = self._comparisons.popleft()
            right = bisect.bisect_left(times, stamp)
            if right < len(times) and times[right] == stamp:
                encoder_angle = encoder.columns[0][right]
            elif 0 < right < len(times) and times[right] - times[right - 1] <= \
                    self.settings.encoder_max_gap:
                t0, t1 = times[right - 1], times[right]
                g0, g1 = encoder.columns[0][right - 1], encoder.columns[0][right]
                encoder_angle = g0 + (g1 - g0) * (stamp - t0) / (t1 - t0)
            else:
                continue
            self._disagreements.append(marker_angle - encoder_angle)
        # A frame the encoder will not reach in time (it stopped) is not compared.
        horizon = data_time - self.settings.staleness_timeout
        while self._comparisons and self._comparisons[0][0] < horizon:
            self._comparisons.popleft()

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
        differences = np.array(self._disagreements)
        rms = float(np.sqrt(np.mean(differences ** 2))) if differences.size else math.nan
        bias = float(np.mean(differences)) if differences.size else math.nan
        return rms, bias, int(differences.size)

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
