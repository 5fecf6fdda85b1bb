"""Sampling the virtual bench's ground truth at a sensor's own rate."""

from __future__ import annotations

import numpy as np


class TruthSampler:
    """Turns consecutive ground-truth batches into samples on a sensor's own clock.

    The sensor samples at t₀ + k/rate (k = 0, 1, ...), t₀ being the first ground-truth
    sample it sees; values between ground-truth samples are interpolated linearly (exact at
    the ground-truth sample times, so equal rates reproduce the truth unchanged).

    Args:
        rate: sensor sampling rate, Hz (> 0).
    """

    def __init__(self, rate: float):
        if not rate > 0:
            raise ValueError(f'sampling rate must be > 0 Hz, got {rate!r}')
        self.rate = float(rate)
        self._start: float | None = None
        self._next_index = 0
        self._last_time: float | None = None
        self._last_values: np.ndarray | None = None

    def sample(self, times: np.ndarray, values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Return the sensor samples that fall within the truth seen so far.

        Args:
            times: ground-truth sample times of one batch, s, increasing, shape (n,).
            values: the quantities at those times, shape (n, q).

        Returns:
            (sample_times (k,), sample_values (k, q)).
        """
        times = np.asarray(times, dtype=float)
        values = np.asarray(values, dtype=float).reshape(len(times), -1)
        if self._start is None:
            self._start = float(times[0])
        if self._last_time is not None and self._last_values is not None \
                and times[0] > self._last_time:
            times = np.concatenate(([self._last_time], times))
            values = np.vstack((self._last_values, values))
        last_index = int(np.floor((times[-1] - self._start) * self.rate + 1e-9))
        indices = np.arange(self._next_index, last_index + 1)
        sample_times = self._start + indices / self.rate
        if len(times) == 1:
            sampled = np.repeat(values, len(indices), axis=0)
        else:
            sampled = np.column_stack([np.interp(sample_times, times, column)
                                       for column in values.T])
        self._next_index = last_index + 1
        self._last_time = float(times[-1])
        self._last_values = values[-1:]
        return sample_times, sampled.reshape(len(indices), values.shape[1])
