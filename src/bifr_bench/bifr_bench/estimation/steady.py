"""The steady-state rule: has the bench settled?

A cycle is steady when it and the K − 1 complete cycles right before it (consecutive
indices) agree: the spread (max − min) of their per-cycle mean pendulum angle is at most
``angle_tolerance`` (oscillatory test) and the spread of their frequencies, relative to
their mean, is at most ``frequency_tolerance`` (both tests; the fixed test is steady once
the frequency is). An incomplete or missing cycle breaks the run: after a glitch the rule
needs K clean cycles again before it vouches for the bench.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass


@dataclass(frozen=True)
class SteadyVerdict:
    """The rule's answer for one cycle.

    Attributes:
        steady: the last K cycles agree.
        window_frequency: Hz: mean frequency of the cycles in the window.
        window_pendulum_angle: rad: mean of their per-cycle mean γ (NaN if not used).
        window_cycles: cycles in the window (< K while it fills).
    """

    steady: bool
    window_frequency: float
    window_pendulum_angle: float
    window_cycles: int


class SteadyStateDetector:
    """Sliding window of the last K consecutive complete cycles.

    Args:
        cycles: K, >= 2.
        angle_tolerance: rad; None: the angle is not part of the rule (fixed test).
        frequency_tolerance: relative.
    """

    def __init__(self, cycles: int, angle_tolerance: float | None,
                 frequency_tolerance: float):
        if cycles < 2:
            raise ValueError(f'cycles must be >= 2, got {cycles!r}')
        self.cycles = int(cycles)
        self.angle_tolerance = angle_tolerance
        self.frequency_tolerance = float(frequency_tolerance)
        self._window: deque[tuple[int, float, float]] = deque(maxlen=self.cycles)

    def reset(self) -> None:
        """Break the run (an incomplete cycle, a gap)."""
        self._window.clear()

    def update(self, index: int, frequency: float, pendulum_angle: float) -> SteadyVerdict:
        """Add one complete cycle and judge it.

        Args:
            index: the cycle's index; a jump from the previous one breaks the run.
            frequency: Hz, 1/τ of the cycle.
            pendulum_angle: rad, the cycle's mean γ (ignored without an angle tolerance).
        """
        if self._window and index != self._window[-1][0] + 1:
            self._window.clear()
        uses_angle = self.angle_tolerance is not None
        if not math.isfinite(frequency) or (uses_angle and not math.isfinite(pendulum_angle)):
            self._window.clear()
            return SteadyVerdict(False, math.nan, math.nan, 0)
        self._window.append((index, frequency, pendulum_angle))
        frequencies = [f for _, f, _ in self._window]
        mean_frequency = sum(frequencies) / len(frequencies)
        steady = (len(self._window) == self.cycles
                  and (max(frequencies) - min(frequencies))
                  <= self.frequency_tolerance * mean_frequency)
        mean_angle = math.nan
        if self.angle_tolerance is not None:
            angles = [a for _, _, a in self._window]
            mean_angle = sum(angles) / len(angles)
            steady = steady and max(angles) - min(angles) <= self.angle_tolerance
        return SteadyVerdict(steady, mean_frequency, mean_angle, len(self._window))
