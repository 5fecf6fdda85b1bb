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
        self._history = np.empty(0)   # the last window − 1 grid values of the grid
        self._slots = np.arange(window)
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
        self.add_batch(np.array([time], dtype=float), np.array([value], dtype=float))

    def add_batch(self, times: np.ndarray, values: np.ndarray) -> None:
        """Feed input samples: times (k,) s, values (k,); a time not above every earlier one
        is ignored. Any split of a stream into batches gives the same output, bit for bit.
        """
        times = np.asarray(times, dtype=float)
        values = np.asarray(values, dtype=float)
        last = -np.inf if self._last_time is None else self._last_time
        # fmax: a NaN time (ignored) must not hide the later ones.
        before = np.fmax.accumulate(np.concatenate(([last], times)))[:-1]
        keep = times > before
        times, values = times[keep], values[keep]
        if not times.size:
            return
        previous = np.concatenate(([last], times[:-1]))
        # A segment starts at the first sample after a (re)start and after every gap
        # (the first sample ever: an infinite interval).
        starts = np.flatnonzero(times - previous > self.max_gap).tolist()
        bounds = [0, *starts, times.size]
        for first, stop in zip(bounds[:-1], bounds[1:], strict=True):
            if stop > first:
                self._segment(times[first:stop], values[first:stop],
                              restart=first in starts)
                self._last_time = float(times[stop - 1])
                self._last_value = float(values[stop - 1])

    def _segment(self, times: np.ndarray, values: np.ndarray, restart: bool) -> None:
        """Samples (k,) within max_gap of each other onto the grid, and the fits they
        complete; ``restart``: the first one starts a new grid at its own time."""
        dt = self.sample_period
        if restart:
            if self._last_time is not None:
                self.restarts += 1
            self._anchor, self._next, self._filled = float(times[0]), 0, 0
            self._history = np.empty(0)
            grid_values = [values[:1]]
            last_times, last_values = times[:-1], values[:-1]
            times, values = times[1:], values[1:]
            self._next = 1
        else:
            grid_values = []
            last_times = np.concatenate(([float(self._last_time or 0.0)], times[:-1]))
            last_values = np.concatenate(([self._last_value], values[:-1]))
        if times.size:
            # Between consecutive samples, the grid points up to the later one (within
            # 1e-6 of a period: rounding, not future), interpolated linearly: the same
            # float operations, point by point, as a sample-by-sample loop.
            slope = (values - last_values) / (times - last_times)
            limit = times + 1e-6 * dt
            anchor = self._anchor
            # The last grid index at or before each limit: the quotient, corrected where
            # its rounding put it one off (the loops end at once but for that).
            last_index = np.floor((limit - anchor) / dt).astype(np.int64)
            while (up := anchor + (last_index + 1) * dt <= limit).any():
                last_index += up
            while (down := anchor + last_index * dt > limit).any():
                last_index -= down
            last_index = np.maximum.accumulate(last_index)
            indices = np.arange(self._next, max(self._next, int(last_index[-1]) + 1))
            interval = np.searchsorted(last_index, indices, side='left')
            grid = anchor + indices * dt
            grid_values.append(last_values[interval]
                               + slope[interval] * (grid - last_times[interval]))
            self._next += indices.size
        self._emit(np.concatenate(grid_values) if grid_values else np.empty(0))

    def _emit(self, new: np.ndarray) -> None:
        """Fit the windows that end at the new grid values (m,) and append their centres."""
        n = self.window
        if not new.size:
            return
        values = np.concatenate((self._history, new))
        first = self._filled      # grid index of values[len(history)]
        self._filled += new.size
        self._history = values[-(n - 1):] if n > 1 else np.empty(0)
        offset = first - (values.size - new.size)   # grid index of values[0]
        # Grid index i completes a window when i >= n - 1: windows end at values[n-1:].
        ends = np.arange(max(first, n - 1), self._filled)
        if not ends.size:
            return
        # The sample-by-sample filter kept a ring (grid index i at i % n) and multiplied it
        # by the coefficients rolled by (i + 1) % n: the same vectors, so the same sums.
        # Ring slot r of the window ending at i holds grid index i - n + 1 + (r - i - 1) % n.
        shift = (ends + 1) % n
        rings = values[(ends - offset - (n - 1))[:, None]
                       + (self._slots[None, :] - shift[:, None]) % n]
        fits = np.matmul(self._rolled[shift], rings[:, :, None])[:, :, 0]
        centres = self._anchor + (ends - (n - 1) // 2) * self.sample_period
        self.output.extend(centres, fits[:, 0], fits[:, 1])
