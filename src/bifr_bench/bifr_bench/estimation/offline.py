"""The offline path: recorded streams through the same ``Estimator``, in stamp order."""

from __future__ import annotations

import heapq
import math
from typing import Any

import numpy as np

from bifr_bench.estimation.estimator import Estimator
from bifr_bench.estimation.results import EstimatorOutput
from bifr_bench.estimation.settings import EstimatorSettings


def _key(stamp: float) -> float:
    return stamp if math.isfinite(stamp) else -math.inf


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
    counted as it would be live — and fed one by one; ``poll`` is called
    whenever the stamps have advanced by ``poll_period``, and ``finish`` at the end.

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
    feed = (
        lambda i: estimator.add_encoder(streams[0][0][i], streams[0][1][i]),
        lambda i: estimator.add_load_cell(streams[1][0][i], streams[1][1][i]),
        lambda i: estimator.add_markers(streams[2][0][i], None, streams[2][1][i],
                                        streams[2][2][i]),
        lambda i: estimator.add_stroboscope(streams[3][0][i], streams[3][1][i]),
        lambda i: estimator.add_load_cell_zero(streams[4][0][i], streams[4][1][i],
                                               streams[4][2][i]),
    )
    stamps = [None if series is None else np.asarray(series[0], dtype=float).tolist()
              for series in streams]
    # A k-way merge on the streams' next samples: each stream keeps its recorded order
    # (so a disordered sample reaches the estimator where it would live, and is dropped
    # there), and the streams interleave by stamp. A NaN stamp sorts first (-inf).
    heap: list[tuple[float, int, int]] = []
    for kind, values in enumerate(stamps):
        if values:
            heapq.heappush(heap, (_key(values[0]), kind, 0))
    outputs: list[EstimatorOutput] = []
    next_poll = -math.inf
    while heap:
        _, kind, row = heapq.heappop(heap)
        values = stamps[kind]
        assert values is not None
        feed[kind](row)
        if row + 1 < len(values):
            heapq.heappush(heap, (_key(values[row + 1]), kind, row + 1))
        stamp = values[row]
        if math.isfinite(stamp) and stamp >= next_poll:
            if math.isfinite(next_poll):
                outputs.append(estimator.poll(stamp))
                next_poll += poll_period * max(1, math.ceil((stamp - next_poll) / poll_period))
            else:
                next_poll = stamp + poll_period
    outputs.append(estimator.finish())
    return outputs
