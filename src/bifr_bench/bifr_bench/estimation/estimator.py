"""The estimator: sensor samples in, Δv stream, cycles and running mean thrust out.

The caller (the estimator node, or ``run_offline``) feeds samples per stream with
``add_encoder``, ``add_load_cell``, ``add_markers`` and ``add_stroboscope``, and collects
what became available with ``poll``. Every result is a function of the accepted samples
alone, never of when ``poll`` is called or how the streams interleave: a cycle is closed
once every stream it needs has delivered past its end, or once the data of any stream are
``staleness_timeout`` past its end (the missing stream is then taken as absent). Live and
offline runs over the same samples therefore give identical numbers.

Robustness policy: nothing here raises on data. A sample with a non-finite value or stamp,
a duplicated or out-of-order stamp, a malformed marker frame, or a marker the quantity
needs not visible, is dropped and counted by reason; a longer interval than the stream's
``max_gap`` is a gap/restart: filters restart and nothing is interpolated across it; the
age of every stream's last sample is reported, and stale required streams are warned about.

The parts, one concept each: ``intake`` (screening, counters, marker frames), ``cycles``
(maxima of φ and the period gate that accepts or drops a period), ``setups`` (fixed and
oscillatory test as two strategies: what a cycle needs, its signals and thrust, the load
cell's tare), ``closing`` (a cycle's φ profile, the steady rule, the running mean),
``cross_checks`` (marker vs encoder γ, cycles vs stroboscope f); ``Estimator`` routes the
samples and keeps the buffers short.
"""

from __future__ import annotations

import math

from bifr_bench.estimation.closing import ORIGIN_SEARCH
from bifr_bench.estimation.cycles import PendingCycle
from bifr_bench.estimation.diagnostics import DiagnosticsSnapshot
from bifr_bench.estimation.inputs import EstimatorInputs
from bifr_bench.estimation.results import DeltaVBatch, EstimatorOutput
from bifr_bench.estimation.signals import SampleBuffer

# Samples kept before the oldest needed time, s: neighbours for interpolation.
_TRIM_MARGIN = 0.1


class Estimator(EstimatorInputs):
    """Online estimator of the bench: one instance per experiment run.

    Feed each stream in its stamp order (disorder is dropped and counted) with the
    ``add_*`` methods; call ``poll`` regularly (it hands out the queued results and lets
    old samples be forgotten) and ``finish`` at the end of a recording. Stamps are sample
    times on one clock, s. Not thread-safe: call from one thread (an rclpy node's
    single-threaded executor).

    Args:
        settings: validated settings (bench constants, methods, robustness limits).

    Raises:
        TypeError: ``settings`` is not an ``EstimatorSettings``.
    """

    # ``__init__`` and the inputs (``add_*``, ``add_*_batch``): EstimatorInputs.

    @property
    def latency(self) -> float:
        """s: delay of the Δv stream behind the encoder (compensated in its stamps)."""
        return self._differentiator.latency

    @property
    def delta_v_noise_gain(self) -> float:
        """m/s per rad: standard deviation of Δv per unit of white noise on γ, l·‖h‖₂."""
        return self.settings.rod_length * self._differentiator.noise_gain

    def poll(self, now: float | None = None) -> EstimatorOutput:
        """Collect what became available since the previous poll.

        Args:
            now: s, current time on the stamps' clock, for the staleness of the streams
                (None: the newest stamp seen). It changes no number, only the ages.
        """
        self._trim()
        times, (angle, rate) = self._differentiator.output.take_new()
        batch = None
        if times.size:
            batch = DeltaVBatch(time=times, pendulum_angle=angle,
                                delta_v=self.settings.rod_length * rate, latency=self.latency)
        closer = self._closer
        output = EstimatorOutput(
            delta_v=batch, cycles=tuple(closer.cycles), mean_thrust=tuple(closer.means),
            diagnostics=self.diagnostics(self._intake.data_time if now is None else float(now)))
        closer.cycles.clear()
        closer.means.clear()
        return output

    def finish(self, now: float | None = None) -> EstimatorOutput:
        """Close every cycle still waiting for data (end of a recording), then ``poll``."""
        self._finishing = True
        try:
            self._advance()
        finally:
            self._finishing = False
        return self.poll(now)

    def diagnostics(self, now: float) -> DiagnosticsSnapshot:
        """The counters and the health of every stream at time ``now`` (s)."""
        streams, warnings = self._intake.statuses(now, self._setup.required)
        checks = self._checks
        rms, bias, comparisons = checks.angle_disagreement()
        warnings.extend(checks.warnings())
        strobe = self._stroboscope.columns[0]
        counts = self._closer.counts
        return DiagnosticsSnapshot(
            time=now, streams=streams, marker_occlusions=tuple(self._intake.marker_occlusions),
            marker_invalid=tuple(self._intake.marker_invalid),
            pendulum_angle_disagreement_rms=rms, pendulum_angle_disagreement_mean=bias,
            pendulum_angle_comparisons=comparisons, cycle_frequency=checks.cycle_frequency,
            stroboscope_frequency=strobe[-1] if strobe else math.nan,
            frequency_disagreement=checks.frequency_disagreement,
            cycles_completed=counts['completed'], cycles_steady=counts['steady'],
            cycles_incomplete=counts['incomplete'],
            cycles_dropped=dict(self._gate.dropped), mean_resets=counts['mean_resets'],
            gap_restarts=counts['gap_restarts'],
            buffered_samples=sum(len(b) for b in self._buffers()) + checks.waiting,
            warnings=tuple(warnings), delta_v_rms=self._closer.delta_v_rms,
            delta_v_bending_rms=self._closer.bending_rms,
            delta_v_source=self.settings.delta_v_source
            if self.settings.setup == 'oscillatory' else '')

    # ----------------------------------------------------------------- cycles

    def _ready(self, cycle: PendingCycle) -> bool:
        """Whether the cycle has all the data it will get."""
        # The phase origin may still move by up to ORIGIN_SEARCH of a period.
        end = cycle.end + ORIGIN_SEARCH * (cycle.end - cycle.start.time)
        if self._finishing or self._intake.data_time >= end + self.settings.staleness_timeout:
            return True
        return self._setup.ready(end)

    def _advance(self) -> None:
        # Buffers are trimmed at polls only: a trim here, after a batch or after each of its
        # samples, would leave buffers of other lengths behind (their diagnostics differ).
        pending = self._gate.pending
        while pending and self._ready(pending[0]):
            self._closer.close(pending.popleft())

    def _trim(self) -> None:
        """Forget samples no cycle, comparison or interpolation can still need."""
        data_time = self._intake.data_time
        if not math.isfinite(data_time):
            return
        s = self.settings
        needed = min(data_time - s.staleness_timeout, self._gate.oldest_needed)
        # Never keep more than a longest cycle plus the wait for a lagging stream.
        floor = data_time - (2.0 / s.min_frequency + s.staleness_timeout)
        keep_from = max(needed, floor) - _TRIM_MARGIN
        for buffer in self._buffers():
            buffer.trim(keep_from - (s.stroboscope_timeout if buffer is self._stroboscope
                                     else 0.0))

    def _buffers(self) -> tuple[SampleBuffer, ...]:
        return (self._encoder, self._differentiator.output, *self._setup.buffers(),
                self._flapping, self._stroboscope)
