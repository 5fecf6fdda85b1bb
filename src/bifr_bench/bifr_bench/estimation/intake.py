"""Sample intake: every stream's samples screened by stamp and value, and counted.

A sample with a non-finite value or stamp, a duplicated or out-of-order stamp, a malformed
marker frame, or a marker the derived quantity needs not visible, is dropped and counted by
reason (:class:`~bifr_bench.estimation.diagnostics.DropReason`); a longer interval than the
stream's ``max_gap`` between accepted samples is counted as a gap. Nothing here raises on
data.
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
    """What an accepted motion-capture frame gives.

    Attributes:
        stamp: s.
        pendulum_angle: γ from markers 1, 2, 5, 6, rad (None: not usable).
        flapping_angle: φ from all six, rad (None: not usable).
        positions: m, tracker frame, ordered by id, shape (6, 3); NaN where unusable.
    """

    stamp: float
    pendulum_angle: float | None
    flapping_angle: float | None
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
        counters = self.counters[stream]
        if not math.isfinite(stamp):
            counters.drop(DropReason.NAN)
            return False
        if stamp == counters.last_stamp:
            counters.drop(DropReason.DUPLICATE_STAMP)
            return False
        if stamp < counters.last_stamp:
            counters.drop(DropReason.OUT_OF_ORDER)
            counters.backward_run += 1
            return False
        if not valid_value:
            counters.drop(DropReason.NAN)
            return False
        self._accept(stream, stamp)
        return True

    def _accept(self, stream: str, stamp: float) -> None:
        counters = self.counters[stream]
        if counters.accepted and stamp - counters.last_stamp > self._max_gap[stream]:
            counters.gaps += 1
            counters.gap_time += stamp - counters.last_stamp
        counters.accepted += 1
        counters.last_stamp = stamp
        counters.backward_run = 0
        if stamp > self.data_time and stream != 'stroboscope':
            self.data_time = stamp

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

    def markers(self, stamp: object, ids: Sequence[int] | np.ndarray | None,
                positions: np.ndarray, visible: Sequence[bool] | np.ndarray
                ) -> MarkerSignals | None:
        """Screen one motion-capture frame (see ``Estimator.add_markers``) and derive γ
        and φ from it; None when the frame is dropped."""
        frame = marker_frame(ids, positions, visible)
        time_s = math.nan
        try:
            time_s = float(stamp)  # type: ignore[arg-type]
        except (TypeError, ValueError):
            frame = None
        if frame is None:
            self.counters['markers'].drop(DropReason.MALFORMED)
            return None
        if not self.screen('markers', time_s, True):
            return None
        frame_positions, seen = frame
        finite = np.isfinite(frame_positions).all(axis=1)
        for k in range(MARKER_COUNT):
            if not seen[k]:
                self.marker_occlusions[k] += 1
            elif not finite[k]:
                self.marker_invalid[k] += 1
        frame_positions[~(seen & finite)] = np.nan
        pendulum_angle, flapping_angle = (float(a) for a in marker_angles(frame_positions))
        pendulum = (pendulum_angle if self.derive('marker_pendulum_angle', time_s, seen, finite,
                                                  PENDULUM_MARKERS, pendulum_angle) else None)
        flapping = (flapping_angle if self.derive('flapping_angle', time_s, seen, finite,
                                                  FLAPPING_MARKERS, flapping_angle) else None)
        return MarkerSignals(time_s, pendulum, flapping, frame_positions)

    def derive(self, stream: str, stamp: float, seen: np.ndarray, finite: np.ndarray,
               needed: tuple[int, ...], value: float) -> bool:
        """Count a quantity derived from a marker frame; whether it is usable.

        Args:
            stream: the derived stream (diagnostics.DERIVED_STREAMS).
            stamp: s, the frame's stamp.
            seen, finite: per marker (6,), visible and with a finite position.
            needed: 0-based positions of the markers the quantity needs.
            value: the quantity.
        """
        counters = self.counters[stream]
        if not all(seen[k] for k in needed):
            counters.drop(DropReason.OCCLUDED)
            return False
        if not all(finite[k] for k in needed) or not math.isfinite(value):
            counters.drop(DropReason.NAN)
            return False
        self._accept(stream, stamp)
        return True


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
