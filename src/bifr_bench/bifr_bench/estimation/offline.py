"""The offline path: recorded streams through the same ``Estimator``, in stamp order."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from bifr_bench.estimation.estimator import Estimator
from bifr_bench.estimation.results import EstimatorOutput
from bifr_bench.estimation.settings import EstimatorSettings


def _series(name: str, series: tuple[np.ndarray, ...] | None, width: int
            ) -> tuple[np.ndarray, ...] | None:
    if series is None:
        return None
    if len(series) != width:
        raise ValueError(f'{name} must be a tuple of {width} arrays, got {len(series)}')
    arrays = tuple(np.asarray(a) for a in series)
    n = arrays[0].shape[0] if arrays[0].ndim == 1 else -1
    if n < 0 or any(a.shape[:1] != (n,) for a in arrays):
        raise ValueError(f'{name}: every array must have the same first dimension as its '
                         f'stamps, got shapes {[a.shape for a in arrays]}')
    return arrays


def run_offline(settings: EstimatorSettings, *,
                encoder: tuple[np.ndarray, np.ndarray] | None = None,
                load_cell: tuple[np.ndarray, np.ndarray] | None = None,
                markers: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
                stroboscope: tuple[np.ndarray, np.ndarray] | None = None,
                zeros: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
                poll_period: float = 0.05) -> list[EstimatorOutput]:
    """Run recorded streams through an ``Estimator`` exactly as the node would live.

    The streams are merged by stamp (ties: encoder, load cell, markers, stroboscope, zeros),
    each keeping its recorded order — a disordered sample in a recording is dropped and
    counted as it would be live; ``poll`` is called whenever the stamps have advanced by
    ``poll_period``, and ``finish`` at the end. Between two polls each stream's samples are
    fed as one batch (the numbers of feeding them one by one, in the merged order: the
    results depend on the samples, not on how the streams interleave), a zero in its place.

    Args:
        settings: the estimator's settings.
        encoder: (stamps (n,) s, γ (n,) rad).
        load_cell: (stamps (n,) s, force (n,) N).
        markers: (stamps (n,) s, positions (n, 6, 3) m ordered by id 1..6,
            visible (n, 6) bool).
        stroboscope: (stamps (n,) s, f (n,) Hz).
        zeros: the load cell's zeros at rest: (stamps (n,) s, residuals (n,) N,
            standard uncertainties (n,) N); see ``Estimator.add_load_cell_zero``.
        poll_period: s of stamp time between polls (changes no number, only batching
            and the diagnostics' times).

    Returns:
        The outputs of every poll, the last one from ``finish``.
    """
    if not (math.isfinite(poll_period) and poll_period > 0):
        raise ValueError(f'poll_period must be > 0 s, got {poll_period!r}')
    # Any: which of them are None is checked where each is fed (only a given stream's).
    streams: list[Any] = [_series('encoder', encoder, 2), _series('load_cell', load_cell, 2),
               _series('markers', markers, 3), _series('stroboscope', stroboscope, 2),
               _series('zeros', zeros, 3)]
    if streams[2] is not None and streams[2][1].shape[1:] != (6, 3):
        raise ValueError(f'markers positions must have shape (n, 6, 3), got '
                         f'{streams[2][1].shape}')
    if streams[2] is not None and streams[2][2].shape[1:] != (6,):
        raise ValueError(f'markers visible must have shape (n, 6), got {streams[2][2].shape}')
    estimator = Estimator(settings)
    batch = (
        lambda rows: estimator.add_encoder_batch(streams[0][0][rows], streams[0][1][rows]),
        lambda rows: estimator.add_load_cell_batch(streams[1][0][rows], streams[1][1][rows]),
        lambda rows: estimator.add_markers_batch(streams[2][0][rows], streams[2][1][rows],
                                                 streams[2][2][rows]),
        lambda rows: estimator.add_stroboscope_batch(streams[3][0][rows],
                                                     streams[3][1][rows]),
    )
    merged = _merge([None if series is None else np.asarray(series[0], dtype=float)
                     for series in streams])
    kind, row, stamp = merged
    # Rows of each stream among the first p merged samples: counts[kind][p].
    counts = [np.concatenate(([0], np.cumsum(kind == k))) for k in range(len(streams))]

    def feed(start: int, stop: int) -> None:
        """The samples [start, stop) of the merge but the zeros: each stream's as one batch,
        the stroboscope's first (a cycle closed on the others reads it at its end)."""
        for k in (3, 0, 1, 2):
            first, last = int(counts[k][start]), int(counts[k][stop])
            if last > first:
                batch[k](slice(first, last))

    outputs: list[EstimatorOutput] = []
    start = 0
    for position, poll_time in _breaks(kind, stamp, poll_period, zero_kind=4):
        zero = kind[position] == 4
        feed(start, position if zero else position + 1)
        if zero:
            i = int(row[position])
            estimator.add_load_cell_zero(streams[4][0][i], streams[4][1][i], streams[4][2][i])
        if poll_time is not None:
            outputs.append(estimator.poll(poll_time))
        start = position + 1
    feed(start, kind.size)
    outputs.append(estimator.finish())
    return outputs


def _merge(stamps: list[np.ndarray | None]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The streams' samples merged by stamp, each stream in its recorded order.

    A k-way merge on the streams' next samples (ties: the lower stream index; a NaN stamp
    first) gives the order of sorting by (the largest stamp so far in the sample's stream,
    stream index, row): a sample below its stream's running maximum leaves right after it.

    Returns:
        (stream index, row in the stream, stamp s), each of shape (n,), in merged order.
    """
    keys, kinds, rows, values = [], [], [], []
    for k, series in enumerate(stamps):
        if series is None or not series.size:
            continue
        finite = np.where(np.isfinite(series), series, -np.inf)
        keys.append(np.maximum.accumulate(finite))
        kinds.append(np.full(series.size, k))
        rows.append(np.arange(series.size))
        values.append(series)
    if not keys:
        return np.empty(0, dtype=np.int64), np.empty(0, dtype=np.int64), np.empty(0)
    key, kind, row, value = (np.concatenate(a) for a in (keys, kinds, rows, values))
    order = np.lexsort((row, kind, key))
    return kind[order], row[order], value[order]


def _breaks(kind: np.ndarray, stamp: np.ndarray, poll_period: float, zero_kind: int
            ) -> list[tuple[int, float | None]]:
    """Where the merged samples are interrupted: after a sample on whose stamp (s) a poll
    falls (the stamps have advanced by ``poll_period`` since the last), and at each zero.

    Returns:
        (position in the merge, the poll's time s or None), in order.
    """
    breaks: list[tuple[int, float | None]] = []
    next_poll = -math.inf
    zeros = (kind == zero_kind).tolist()
    for position, value in enumerate(stamp.tolist()):
        poll = None
        if math.isfinite(value) and value >= next_poll:
            if math.isfinite(next_poll):
                poll = value
                next_poll += poll_period * max(1, math.ceil((value - next_poll) / poll_period))
            else:
                next_poll = value + poll_period
        if poll is not None or zeros[position]:
            breaks.append((position, poll))
    return breaks
