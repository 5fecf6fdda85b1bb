"""Sample intake: every stream's samples screened by stamp and value, and counted.

A sample with a non-finite value or stamp, a duplicated or out-of-order stamp, a malformed
marker frame, or a marker the derived quantity needs not visible, is dropped and counted by
reason (:class:`~bifr_bench.estimation.diagnostics.DropReason`); a longer interval than the
stream's ``max_gap`` between accepted samples is counted as a gap. Nothing here raises on
data.

The rules are applied to a batch of samples at once, vectorized, with the outcome of
applying them sample by sample in order (a sample alone is a batch of one): a sample is
accepted when its stamp and value are finite and its stamp exceeds every stamp accepted
before it — the largest stamp of the valid samples before it, accepted or not, since a valid
sample that was not accepted was not above that largest stamp either.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from bifr_bench.estimation.diagnostics import STREAMS, DropReason, StreamCounters, StreamStatus
from bifr_bench.estimation.markers import (
    FLAPPING_MARKERS,
    MARKER_IDS,
    PENDULUM_MARKERS,
    marker_angles,
)
from bifr_bench.estimation.settings import EstimatorSettings

MARKER_COUNT = len(MARKER_IDS)
_STANDARD_IDS = np.array(MARKER_IDS)


class MarkerSignals(NamedTuple):
    """What the accepted frames of a batch of motion-capture frames give.

    Attributes:
        accepted: per frame of the batch (n,), whether it was accepted.
        stamp: s, of the m accepted frames, shape (m,).
        pendulum: per accepted frame (m,), whether its γ is usable.
        pendulum_angle: γ from markers 1, 2, 5, 6, rad, shape (m,).
        flapping: per accepted frame (m,), whether its φ is usable.
        flapping_angle: φ from all six, rad, shape (m,).
        positions: m, tracker frame, ordered by id, shape (m, 6, 3); NaN where unusable.
    """

    accepted: np.ndarray
    stamp: np.ndarray
    pendulum: np.ndarray
    pendulum_angle: np.ndarray
    flapping: np.ndarray
    flapping_angle: np.ndarray
    positions: np.ndarray


class StreamIntake:
    """The counters of every stream and the screening rules that feed them.

    Args:
        settings: the estimator's settings (the streams' ``max_gap``).

    Attributes:
        counters: per stream (diagnostics.STREAMS), what was accepted and dropped.
        data_time: s, the newest accepted stamp of any stream but the stroboscope (whose
            slow readings say nothing about how far the fast streams have come).
        marker_occlusions, marker_invalid: per marker id 1..6, frames in which it was not
            visible, or visible with a non-finite position.
    """

    def __init__(self, settings: EstimatorSettings):
        s = self.settings = settings
        self.counters = {name: StreamCounters() for name in STREAMS}
        self._max_gap = {'encoder': s.encoder_max_gap, 'load_cell': s.load_cell_max_gap,
                         'markers': s.marker_max_gap, 'stroboscope': s.stroboscope_timeout,
                         'flapping_angle': s.marker_max_gap,
                         'marker_pendulum_angle': s.marker_max_gap}
        self.data_time = -math.inf
        self.marker_occlusions = [0] * MARKER_COUNT
        self.marker_invalid = [0] * MARKER_COUNT

    def floats(self, stream: str, stamp: object, value: object) -> tuple[float, float] | None:
        """(stamp, value) as floats, or None once the sample is counted as malformed."""
        try:
            return float(stamp), float(value)  # type: ignore[arg-type]
        except (TypeError, ValueError):
            self.counters[stream].drop(DropReason.MALFORMED)
            return None

    def screen(self, stream: str, stamp: float, valid_value: bool) -> bool:
        """Accept or drop a sample by its stamp (s) and value; count either way."""
        return bool(self.screen_batch(stream, np.array([stamp], dtype=float),
                                      np.array([valid_value]))[0])

    def screen_batch(self, stream: str, stamps: np.ndarray, valid_value: np.ndarray,
                     rejected: tuple[DropReason, np.ndarray] | None = None) -> np.ndarray:
        """Accept or drop samples by their stamps and values, in order; count either way.

        Args:
            stream: a key of ``counters``.
            stamps: s, shape (n,).
            valid_value: per sample (n,), whether its value is usable (finite).
            rejected: (reason, per sample (n,)): samples dropped for that reason before
                their stamps are looked at (a value out of range, a malformed frame).

        Returns:
            Per sample (n,), whether it was accepted.
        """
        counters = self.counters[stream]
        stamps = np.asarray(stamps, dtype=float)
        if rejected is None and stamps.size and valid_value.all():
            steps = _steps(stamps, counters.last_stamp)
            if (steps > 0).all() and math.isfinite(stamps[-1]):
                # The usual batch: finite stamps, each above the one before, valid values.
                # The rule below accepts them all; this is its outcome at a fraction of
                # the cost.
                self._accept(stream, stamps, steps)
                return np.ones(stamps.shape, dtype=bool)
        finite = np.isfinite(stamps)
        reason, early = (rejected if rejected is not None else
                                (DropReason.MALFORMED, np.zeros(stamps.shape, dtype=bool)))
        candidate = finite & valid_value & ~early
        # The newest accepted stamp before each sample (see the module's docstring).
        newest = np.maximum.accumulate(np.concatenate(
            ([counters.last_stamp], np.where(candidate, stamps, -np.inf))))[:-1]
        looked_at = finite & ~early
        duplicate = looked_at & (stamps == newest)
        backward = looked_at & (stamps < newest)
        accepted: np.ndarray = candidate & (stamps > newest)
        nan = ~early & ~duplicate & ~backward & ~accepted
        _count_drops(counters, ((reason, early),
                                (DropReason.NAN, nan),
                                (DropReason.DUPLICATE_STAMP, duplicate),
                                (DropReason.OUT_OF_ORDER, backward)))
        backward_run = counters.backward_run
        self._accept(stream, stamps[accepted])
        last = np.flatnonzero(accepted)
        counters.backward_run = (int(np.count_nonzero(backward[last[-1]:])) if last.size
                                 else backward_run + int(np.count_nonzero(backward)))
        return accepted

    def _accept(self, stream: str, stamps: np.ndarray, steps: np.ndarray | None = None
                ) -> None:
        """Count accepted samples: stamps (k,) s, increasing past the stream's last one
        (``steps``: their differences, the first from the last one, if known)."""
        if not stamps.size:
            return
        counters = self.counters[stream]
        if steps is None:
            steps = _steps(stamps, counters.last_stamp)
        gaps = steps > self._max_gap[stream]
        if not counters.accepted:
            gaps[0] = False
        for step in steps[gaps].tolist() if gaps.any() else ():
            # One by one, in order: the float sum of the sample-by-sample count.
            counters.gaps += 1
            counters.gap_time += step
        counters.accepted += stamps.size
        counters.last_stamp = float(stamps[-1])
        counters.backward_run = 0
        if counters.last_stamp > self.data_time and stream != 'stroboscope':
            self.data_time = counters.last_stamp

    def statuses(self, now: float, required: tuple[str, ...]
                 ) -> tuple[dict[str, StreamStatus], list[str]]:
        """Every stream's status at ``now`` (s), and the warnings about stale streams and
        clocks gone back (a stream in ``required`` or the stroboscope)."""
        s = self.settings
        streams: dict[str, StreamStatus] = {}
        warnings: list[str] = []
        for name, counters in self.counters.items():
            age = now - counters.last_stamp if counters.accepted else math.inf
            timeout = s.stroboscope_timeout if name == 'stroboscope' else s.staleness_timeout
            needed = name in required
            status = StreamStatus(accepted=counters.accepted, dropped=dict(counters.dropped),
                                  gaps=counters.gaps,
                                  gap_time=counters.gap_time, last_stamp=counters.last_stamp,
                                  age=age, stale=age > timeout, required=needed,
                                  backward_run=counters.backward_run)
            streams[name] = status
            if status.clock_went_back:
                warnings.append(f'{name}: {counters.backward_run} stamps in a row older than '
                                f'{counters.last_stamp:.3f} s: its clock went back; restart '
                                'the estimator')
            elif status.stale and (needed or name == 'stroboscope'):
                warnings.append(f'{name}: no sample yet' if not counters.accepted
                                else f'{name}: stale, last sample {age:.3f} s old')
        return streams, warnings

    def markers(self, stamps: np.ndarray, positions: np.ndarray, visible: np.ndarray,
                malformed: np.ndarray | None = None) -> MarkerSignals:
        """Screen motion-capture frames ordered by id (see ``Estimator.add_markers_batch``)
        and derive γ and φ from the accepted ones.

        Args:
            stamps: s, shape (n,).
            positions: m, shape (n, 6, 3).
            visible: shape (n, 6).
            malformed: per frame (n,), dropped as ``MALFORMED`` before anything else
                (None: none).
        """
        stamps = np.asarray(stamps, dtype=float)
        accepted = self.screen_batch(
            'markers', stamps, np.ones(stamps.shape, dtype=bool),
            (DropReason.MALFORMED, malformed) if malformed is not None and malformed.any()
            else None)
        time_s = stamps[accepted]
        frame_positions = np.array(positions[accepted], dtype=float)
        seen = np.asarray(visible[accepted], dtype=bool)
        finite = np.isfinite(frame_positions).all(axis=2)
        usable = seen & finite
        if not usable.all():
            occluded = np.count_nonzero(~seen, axis=0).tolist()
            invalid = np.count_nonzero(seen & ~finite, axis=0).tolist()
            for k in range(MARKER_COUNT):
                self.marker_occlusions[k] += occluded[k]
                self.marker_invalid[k] += invalid[k]
            frame_positions[~usable] = np.nan
        pendulum_angle, flapping_angle = marker_angles(frame_positions)
        everything = bool(usable.all())
        pendulum = self.derive('marker_pendulum_angle', time_s, seen, finite,
                               PENDULUM_MARKERS, pendulum_angle, everything)
        flapping = self.derive('flapping_angle', time_s, seen, finite, FLAPPING_MARKERS,
                               flapping_angle, everything)
        return MarkerSignals(accepted, time_s, pendulum, pendulum_angle, flapping,
                             flapping_angle, frame_positions)

    def derive(self, stream: str, stamps: np.ndarray, seen: np.ndarray, finite: np.ndarray,
               needed: tuple[int, ...], values: np.ndarray, everything: bool = False
               ) -> np.ndarray:
        """Count a quantity derived from marker frames; whether it is usable, per frame.

        Args:
            stream: the derived stream (diagnostics.DERIVED_STREAMS).
            stamps: s, the frames' stamps, shape (m,), increasing.
            seen, finite: per frame and marker (m, 6), visible and with a finite position.
            needed: 0-based positions of the markers the quantity needs.
            values: the quantity, shape (m,).
            everything: every marker of every frame is visible with a finite position.
        """
        counters = self.counters[stream]
        markers = list(needed)
        if (everything or seen[:, markers].all() and finite[:, markers].all()) \
                and np.isfinite(values).all():
            self._accept(stream, stamps)   # (the masks below: all usable)
            return np.ones(stamps.shape, dtype=bool)
        occluded = np.asarray(~seen[:, markers].all(axis=1))
        nan: np.ndarray = ~occluded & (~finite[:, markers].all(axis=1) | ~np.isfinite(values))
        usable: np.ndarray = ~(occluded | nan)
        _count_drops(counters, ((DropReason.OCCLUDED, occluded), (DropReason.NAN, nan)))
        self._accept(stream, stamps[usable])
        return usable


def _steps(stamps: np.ndarray, last: float) -> np.ndarray:
    """Differences of stamps (k,) s, the first from ``last``: np.diff(stamps, prepend=last)
    without its cost on a few samples."""
    steps = np.empty(stamps.shape)
    steps[0] = stamps[0] - last
    np.subtract(stamps[1:], stamps[:-1], out=steps[1:])
    return steps


def _count_drops(counters: StreamCounters,
                 drops: tuple[tuple[DropReason, np.ndarray], ...]) -> None:
    """Count dropped samples by reason (a mask (n,) per reason), each reason's key made
    at its first sample as when counting them one by one."""
    firsts = []
    for reason, mask in drops:
        where = np.flatnonzero(mask)
        if where.size:
            firsts.append((int(where[0]), reason, where.size))
    for _, reason, count in sorted(firsts, key=lambda item: item[0]):
        counters.dropped[reason.value] += count


def columns(*arrays: object) -> tuple[np.ndarray, ...]:
    """A batch's stamps and values as float arrays of one shape (n,).

    Raises:
        ValueError: an array is not one-dimensional, or their lengths differ (a caller's
            mistake: a batch comes from a decoder, never malformed sample by sample).
    """
    result = tuple(np.asarray(a, dtype=float) for a in arrays)
    if any(a.ndim != 1 or a.shape != result[0].shape for a in result):
        raise ValueError(f'a batch needs arrays of one shape (n,), got '
                         f'{[a.shape for a in result]}')
    return result


def one(sample: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
    """A (stamp, value) sample as a batch of one."""
    return np.array([sample[0]]), np.array([sample[1]])


def marker_frame(ids: Sequence[int] | np.ndarray | None, positions: np.ndarray,
                 visible: Sequence[bool] | np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """A motion-capture frame ordered by id, or None when it is malformed.

    Args:
        ids: marker ids, shape (k,) (None: 1..6 in order); unknown or repeated ids make
            the frame malformed, missing ones count as not visible.
        positions: m, shape (k, 3).
        visible: shape (k,).

    Returns:
        (positions (6, 3) m, visible (6,) bool), ordered by id.
    """
    try:
        positions = np.array(positions, dtype=float)
        visible = np.asarray(visible, dtype=bool)
        ids = _STANDARD_IDS if ids is None else np.asarray(ids)
    except (TypeError, ValueError):
        return None
    count = ids.shape[0] if ids.ndim == 1 else -1
    if (ids.ndim != 1 or positions.shape != (count, 3) or visible.shape != (count,)
            or not np.issubdtype(ids.dtype, np.integer)):
        return None
    if count == MARKER_COUNT and np.array_equal(ids, _STANDARD_IDS):
        return positions, visible.copy()
    if (np.any(ids < 1) or np.any(ids > MARKER_COUNT)
            or np.unique(ids).size != ids.size):
        return None
    frame = np.full((MARKER_COUNT, 3), np.nan)
    seen = np.zeros(MARKER_COUNT, dtype=bool)
    frame[ids - 1] = positions
    seen[ids - 1] = visible
    return frame, seen
