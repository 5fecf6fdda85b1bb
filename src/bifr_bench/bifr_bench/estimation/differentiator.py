"""Online Savitzky–Golay differentiator: γ̇ from the encoder's γ, for Δv = l·γ̇.

The encoder's samples are first put on a uniform grid (period ``sample_period``) by linear
interpolation between consecutive accepted samples — this absorbs stamp jitter and a
missing sample or two (a dropped NaN) — then a Savitzky–Golay window of ``window`` grid
samples is fitted with a polynomial of degree ``order``, and the fit's value and slope at
the window's centre are emitted, stamped at the centre. The output is thus delayed by
``latency`` = (window − 1)/2 · sample_period, and that delay is already compensated in the
stamps: the estimate for time t is available at t + latency. A gap longer than ``max_gap``
restarts the filter (no interpolation across it); the first (window − 1) grid samples after a
(re)start produce no output.
"""

from __future__ import annotations

import numpy as np
from scipy.signal import savgol_coeffs

from bifr_bench.estimation.signals import SampleBuffer


class SavitzkyGolayDifferentiator:
    """Smoothed value and first derivative of a stream, on a uniform grid, online.

    Args:
        sample_period: s: grid period.
        window: samples in the window, odd, > order + 1.
        order: polynomial degree (3: cubic).
        max_gap: s: longest interval between input samples that is interpolated.

    Attributes:
        output: the emitted samples: times (s, window centres) and channels
            [smoothed value, derivative (unit/s)].
        restarts: number of restarts after a gap.
    """

    def __init__(self, sample_period: float, window: int = 31, order: int = 3,
                 max_gap: float = 0.005):
        if not sample_period > 0:
            raise ValueError(f'sample_period must be > 0 s, got {sample_period!r}')
        if window % 2 != 1 or window < order + 2:
            raise ValueError(f'window must be odd and >= order + 2, got {window!r}')
        if not max_gap >= sample_period:
            raise ValueError(f'max_gap must be >= sample_period, got {max_gap!r}')
        self.sample_period = float(sample_period)
        self.window = int(window)
        self.order = int(order)
        self.max_gap = float(max_gap)
        smooth = savgol_coeffs(window, order, deriv=0, use='dot')
        rate = savgol_coeffs(window, order, deriv=1, delta=sample_period, use='dot')
        self.derivative_coefficients: np.ndarray = rate
        # The ring buffer's oldest sample sits at index p; coefficient k (oldest first)
        # must multiply ring[(p + k) % N]: one pre-rolled (2, N) matrix per p.
        self._rolled = np.stack([np.stack([np.roll(smooth, p), np.roll(rate, p)])
                                 for p in range(window)])
        self._ring = np.zeros(window)
        self.output = SampleBuffer(channels=2, queued=True)
        self.restarts = 0
        self._anchor = 0.0
        self._next = 0
        self._filled = 0
        self._last_time: float | None = None
        self._last_value = 0.0

    @property
    def latency(self) -> float:
        """s: group delay of the estimate, (window − 1)/2 · sample_period (compensated)."""
        return 0.5 * (self.window - 1) * self.sample_period

    @property
    def noise_gain(self) -> float:
        """1/s: standard deviation of the derivative per unit of white input noise, ‖h‖₂."""
        return float(np.linalg.norm(self.derivative_coefficients))

    def derivative_gain(self, frequency: np.ndarray) -> np.ndarray:
        """|H(f)| / (2πf): amplitude of the estimated derivative relative to the true one.

        Args:
            frequency: Hz, shape (...); 0 < f < 1/(2·sample_period).

        Returns:
            Relative gain, shape (...): 1 below the pass band, falling above it.
        """
        frequency = np.asarray(frequency, dtype=float)
        offsets = np.arange(self.window) - (self.window - 1) // 2
        omega = 2 * np.pi * frequency[..., None]
        response = np.sum(self.derivative_coefficients
                          * np.exp(1j * omega * offsets * self.sample_period), axis=-1)
        return np.asarray(np.abs(response) / (2 * np.pi * frequency))

    def reset(self) -> None:
        """Forget the input history (the next sample starts a new grid)."""
        self._last_time = None
        self._filled = 0

    def add(self, time: float, value: float) -> None:
        """Feed one input sample; ``time`` must exceed the previous one's (else ignored)."""
        last = self._last_time
        if last is None or time - last > self.max_gap:
            if last is not None:
                self.restarts += 1
            self._anchor, self._next, self._filled = time, 0, 0
            self._push(value)
        elif time > last:
            dt = self.sample_period
            slope = (value - self._last_value) / (time - last)
            # A grid point within 1e-6 of a period after ``time`` is rounding, not future.
            limit = time + 1e-6 * dt
            grid = self._anchor + self._next * dt
            while grid <= limit:
                self._push(self._last_value + slope * (grid - last))
                grid = self._anchor + self._next * dt
        else:
            return
        self._last_time = time
        self._last_value = value

    def _push(self, value: float) -> None:
        n = self.window
        position = self._filled % n
        self._ring[position] = value
        self._filled += 1
        self._next += 1
        if self._filled >= n:
            smoothed, rate = self._rolled[self._filled % n] @ self._ring
            centre = self._anchor + (self._next - 1 - (n - 1) // 2) * self.sample_period
            self.output.append(centre, float(smoothed), float(rate))
