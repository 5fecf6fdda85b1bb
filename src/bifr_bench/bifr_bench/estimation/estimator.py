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
"""

from __future__ import annotations

import bisect
import math
from collections import Counter, deque
from collections.abc import Sequence
from statistics import median

import numpy as np

from bifr_bench.estimation.cycles import (
    CycleSegmenter,
    Maximum,
    evaluate_periodic,
    fit_periodic,
    parabola_bias,
    phase_grid,
)
from bifr_bench.estimation.diagnostics import (
    STREAMS,
    CycleDropReason,
    DiagnosticsSnapshot,
    DropReason,
    StreamCounters,
    StreamStatus,
)
from bifr_bench.estimation.differentiator import SavitzkyGolayDifferentiator
from bifr_bench.estimation.markers import (
    FLAPPING_MARKERS,
    MARKER_IDS,
    PENDULUM_MARKERS,
    marker_angles,
)
from bifr_bench.estimation.mean_thrust import MeanThrustAccumulator, pendulum_thrust
from bifr_bench.estimation.results import Cycle, DeltaVBatch, EstimatorOutput, MeanThrustEstimate
from bifr_bench.estimation.settings import EstimatorSettings
from bifr_bench.estimation.signals import SampleBuffer, interval_mean, resample
from bifr_bench.estimation.steady import SteadyStateDetector
from bifr_bench.estimation.uncertainty import (
    LoadCellZero,
    ZeroCorrection,
    zero_correction,
    zero_standard_uncertainty,
)

_MARKER_COUNT = len(MARKER_IDS)
_STANDARD_IDS = np.array(MARKER_IDS)
# Periods remembered to judge a new one (median: robust to one false maximum).
_PERIOD_MEMORY = 5
# Samples kept before the oldest needed time, s: neighbours for interpolation.
_TRIM_MARGIN = 0.1
# Largest correction of the phase origin by the cycle's Fourier fit, cycles.
_ORIGIN_SEARCH = 0.05


class Estimator:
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

    def __init__(self, settings: EstimatorSettings):
        if not isinstance(settings, EstimatorSettings):
            raise TypeError(f'settings must be EstimatorSettings, got {type(settings).__name__}')
        self.settings = settings
        s = settings
        self._oscillatory = s.setup == 'oscillatory'
        self._counters = {name: StreamCounters() for name in STREAMS}
        self._max_gap = {'encoder': s.encoder_max_gap, 'load_cell': s.load_cell_max_gap,
                         'markers': s.marker_max_gap, 'stroboscope': s.stroboscope_timeout,
                         'flapping_angle': s.marker_max_gap,
                         'marker_pendulum_angle': s.marker_max_gap}
        self._required = (('encoder', 'markers', 'flapping_angle') if self._oscillatory
                          else ('load_cell', 'markers', 'flapping_angle'))
        self._marker_occlusions = [0] * _MARKER_COUNT
        self._marker_invalid = [0] * _MARKER_COUNT
        self._encoder = SampleBuffer()
        self._differentiator = SavitzkyGolayDifferentiator(
            s.encoder_sample_period, s.differentiator_window, s.differentiator_order,
            s.encoder_max_gap)
        self._load_cell = SampleBuffer()
        self._flapping = SampleBuffer()
        self._stroboscope = SampleBuffer()
        self._segmenter = CycleSegmenter(s.marker_max_gap, s.hysteresis_fraction,
                                         s.min_hysteresis)
        self._grid = phase_grid(s.phase_grid_size)
        self._tare_start: float | None = None
        self._tare_readings: list[float] = []
        self._tare: float | None = None
        # The load cell's zeros read at rest, in the frame of the estimator's forces.
        self._zeros: list[LoadCellZero] = []
        self._gap_restarts = 0
        self._pending: deque[tuple[int, Maximum, float]] = deque()
        self._last_maximum: Maximum | None = None
        self._last_maximum_epoch = -1
        self._next_index = 0
        self._periods: deque[float] = deque(maxlen=_PERIOD_MEMORY)
        self._steady = SteadyStateDetector(
            s.steady_cycles, s.steady_angle_tolerance if self._oscillatory else None,
            s.steady_frequency_tolerance)
        self._accumulator = MeanThrustAccumulator(s)
        self._cycles_out: list[Cycle] = []
        self._means_out: list[MeanThrustEstimate] = []
        self._data_time = -math.inf
        self._finishing = False
        self._comparisons: deque[tuple[float, float]] = deque(maxlen=10_000)
        self._disagreements: deque[float] = deque(maxlen=s.disagreement_window)
        self._cycle_frequencies: deque[float] = deque(maxlen=s.steady_cycles)
        self._frequency_disagreement = math.nan
        self._cycles_completed = 0
        self._cycles_steady = 0
        self._cycles_incomplete = 0
        self._cycles_dropped: Counter[str] = Counter()
        self._mean_resets = 0

    # ------------------------------------------------------------------ inputs

    @property
    def latency(self) -> float:
        """s: delay of the Δv stream behind the encoder (compensated in its stamps)."""
        return self._differentiator.latency

    @property
    def delta_v_noise_gain(self) -> float:
        """m/s per rad: standard deviation of Δv per unit of white noise on γ, l·‖h‖₂."""
        return self.settings.rod_length * self._differentiator.noise_gain

    def add_encoder(self, stamp: float, pendulum_angle: float) -> bool:
        """Feed one encoder sample.

        Args:
            stamp: s, capture time.
            pendulum_angle: γ, rad.

        Returns:
            Whether the sample was accepted (else it was counted as dropped).
        """
        sample = self._floats('encoder', stamp, pendulum_angle)
        if sample is None or not self._screen('encoder', sample[0], math.isfinite(sample[1])):
            return False
        stamp, pendulum_angle = sample
        self._encoder.append(stamp, pendulum_angle)
        self._differentiator.add(stamp, pendulum_angle)
        if self._comparisons:
            self._compare()
        self._advance()
        return True

    def add_load_cell(self, stamp: float, force: float) -> bool:
        """Feed one load-cell sample.

        Args:
            stamp: s, capture time.
            force: N, along the cell's axis, > 0 in the thrust direction (raw: the
                estimator subtracts ``load_cell_offset`` and the tare).

        Returns:
            Whether the sample was accepted.
        """
        sample = self._floats('load_cell', stamp, force)
        if sample is None or not self._screen('load_cell', sample[0], math.isfinite(sample[1])):
            return False
        stamp, force = sample
        if self._tare is None:
            if self._tare_start is None:
                self._tare_start = stamp
            if stamp < self._tare_start + self.settings.tare_duration:
                self._tare_readings.append(force)
            else:
                readings = np.array(self._tare_readings)
                self._tare = float(readings.mean()) if readings.size else 0.0
                if readings.size:
                    self._zeros.append(LoadCellZero(
                        self._tare_start + 0.5 * self.settings.tare_duration, 0.0,
                        zero_standard_uncertainty(readings)))
                self._tare_readings = []
        if not self._oscillatory:   # the pendulum's thrust is from γ: the cell is unused
            self._load_cell.append(stamp, force)
            self._advance()
        return True

    def add_load_cell_zero(self, stamp: float, residual: float, uncertainty: float) -> bool:
        """Feed a zero of the load cell read with the motor off (a tare, or the check after
        the run; bifr_msgs/LoadCellZero).

        A zero after the cycles of the current mean completes the tare protocol: the mean
        is corrected linearly for the drift between the zero before and this one, and the
        corrected estimate is queued at once.

        Args:
            stamp: s, middle of the window of readings at rest.
            residual: N, mean of the readings as published after this zero (0 after a
                tare; the drift since the tare for a check).
            uncertainty: N, standard uncertainty of that mean.

        Returns:
            Whether the zero was accepted (finite numbers, u >= 0, stamps in order).
        """
        try:
            stamp, residual, uncertainty = float(stamp), float(residual), float(uncertainty)
        except (TypeError, ValueError):
            return False
        if not (math.isfinite(stamp) and math.isfinite(residual) and math.isfinite(uncertainty)
                and uncertainty >= 0.0) or (self._zeros and stamp <= self._zeros[-1].time):
            return False
        frame = self.settings.load_cell_offset + (self._tare or 0.0)
        self._zeros.append(LoadCellZero(stamp, residual - frame, uncertainty))
        accumulator = self._accumulator
        if not self._oscillatory and accumulator.count and stamp >= accumulator.end_time:
            self._means_out.append(accumulator.estimate(
                self._stroboscope_at(accumulator.end_time), self._zero_correction(),
                self._gap_restarts))
        return True

    def _zero_correction(self) -> ZeroCorrection:
        """The zero correction of the current mean's cycles (fixed test)."""
        accumulator = self._accumulator
        before = next((z for z in reversed(self._zeros) if z.time <= accumulator.start_time),
                      None)
        after = next((z for z in self._zeros if z.time >= accumulator.end_time), None)
        return zero_correction(before, after, accumulator.mean_time,
                               self.settings.load_cell_drift_uncertainty)

    def add_markers(self, stamp: float, ids: Sequence[int] | np.ndarray | None,
                    positions: np.ndarray, visible: Sequence[bool] | np.ndarray) -> bool:
        """Feed one motion-capture frame.

        Args:
            stamp: s, capture time.
            ids: marker ids, shape (k,) (None: 1..6 in order). Missing ids count as
                occluded; unknown or repeated ids make the frame malformed.
            positions: m, tracker frame, shape (k, 3).
            visible: shape (k,); an invisible marker's position is ignored.

        Returns:
            Whether the frame was accepted (its derived γ and φ may still be dropped).
        """
        counters = self._counters['markers']
        frame = self._marker_frame(ids, positions, visible)
        try:
            stamp = float(stamp)
        except (TypeError, ValueError):
            frame = None
        if frame is None:
            counters.drop(DropReason.MALFORMED)
            return False
        if not self._screen('markers', stamp, True):
            return False
        frame_positions, seen = frame
        finite = np.isfinite(frame_positions).all(axis=1)
        for k in range(_MARKER_COUNT):
            if not seen[k]:
                self._marker_occlusions[k] += 1
            elif not finite[k]:
                self._marker_invalid[k] += 1
        usable = seen & finite
        frame_positions[~usable] = np.nan
        pendulum_angle, flapping_angle = marker_angles(frame_positions)
        if self._derive('marker_pendulum_angle', stamp, seen, finite, PENDULUM_MARKERS,
                        float(pendulum_angle)):
            self._comparisons.append((stamp, float(pendulum_angle)))
            self._compare()
        if self._derive('flapping_angle', stamp, seen, finite, FLAPPING_MARKERS,
                        float(flapping_angle)):
            self._flapping.append(stamp, float(flapping_angle))
            maximum = self._segmenter.add(stamp, float(flapping_angle))
            if maximum is not None:
                self._on_maximum(maximum, self._segmenter.epoch)
        self._advance()
        return True

    def add_stroboscope(self, stamp: float, frequency: float) -> bool:
        """Feed one stroboscope reading.

        Args:
            stamp: s, time of the reading.
            frequency: f, Hz (> 0).

        Returns:
            Whether the reading was accepted.
        """
        sample = self._floats('stroboscope', stamp, frequency)
        if sample is None:
            return False
        stamp, frequency = sample
        if math.isfinite(frequency) and frequency <= 0 and math.isfinite(stamp):
            self._counters['stroboscope'].drop(DropReason.OUT_OF_RANGE)
            return False
        if not self._screen('stroboscope', stamp, math.isfinite(frequency)):
            return False
        self._stroboscope.append(stamp, frequency)
        return True

    # ----------------------------------------------------------------- outputs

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
        output = EstimatorOutput(
            delta_v=batch, cycles=tuple(self._cycles_out), mean_thrust=tuple(self._means_out),
            diagnostics=self.diagnostics(self._data_time if now is None else float(now)))
        self._cycles_out.clear()
        self._means_out.clear()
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
        s = self.settings
        streams: dict[str, StreamStatus] = {}
        warnings: list[str] = []
        for name, counters in self._counters.items():
            age = now - counters.last_stamp if counters.accepted else math.inf
            timeout = s.stroboscope_timeout if name == 'stroboscope' else s.staleness_timeout
            required = name in self._required
            status = StreamStatus(accepted=counters.accepted, dropped=dict(counters.dropped),
                                  gaps=counters.gaps, last_stamp=counters.last_stamp,
                                  age=age, stale=age > timeout, required=required,
                                  backward_run=counters.backward_run)
            streams[name] = status
            if status.clock_went_back:
                warnings.append(f'{name}: {counters.backward_run} stamps in a row older than '
                                f'{counters.last_stamp:.3f} s: its clock went back; restart '
                                'the estimator')
            elif status.stale and (required or name == 'stroboscope'):
                warnings.append(f'{name}: no sample yet' if not counters.accepted
                                else f'{name}: stale, last sample {age:.3f} s old')
        differences = np.array(self._disagreements)
        rms = float(np.sqrt(np.mean(differences ** 2))) if differences.size else math.nan
        bias = float(np.mean(differences)) if differences.size else math.nan
        if rms > s.angle_disagreement_tolerance:
            warnings.append(f'pendulum angle: markers and encoder disagree by {rms:.4f} rad RMS')
        if abs(self._frequency_disagreement) > s.frequency_disagreement_tolerance:
            warnings.append('flapping frequency: cycles and stroboscope disagree by '
                            f'{100 * self._frequency_disagreement:+.2f} %')
        cycle_frequency = (sum(self._cycle_frequencies) / len(self._cycle_frequencies)
                           if self._cycle_frequencies else math.nan)
        strobe = self._stroboscope.columns[0]
        return DiagnosticsSnapshot(
            time=now, streams=streams, marker_occlusions=tuple(self._marker_occlusions),
            marker_invalid=tuple(self._marker_invalid),
            pendulum_angle_disagreement_rms=rms, pendulum_angle_disagreement_mean=bias,
            pendulum_angle_comparisons=int(differences.size), cycle_frequency=cycle_frequency,
            stroboscope_frequency=strobe[-1] if strobe else math.nan,
            frequency_disagreement=self._frequency_disagreement,
            cycles_completed=self._cycles_completed, cycles_steady=self._cycles_steady,
            cycles_incomplete=self._cycles_incomplete,
            cycles_dropped=dict(self._cycles_dropped), mean_resets=self._mean_resets,
            gap_restarts=self._gap_restarts,
            buffered_samples=sum(len(b) for b in self._buffers()) + len(self._comparisons),
            warnings=tuple(warnings))

    # ----------------------------------------------------------------- intake

    def _floats(self, stream: str, stamp: object, value: object) -> tuple[float, float] | None:
        """(stamp, value) as floats, or None once the sample is counted as malformed."""
        try:
            return float(stamp), float(value)  # type: ignore[arg-type]
        except (TypeError, ValueError):
            self._counters[stream].drop(DropReason.MALFORMED)
            return None

    def _screen(self, stream: str, stamp: float, valid_value: bool) -> bool:
        """Accept or drop a sample by its stamp and value; count either way."""
        counters = self._counters[stream]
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
        counters = self._counters[stream]
        if counters.accepted and stamp - counters.last_stamp > self._max_gap[stream]:
            counters.gaps += 1
        counters.accepted += 1
        counters.last_stamp = stamp
        counters.backward_run = 0
        if stamp > self._data_time and stream != 'stroboscope':
            self._data_time = stamp

    def _derive(self, stream: str, stamp: float, seen: np.ndarray, finite: np.ndarray,
                needed: tuple[int, ...], value: float) -> bool:
        """Count a quantity derived from a marker frame; whether it is usable."""
        counters = self._counters[stream]
        if not all(seen[k] for k in needed):
            counters.drop(DropReason.OCCLUDED)
            return False
        if not all(finite[k] for k in needed) or not math.isfinite(value):
            counters.drop(DropReason.NAN)
            return False
        self._accept(stream, stamp)
        return True

    @staticmethod
    def _marker_frame(ids: Sequence[int] | np.ndarray | None, positions: np.ndarray,
                      visible: Sequence[bool] | np.ndarray
                      ) -> tuple[np.ndarray, np.ndarray] | None:
        """Positions (6, 3) and visibility (6,) ordered by id; None when malformed."""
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
        if count == _MARKER_COUNT and np.array_equal(ids, _STANDARD_IDS):
            return positions, visible.copy()
        if (np.any(ids < 1) or np.any(ids > _MARKER_COUNT)
                or np.unique(ids).size != ids.size):
            return None
        frame = np.full((_MARKER_COUNT, 3), np.nan)
        seen = np.zeros(_MARKER_COUNT, dtype=bool)
        frame[ids - 1] = positions
        seen[ids - 1] = visible
        return frame, seen

    def _compare(self) -> None:
        """Pair marker γ with the encoder's γ at the same stamp, once the encoder is there."""
        encoder = self._encoder
        times = encoder.times
        while self._comparisons and self._comparisons[0][0] <= encoder.last_time:
            stamp, marker_angle = self._comparisons.popleft()
            right = bisect.bisect_left(times, stamp)
            if right < len(times) and times[right] == stamp:
                encoder_angle = encoder.columns[0][right]
            elif 0 < right < len(times) and times[right] - times[right - 1] <= \
                    self.settings.encoder_max_gap:
                t0, t1 = times[right - 1], times[right]
                g0, g1 = encoder.columns[0][right - 1], encoder.columns[0][right]
                encoder_angle = g0 + (g1 - g0) * (stamp - t0) / (t1 - t0)
            else:
                continue
            self._disagreements.append(marker_angle - encoder_angle)
        # A frame the encoder will not reach in time (it stopped) is not compared.
        horizon = self._data_time - self.settings.staleness_timeout
        while self._comparisons and self._comparisons[0][0] < horizon:
            self._comparisons.popleft()

    # ----------------------------------------------------------------- cycles

    def _on_maximum(self, maximum: Maximum, epoch: int) -> None:
        s = self.settings
        time = maximum.time
        last = self._last_maximum.time if self._last_maximum is not None else None
        if last is not None and epoch != self._last_maximum_epoch:
            # φ was interrupted since the last maximum: the cycles in between are lost;
            # their count (from the recent period) keeps the indices on time.
            skipped = max(1, round((time - last) / median(self._periods))) if self._periods \
                else 1
            self._cycles_dropped[CycleDropReason.PHASE_GAP.value] += skipped
            self._next_index += skipped
        elif last is not None:
            period = time - last
            typical = median(self._periods) if len(self._periods) >= 3 else None
            # Every period is remembered, so that a real change of frequency is accepted
            # after a few cycles while a single false maximum is not.
            self._periods.append(period)
            if (1.0 / s.max_frequency <= period <= 1.0 / s.min_frequency
                    and (typical is None
                         or abs(period - typical) <= s.max_period_deviation * typical)):
                self._pending.append((self._next_index, self._last_maximum, time))
            else:
                self._cycles_dropped[CycleDropReason.IRREGULAR_PERIOD.value] += 1
            self._next_index += 1
        self._last_maximum = maximum
        self._last_maximum_epoch = epoch

    def _ready(self, start: Maximum, end: float) -> bool:
        """Whether the cycle from ``start`` to ``end`` (s) has all the data it will get."""
        # The phase origin may still move by up to _ORIGIN_SEARCH of a period.
        end += _ORIGIN_SEARCH * (end - start.time)
        if self._finishing or self._data_time >= end + self.settings.staleness_timeout:
            return True
        if self._oscillatory:
            return self._differentiator.output.last_time >= end
        return self._load_cell.last_time >= end

    def _advance(self) -> None:
        closed = False
        while self._pending and self._ready(*self._pending[0][1:]):
            self._finalize(*self._pending.popleft())
            closed = True
        if closed:
            self._trim()

    def _finalize(self, index: int, maximum: Maximum, end: float) -> None:
        s = self.settings
        start = maximum.time
        period = end - start
        harmonics = s.flapping_harmonics
        times, (values,) = self._flapping.window(start, end)
        inside = (times >= start) & (times <= end)
        if np.count_nonzero(inside) >= 2 * (2 * harmonics + 1):
            coefficients = fit_periodic(times[inside], values[inside], start, period, harmonics)
            # The segmentation's parabola is biased on an asymmetric stroke; its bias on
            # the cycle's fitted (noise-free) stroke at the same samples is subtracted.
            bias = parabola_bias(coefficients, start, period, maximum.sample_times,
                                 _ORIGIN_SEARCH)
            shift = -bias / period if abs(bias) <= _ORIGIN_SEARCH * period else 0.0
            flapping_angle, flapping_rate = evaluate_periodic(coefficients, self._grid + shift,
                                                              period)
            start, end = start + shift * period, end + shift * period
        else:
            flapping_angle = flapping_rate = np.full(self._grid.size, np.nan)
        grid_times = start + self._grid * period
        if self._oscillatory:
            times, (values,) = self._encoder.window(start, end)
            pendulum_angle = interval_mean(times, values, start, end, s.encoder_max_gap)
            times, (_, rates) = self._differentiator.output.window(start, end)
            delta_v = s.rod_length * resample(times, rates, grid_times,
                                              1.5 * s.encoder_sample_period)
            thrust = np.empty(0)
            mean_thrust = math.nan
            complete = math.isfinite(pendulum_angle) and bool(np.all(np.isfinite(delta_v)))
        else:
            zero = math.nan
            if self._tare is not None and self._tare_start is not None \
                    and start >= self._tare_start + s.tare_duration:
                zero = s.load_cell_offset + self._tare
            times, (values,) = self._load_cell.window(start, end)
            mean_thrust = interval_mean(times, values, start, end, s.load_cell_max_gap) - zero
            thrust = resample(times, values, grid_times, s.load_cell_max_gap) - zero
            pendulum_angle = 0.0
            delta_v = np.zeros(self._grid.size)
            complete = math.isfinite(mean_thrust) and bool(np.all(np.isfinite(thrust)))
        complete = complete and bool(np.all(np.isfinite(flapping_angle)))
        frequency = 1.0 / period
        verdict = None
        if complete:
            verdict = self._steady.update(index, frequency, pendulum_angle)
        else:
            self._steady.reset()
            self._cycles_incomplete += 1
            # A hole in a stream: the running mean never joins the cycles on its two sides.
            if self._accumulator.count:
                self._accumulator.reset()
                self._mean_resets += 1
                self._gap_restarts += 1
        steady = verdict is not None and verdict.steady
        self._cycle_frequencies.append(frequency)
        stroboscope = self._stroboscope_at(end)
        if math.isfinite(stroboscope):
            cycle_frequency = sum(self._cycle_frequencies) / len(self._cycle_frequencies)
            self._frequency_disagreement = (cycle_frequency - stroboscope) / stroboscope
        self._cycles_out.append(Cycle(
            index=index, start_time=start, period=period, steady=steady, setup=s.setup,
            robot_model=s.robot_model, mean_pendulum_angle=pendulum_angle,
            mean_thrust=mean_thrust, phase=self._grid.copy(), flapping_angle=flapping_angle,
            flapping_rate=flapping_rate, delta_v=delta_v, thrust=thrust))
        self._cycles_completed += 1
        if not steady:
            return
        assert verdict is not None
        self._cycles_steady += 1
        if not self._accumulator.matches(verdict.window_frequency,
                                         verdict.window_pendulum_angle):
            self._accumulator.reset()
            self._mean_resets += 1
        elif not self._accumulator.follows(index):
            # A gap (a cycle dropped, φ interrupted) is never joined: a new mean starts.
            self._accumulator.reset()
            self._mean_resets += 1
            self._gap_restarts += 1
        cycle_thrust = (float(pendulum_thrust(pendulum_angle, s.robot_mass, s.rod_mass,
                                              s.gravity))
                        if self._oscillatory else mean_thrust)
        self._accumulator.add(index, end, period, pendulum_angle, cycle_thrust)
        self._means_out.append(self._accumulator.estimate(
            stroboscope, None if self._oscillatory else self._zero_correction(),
            self._gap_restarts))

    def _stroboscope_at(self, time: float) -> float:
        """The last reading stamped at or before ``time`` and not older than its timeout."""
        times = self._stroboscope.times
        k = bisect.bisect_right(times, time) - 1
        if k < 0 or time - times[k] > self.settings.stroboscope_timeout:
            return math.nan
        return self._stroboscope.columns[0][k]

    def _trim(self) -> None:
        """Forget samples no cycle, comparison or interpolation can still need."""
        if not math.isfinite(self._data_time):
            return
        s = self.settings
        needed = self._data_time - s.staleness_timeout
        if self._pending:
            needed = min(needed, self._pending[0][1].time)
        if self._last_maximum is not None:
            needed = min(needed, self._last_maximum.time)
        # Never keep more than a longest cycle plus the wait for a lagging stream.
        floor = self._data_time - (2.0 / s.min_frequency + s.staleness_timeout)
        keep_from = max(needed, floor) - _TRIM_MARGIN
        for buffer in self._buffers():
            buffer.trim(keep_from - (s.stroboscope_timeout if buffer is self._stroboscope
                                     else 0.0))

    def _buffers(self) -> tuple[SampleBuffer, ...]:
        return (self._encoder, self._differentiator.output, self._load_cell, self._flapping,
                self._stroboscope)
