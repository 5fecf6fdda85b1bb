"""Stamp offsets between the bench's streams: do the hosts' clocks agree?

On a bench spread over several computers (a DAQ PC, the tracker's PC, the analysis PC) each
sensor node stamps its samples with its own host's clock, and the estimator aligns the
streams by those stamps alone: a clock offset between two hosts shifts one stream against
the other on the phase grid of every cycle. Each sample received has three times:

- the stamp t_s (header, the capture time on the publishing host's clock),
- the DDS source time t_w (when the publishing host wrote the message, on its clock),
- the receipt t_r (when this host took it, on this host's clock).

With θ the offset of this host's clock from the publisher's, and delays that are never
negative:

    t_r − t_s = θ + (acquisition and batching latency) + transport + queueing
    t_r − t_w = θ + transport + queueing

The delays are often near their floor and never below it, so the minimum over a window
is the tightest bound on θ plus the floor latency ("offset" below: minimum over a sliding
window). The stamp offset mixes θ with each stream's own acquisition latency (a NatNet
frame is stamped at its exposure, ~20 ms before it is sent; a DAQ block's last sample
leaves at once), so two streams' stamp offsets differ even with perfect clocks. The
clock offset (t_r − t_w) holds only θ and the network's latency floor (tens of µs on a
switched LAN): the difference of two streams' clock offsets is the offset between their
hosts' clocks, which is what breaks cycle alignment. Pure Python, no ROS.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Mapping, Sequence
from dataclasses import dataclass


def alignment_tolerance(frequency: float, phase_grid_size: int) -> float:
    """s: the stamp misalignment the cycles tolerate, one step of the phase grid τ/n.

    A stream whose stamps are off by one step τ/n = 1/(f·n) puts its samples one grid
    point away from where the other streams put theirs at the same instant: the profiles
    the estimator reports against t/τ (φ, Δv, the load cell's thrust) are resolved to one
    step, so an offset above it is an error larger than the grid claims. (ASSUMPTION: the
    grid's step is the cycle alignment the estimator promises; 1.30 ms at f = 6 Hz and
    n = 128.)

    Args:
        frequency: f, Hz, the flapping frequency (> 0).
        phase_grid_size: n, points of the phase grid (> 0).
    """
    return 1.0 / (frequency * phase_grid_size)


class _Bin:
    """One sub-window: minima and sums of the offsets received in it."""

    __slots__ = ('index', 'count', 'stamp_min', 'stamp_sum', 'clock_count', 'clock_min',
                 'clock_sum')

    def __init__(self, index: int):
        self.index = index
        self.count = 0
        self.stamp_min = math.inf
        self.stamp_sum = 0.0
        self.clock_count = 0
        self.clock_min = math.inf
        self.clock_sum = 0.0


@dataclass(frozen=True)
class StreamClock:
    """One stream's offsets over the window (s; NaN: no sample, or no DDS times).

    Attributes:
        samples: samples in the window (with a stamp offset, a clock offset or both).
        stamp_offset: minimum of receipt − stamp: θ + the stream's latency floor.
        stamp_offset_mean: mean of receipt − stamp (mean − minimum: the delays' spread).
        clock_offset: minimum of receipt − DDS source time: θ + the network's floor.
        clock_offset_mean: mean of receipt − DDS source time.
    """

    samples: int
    stamp_offset: float
    stamp_offset_mean: float
    clock_offset: float
    clock_offset_mean: float


class StreamClocks:
    """Sliding-window minima of each stream's receipt − stamp and receipt − source time.

    The window is cut into ``bins`` sub-windows by receipt time; each keeps its minimum and
    sum, so a sample costs O(1) and the memory is ``bins`` per stream.

    Args:
        window: s, the window (receipt time). ASSUMPTION: 5 s holds hundreds of samples of
            every stream but the stroboscope, so the minimum finds the delays' floor,
            while a clock that chrony or PTP keeps locked moves by microseconds within it.
        bins: sub-windows of the window (>= 1).
    """

    def __init__(self, window: float = 5.0, bins: int = 10):
        if not (math.isfinite(window) and window > 0):
            raise ValueError(f'window = {window!r}: must be a finite number > 0 s')
        if bins < 1:
            raise ValueError(f'bins = {bins!r}: must be an integer >= 1')
        self.window = float(window)
        self._width = self.window / bins
        self._bins = bins
        self._streams: dict[str, deque[_Bin]] = {}

    def add(self, stream: str, stamp: float | None, receipt: float | None,
            source: float | None = None, received: float | None = None) -> None:
        """Take one sample's times (s); a missing or non-finite time leaves its part out.

        Args:
            stream: the stream's name (its topic).
            stamp: t_s, the header stamp, on the clock of ``receipt`` (None: the stamps are
                on another time base, e.g. simulated time: only the DDS times count).
            receipt: t_r, when this host took the sample, on this host's clock; None: the
                DDS reception time ``received`` (when the stamps are this host's wall
                clock: it is taken on arrival, not when a busy reader gets to it).
            source, received: the DDS source and reception times (one clock per host,
                both s; None or 0: the middleware gave none).
        """
        if receipt is None:
            receipt = received if received else math.nan
        if not math.isfinite(receipt):
            return
        has_stamp = stamp is not None and math.isfinite(stamp)
        has_clock = bool(source and received and math.isfinite(source)
                         and math.isfinite(received))
        if not (has_stamp or has_clock):
            return
        bins = self._streams.setdefault(stream, deque())
        index = math.floor(receipt / self._width)
        if bins and index < bins[-1].index:
            # This host's clock went back (a restarted simulation): start afresh.
            bins.clear()
        if not bins or bins[-1].index != index:
            bins.append(_Bin(index))
            while bins[0].index <= index - self._bins:
                bins.popleft()
        current = bins[-1]
        if has_stamp:
            assert stamp is not None
            delay = receipt - stamp
            current.count += 1
            current.stamp_min = min(current.stamp_min, delay)
            current.stamp_sum += delay
        if has_clock:
            assert source is not None and received is not None
            transport = received - source
            current.clock_count += 1
            current.clock_min = min(current.clock_min, transport)
            current.clock_sum += transport

    def report(self, now: float) -> dict[str, StreamClock]:
        """Each stream's offsets over the window that ends at ``now`` (s, receipt clock)."""
        oldest = math.floor(now / self._width) - self._bins + 1
        result: dict[str, StreamClock] = {}
        for stream, bins in self._streams.items():
            inside = [b for b in bins if b.index >= oldest]
            count = sum(b.count for b in inside)
            clock_count = sum(b.clock_count for b in inside)
            nan = math.nan
            result[stream] = StreamClock(
                samples=max(count, clock_count),
                stamp_offset=min((b.stamp_min for b in inside if b.count), default=nan),
                stamp_offset_mean=sum(b.stamp_sum for b in inside) / count if count else nan,
                clock_offset=min((b.clock_min for b in inside if b.clock_count), default=nan),
                clock_offset_mean=(sum(b.clock_sum for b in inside) / clock_count
                                   if clock_count else nan))
        return result


@dataclass(frozen=True)
class Alignment:
    """The pairwise comparison of the streams' offsets.

    Attributes:
        tolerance: s, the misalignment allowed (NaN: unknown yet, nothing judged).
        basis: ``'clock'`` (DDS source times: the hosts' clocks only) or ``'stamp'`` (the
            stamps: each stream's latency floor included; used only without DDS times).
        differences: (a, b) → offset of a minus offset of b, s, for a < b by name.
        warnings: one line per pair beyond the tolerance, and per stream whose stamps
            are ahead of this host's clock by more than it (a delay is never negative).
    """

    tolerance: float
    basis: str
    differences: dict[tuple[str, str], float]
    warnings: tuple[str, ...]


def check_alignment(clocks: Mapping[str, StreamClock], compared: Sequence[str],
                    tolerance: float) -> Alignment:
    """Compare the offsets of the ``compared`` streams pairwise against ``tolerance``.

    The clock offsets are compared when every compared stream that has samples has them
    (the middleware gives DDS source times); else the stamp offsets, which also differ by
    the streams' acquisition latencies (a warning then may be latency, not clocks).

    Args:
        clocks: the report of :class:`StreamClocks`.
        compared: the streams whose stamps enter the same cycles.
        tolerance: s, e.g. :func:`alignment_tolerance` (NaN: report, judge nothing).
    """
    present = sorted(name for name in compared
                     if name in clocks and clocks[name].samples > 0)
    use_clock = bool(present) and all(math.isfinite(clocks[n].clock_offset) for n in present)
    basis = 'clock' if use_clock else 'stamp'

    def offset(name: str) -> float:
        return clocks[name].clock_offset if use_clock else clocks[name].stamp_offset

    differences = {(a, b): offset(a) - offset(b)
                   for i, a in enumerate(present) for b in present[i + 1:]}
    warnings: list[str] = []
    if math.isfinite(tolerance):
        for (a, b), difference in differences.items():
            if abs(difference) > tolerance:
                warnings.append(
                    f'the stamps of {a} and {b} are {1e3 * abs(difference):.3g} ms apart '
                    f'({basis} offsets), beyond the {1e3 * tolerance:.3g} ms the cycles '
                    f"tolerate: align the hosts' clocks (chrony/PTP, docs/network.md)")
        for name in present:
            for kind, value in (('stamps', clocks[name].stamp_offset),
                                ('DDS source times', clocks[name].clock_offset)):
                if math.isfinite(value) and value < -tolerance:
                    warnings.append(
                        f'the {kind} of {name} are {-1e3 * value:.3g} ms ahead of this '
                        f"host's clock: its host's clock is not aligned with this one")
    return Alignment(tolerance, basis, differences, tuple(warnings))


def key_values(clocks: Mapping[str, StreamClock], alignment: Alignment) -> dict[str, str]:
    """Diagnostic key → text pairs (ms, six significant digits), e.g. ``stamp_offset_ms.TOPIC``."""
    values: dict[str, str] = {}
    for name, clock in sorted(clocks.items()):
        values[f'stamp_offset_ms.{name}'] = f'{1e3 * clock.stamp_offset:.6g}'
        values[f'stamp_offset_spread_ms.{name}'] = \
            f'{1e3 * (clock.stamp_offset_mean - clock.stamp_offset):.6g}'
        values[f'clock_offset_ms.{name}'] = f'{1e3 * clock.clock_offset:.6g}'
        values[f'stamp_offset_samples.{name}'] = str(clock.samples)
    for (a, b), difference in alignment.differences.items():
        values[f'offset_difference_ms.{a}|{b}'] = f'{1e3 * difference:.6g}'
    values['offset_difference_basis'] = alignment.basis
    values['stamp_alignment_tolerance_ms'] = f'{1e3 * alignment.tolerance:.6g}'
    return values
