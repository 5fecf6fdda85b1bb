"""Counters of what the estimator accepted and dropped, and the snapshot it reports.

Streams: the four sensor inputs (``encoder``, ``load_cell``, ``markers``,
``stroboscope``) and the two signals derived from marker frames (``flapping_angle``,
``marker_pendulum_angle``). A sample is either accepted or dropped with exactly one
reason; a gap (a longer interval than the stream's ``max_gap`` between accepted samples:
a sensor that stopped and restarted) is an event of its own and drops nothing.
"""

from __future__ import annotations

import enum
import math
from collections import Counter
from dataclasses import dataclass, field


class DropReason(enum.StrEnum):
    """Why a sample was dropped."""

    NAN = 'nan'                          # a non-finite value or stamp
    OCCLUDED = 'occluded'                # a marker the quantity needs is not visible
    DUPLICATE_STAMP = 'duplicate_stamp'  # the stamp of the previous accepted sample
    OUT_OF_ORDER = 'out_of_order'        # older than the previous accepted sample
    MALFORMED = 'malformed'              # wrong shapes, unknown or repeated marker ids
    OUT_OF_RANGE = 'out_of_range'        # a value outside its physical range (f <= 0)


class CycleDropReason(enum.StrEnum):
    """Why a cycle was not reported."""

    PHASE_GAP = 'phase_gap'                # φ was interrupted (occlusion, markers stopped)
    IRREGULAR_PERIOD = 'irregular_period'  # a period off the recent ones or the range


# Out-of-order samples in a row after which a stream's clock counts as gone back (a
# restarted simulation, a looped recording), not as a few disordered samples.
CLOCK_JUMP_SAMPLES = 20

SENSOR_STREAMS = ('encoder', 'load_cell', 'markers', 'stroboscope')
DERIVED_STREAMS = ('flapping_angle', 'marker_pendulum_angle')
STREAMS = SENSOR_STREAMS + DERIVED_STREAMS


@dataclass
class StreamCounters:
    """Mutable tallies of one stream (the estimator's bookkeeping)."""

    accepted: int = 0
    dropped: Counter[str] = field(default_factory=Counter)
    gaps: int = 0
    gap_time: float = 0.0   # s, the intervals that were gaps, summed
    last_stamp: float = -math.inf
    backward_run: int = 0   # out-of-order samples since the last accepted one

    def drop(self, reason: DropReason) -> None:
        """Count one dropped sample."""
        self.dropped[reason.value] += 1


@dataclass(frozen=True)
class StreamStatus:
    """One stream at snapshot time.

    Attributes:
        accepted: samples accepted so far.
        dropped: reason → samples dropped so far.
        gaps: gaps/restarts seen.
        gap_time: s, the stamp intervals counted as gaps, summed (the stream's hole: how
            much it lost, judged by its own stamps).
        last_stamp: s, stamp of the last accepted sample (−inf: none yet).
        age: s, snapshot time minus last_stamp (inf: none yet).
        stale: age exceeds the stream's timeout.
        required: the setup needs this stream (a stale required stream is a warning).
        backward_run: out-of-order samples in a row since the last accepted one; a long
            run means the stream's clock went back (a restarted simulation or a looped
            recording): the estimator must then be restarted.
    """

    accepted: int
    dropped: dict[str, int]
    gaps: int
    gap_time: float
    last_stamp: float
    age: float
    stale: bool
    required: bool
    backward_run: int

    @property
    def clock_went_back(self) -> bool:
        """The stream's stamps restarted in the past (``CLOCK_JUMP_SAMPLES`` in a row)."""
        return self.backward_run >= CLOCK_JUMP_SAMPLES

    @property
    def dropped_total(self) -> int:
        """All samples dropped, any reason."""
        return sum(self.dropped.values())


