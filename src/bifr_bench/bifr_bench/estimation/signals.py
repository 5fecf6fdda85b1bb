"""Time series storage and the two operations cycles need: interval means and resampling.

Samples arrive in batches (stamp order is enforced upstream), so a buffer keeps plain
Python lists — appending, even a whole batch, is cheap — and hands out numpy arrays for
windows.
"""

from __future__ import annotations

import bisect

import numpy as np


class SampleBuffer:
    """Stamped samples of one or more channels, in increasing stamp order.

    Args:
        channels: number of values per sample.
        queued: the buffer also queues its samples for a consumer (``take_new``), and
            ``trim`` keeps the samples not yet taken.
    """

    def __init__(self, channels: int = 1, *, queued: bool = False):
        if channels < 1:
            raise ValueError(f'channels must be >= 1, got {channels!r}')
        self.times: list[float] = []
        self.columns: list[list[float]] = [[] for _ in range(channels)]
        self.queued = queued
        self._cursor = 0

    def __len__(self) -> int:
        return len(self.times)

    @property
    def last_time(self) -> float:
        """Stamp of the newest sample, s (−inf when empty)."""
        return self.times[-1] if self.times else -np.inf

    def append(self, time: float, *values: float) -> None:
        """Append one sample; the caller guarantees ``time`` > ``last_time``."""
        self.times.append(time)
        for column, value in zip(self.columns, values, strict=True):
            column.append(value)

    def extend(self, times: np.ndarray, *values: np.ndarray) -> None:
        """Append samples: times (k,) increasing past ``last_time``, one (k,) array per
        channel (stored as Python floats, the numbers ``append`` stores)."""
        self.times.extend(np.asarray(times, dtype=float).tolist())
        for column, channel in zip(self.columns, values, strict=True):
            column.extend(np.asarray(channel, dtype=float).tolist())

    def extend_rows(self, times: np.ndarray, rows: np.ndarray) -> None:
        """Append samples: times (k,) increasing past ``last_time``, values (k, channels)."""
        self.times.extend(np.asarray(times, dtype=float).tolist())
        for column, channel in zip(self.columns, np.asarray(rows, dtype=float).T.tolist(),
                                   strict=True):
            column.extend(channel)

    def window(self, start: float, end: float) -> tuple[np.ndarray, list[np.ndarray]]:
        """Samples with stamps in [start, end] plus one neighbour on each side.

        The neighbours let an interpolation reach ``start`` and ``end``.

        Returns:
            (times (k,), [values (k,) per channel]).
        """
        first = max(bisect.bisect_left(self.times, start) - 1, 0)
        last = min(bisect.bisect_right(self.times, end) + 1, len(self.times))
        times = np.array(self.times[first:last])
        return times, [np.array(column[first:last]) for column in self.columns]

    def take_new(self) -> tuple[np.ndarray, list[np.ndarray]]:
        """The samples appended since the previous call (a queued buffer only)."""
        if not self.queued:
            raise RuntimeError('take_new needs a buffer created with queued=True')
        start, self._cursor = self._cursor, len(self.times)
        return (np.array(self.times[start:]),
                [np.array(column[start:]) for column in self.columns])

    def trim(self, before: float) -> None:
        """Forget samples older than ``before``, keeping one as a neighbour.

        In a queued buffer, samples not yet taken by ``take_new`` are kept.
        """
        drop = max(bisect.bisect_left(self.times, before) - 1, 0)
        if self.queued:
            drop = min(drop, self._cursor)
        # Deleting a list prefix is O(n): do it in chunks, not per sample.
        if drop >= 256 or (drop and drop * 2 >= len(self.times)):
            del self.times[:drop]
            for column in self.columns:
                del column[:drop]
            self._cursor = max(self._cursor - drop, 0)

    def clear(self) -> None:
        """Forget every sample."""
        self.times.clear()
        for column in self.columns:
            column.clear()
        self._cursor = 0


def covered(times: np.ndarray, start: float, end: float, max_gap: float) -> bool:
    """Whether samples at ``times`` span [start, end] with no interval longer than max_gap.

    Args:
        times: s, increasing, shape (k,).
        start, end: s, the interval.
        max_gap: s.
    """
    if times.size < 2 or times[0] > start or times[-1] < end:
        return False
    inside = times[(times > start) & (times < end)]
    edges = np.concatenate(([times[times <= start][-1]], inside, [times[times >= end][0]]))
    return bool(np.all(np.diff(edges) <= max_gap))


def interval_mean(times: np.ndarray, values: np.ndarray, start: float, end: float,
                  max_gap: float) -> float:
    """Time average of a sampled signal over [start, end], linear between samples.

    Args:
        times: s, increasing, shape (k,).
        values: the signal, shape (k,).
        start, end: s, with end > start.
        max_gap: s: longest interval between samples that may be bridged.

    Returns:
        ∫ x dt / (end − start), or NaN when the samples do not cover the interval.
    """
    if not covered(times, start, end, max_gap):
        return float('nan')
    inside = (times > start) & (times < end)
    t = np.concatenate(([start], times[inside], [end]))
    x = np.concatenate(([np.interp(start, times, values)], values[inside],
                        [np.interp(end, times, values)]))
    return float(np.sum(0.5 * (x[1:] + x[:-1]) * np.diff(t)) / (end - start))


def resample(times: np.ndarray, values: np.ndarray, query: np.ndarray,
             max_gap: float) -> np.ndarray:
    """Linear interpolation at ``query``; NaN where the bracketing samples are too far apart.

    Args:
        times: s, increasing, shape (k,).
        values: shape (k,).
        query: s, shape (q,).
        max_gap: s: longest bracketing interval that may be interpolated.

    Returns:
        Values at ``query``, shape (q,).
    """
    query = np.asarray(query, dtype=float)
    if times.size == 0:
        return np.full(query.shape, np.nan)
    result = np.interp(query, times, values)
    right = np.searchsorted(times, query, side='left')
    exact = (right < times.size) & (times[np.minimum(right, times.size - 1)] == query)
    left = right - 1
    inside = (left >= 0) & (right < times.size)
    span = np.where(inside, times[np.minimum(right, times.size - 1)] - times[np.maximum(left, 0)],
                    np.inf)
    result[~(exact | (inside & (span <= max_gap)))] = np.nan
    return np.asarray(result)