@dataclass(frozen=True)
class DiagnosticsSnapshot:
    """The estimator's health at one time (for /diagnostics).

    Attributes:
        time: s, the snapshot's time (the clock of the stamps).
        streams: stream name → its status (names in ``STREAMS``).
        marker_occlusions: per marker id 1..6, frames it was not visible in, shape 6.
        marker_invalid: per marker id, frames it was visible with a non-finite position.
        pendulum_angle_disagreement_rms: rad: RMS of γ(markers) − γ(encoder) over the
            last ``disagreement_window`` frames (NaN: no comparison yet).
        pendulum_angle_disagreement_mean: rad: the mean (bias) of that difference.
        pendulum_angle_comparisons: frames in that window.
        cycle_frequency: Hz: mean frequency of the last K cycles (NaN: none yet).
        stroboscope_frequency: Hz: last stroboscope reading (NaN: none).
        frequency_disagreement: (cycle_frequency − stroboscope)/stroboscope, at the end
            of the last cycle (NaN: no reading).
        cycles_completed: cycles reported.
        cycles_steady: of which steady.
        cycles_incomplete: reported cycles a stream did not cover (not steady).
        cycles_dropped: reason → cycles not reported.
        mean_resets: times the running mean restarted (the operating point changed, or
            a stream did not cover a cycle: the mean never joins cycles across a hole).
        gap_restarts: of those, the restarts at a hole in the steady cycles (a sensor gap,
            an incomplete or dropped cycle): a mean never spans a gap.
        buffered_samples: samples held in memory (bounded: a few seconds of data).
        delta_v_rms: m/s, RMS of the robot's Δv over the last complete oscillatory cycle.
        delta_v_bending_rms: m/s, RMS of its bending part over that cycle: Δv from the
            markers (the robot) − l·γ̇ from the encoder (the rod's line at the hinge); NaN
            on a rigid mount, where Δv is the encoder's.
        delta_v_source: the sensor Δv comes from, ``'encoder'`` or ``'markers'``
            (estimation.uncertainty.DELTA_V_SOURCES; its terms enter the predicted change's
            u); empty: not known.
        warnings: human-readable problems, empty when all is well.
    """

    time: float
    streams: dict[str, StreamStatus]
    marker_occlusions: tuple[int, ...]
    marker_invalid: tuple[int, ...]
    pendulum_angle_disagreement_rms: float
    pendulum_angle_disagreement_mean: float
    pendulum_angle_comparisons: int
    cycle_frequency: float
    stroboscope_frequency: float
    frequency_disagreement: float
    cycles_completed: int
    cycles_steady: int
    cycles_incomplete: int
    cycles_dropped: dict[str, int]
    mean_resets: int
    buffered_samples: int
    warnings: tuple[str, ...]
    gap_restarts: int = 0
    delta_v_rms: float = math.nan
    delta_v_bending_rms: float = math.nan
    delta_v_source: str = ''

    @property
    def ok(self) -> bool:
        """No warning (the node's DiagnosticStatus level OK, else WARN)."""
        return not self.warnings

    def key_values(self) -> dict[str, str]:
        """Flat, ordered key → text pairs for a diagnostic_msgs/KeyValue list.

        Keys are dotted (``encoder.dropped.nan``, ``cycles.steady``); floats are written
        with six significant digits, counters as integers.
        """
        values: dict[str, str] = {}
        for name, status in self.streams.items():
            values[f'{name}.accepted'] = str(status.accepted)
            for reason, count in sorted(status.dropped.items()):
                values[f'{name}.dropped.{reason}'] = str(count)
            values[f'{name}.gaps'] = str(status.gaps)
            values[f'{name}.gap_time'] = f'{status.gap_time:.6g}'
            values[f'{name}.age'] = f'{status.age:.6g}'
            values[f'{name}.stale'] = str(status.stale).lower()
        for k, (occluded, invalid) in enumerate(zip(self.marker_occlusions,
                                                    self.marker_invalid, strict=True), start=1):
            values[f'marker_{k}.occluded'] = str(occluded)
            values[f'marker_{k}.invalid'] = str(invalid)
        values['pendulum_angle.disagreement_rms'] = f'{self.pendulum_angle_disagreement_rms:.6g}'
        values['pendulum_angle.disagreement_mean'] = \
            f'{self.pendulum_angle_disagreement_mean:.6g}'
        values['flapping_frequency.cycles'] = f'{self.cycle_frequency:.6g}'
        values['flapping_frequency.stroboscope'] = f'{self.stroboscope_frequency:.6g}'
        values['flapping_frequency.disagreement'] = f'{self.frequency_disagreement:.6g}'
        values['cycles.completed'] = str(self.cycles_completed)
        values['cycles.steady'] = str(self.cycles_steady)
        values['cycles.incomplete'] = str(self.cycles_incomplete)
        for reason, count in sorted(self.cycles_dropped.items()):
            values[f'cycles.dropped.{reason}'] = str(count)
        values['mean_resets'] = str(self.mean_resets)
        values['gap_restarts'] = str(self.gap_restarts)
        values['buffered_samples'] = str(self.buffered_samples)
        values['delta_v.rms'] = f'{self.delta_v_rms:.6g}'
        values['delta_v.bending_rms'] = f'{self.delta_v_bending_rms:.6g}'
        if self.delta_v_source:
            values['delta_v.source'] = self.delta_v_source
        return values
