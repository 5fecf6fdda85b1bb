"""Closing a cycle: its φ profile, the setup's signals, the steady rule and the mean.

A cycle accepted by the period gate (:class:`~bifr_bench.estimation.cycles.PeriodGate`)
is closed once it has all the data it will get: φ is fitted with a Fourier series over
the cycle (its phase origin corrected for the segmentation parabola's bias), the setup
(:mod:`bifr_bench.estimation.setups`) gives γ̄, Δv or the load-cell thrust, the steady
rule judges the cycle, and a steady one joins the running mean unless the operating point
changed or a gap separates it from the mean's last cycle (a new mean starts).
"""

from __future__ import annotations

import bisect
import math

import numpy as np

from bifr_bench.estimation.cross_checks import CrossChecks
from bifr_bench.estimation.cycles import (
    Maximum,
    PendingCycle,
    evaluate_periodic,
    fit_periodic,
    parabola_bias,
    phase_grid,
)
from bifr_bench.estimation.mean_thrust import MeanThrustAccumulator
from bifr_bench.estimation.results import Cycle, MeanThrustEstimate
from bifr_bench.estimation.settings import EstimatorSettings
from bifr_bench.estimation.setups import Setup
from bifr_bench.estimation.signals import SampleBuffer
from bifr_bench.estimation.steady import SteadyStateDetector

#: Largest correction of the phase origin by the cycle's Fourier fit, cycles.
ORIGIN_SEARCH = 0.05


def reading_at(buffer: SampleBuffer, time: float, timeout: float) -> float:
    """The last reading stamped at or before ``time`` (s) and not older than ``timeout``
    (s); NaN when there is none."""
    times = buffer.times
    k = bisect.bisect_right(times, time) - 1
    if k < 0 or time - times[k] > timeout:
        return math.nan
    return buffer.columns[0][k]


class CycleCloser:
    """Turns accepted cycles into ``Cycle`` results and running mean estimates.

    Args:
        settings: the estimator's settings.
        setup: the setup's strategy.
        flapping: the markers' φ samples.
        stroboscope: the stroboscope's readings.
        checks: the cross-checks (told every cycle's frequency).

    Attributes:
        cycles: closed cycles not yet handed out.
        means: mean thrust estimates not yet handed out.
        counts: cycles completed, steady and incomplete; mean resets and gap restarts.
    """

    def __init__(self, settings: EstimatorSettings, setup: Setup, flapping: SampleBuffer,
                 stroboscope: SampleBuffer, checks: CrossChecks):
        s = settings
        self.settings = settings
        self.setup = setup
        self._flapping = flapping
        self._stroboscope = stroboscope
        self._checks = checks
        self._grid = phase_grid(s.phase_grid_size)
        self._steady = SteadyStateDetector(s.steady_cycles, setup.steady_angle_tolerance,
                                           s.steady_frequency_tolerance)
        self.accumulator = MeanThrustAccumulator(s)
        self.cycles: list[Cycle] = []
        self.means: list[MeanThrustEstimate] = []
        self.counts = {'completed': 0, 'steady': 0, 'incomplete': 0, 'mean_resets': 0,
                       'gap_restarts': 0}
        # m/s, RMS over the last complete cycle of the robot's Δv and of its bending part
        # (markers − encoder; NaN while Δv is the encoder's, on a rigid mount).
        self.delta_v_rms = math.nan
        self.bending_rms = math.nan

    def stroboscope_at(self, time: float) -> float:
        """Hz: the stroboscope's reading valid at ``time`` (s), NaN if none."""
        return reading_at(self._stroboscope, time, self.settings.stroboscope_timeout)

    def on_zero(self, stamp: float) -> None:
        """A zero read at ``stamp`` (s): after the mean's cycles it completes the tare
        protocol, and the drift-corrected estimate is queued at once (fixed test)."""
        accumulator = self.accumulator
        if accumulator.count and stamp >= accumulator.end_time:
            zero = self.setup.zero_correction(accumulator)
            if zero is not None:
                self.means.append(accumulator.estimate(
                    self.stroboscope_at(accumulator.end_time), zero,
                    self.counts['gap_restarts']))

    def _flapping_profile(self, maximum: Maximum, end: float
                          ) -> tuple[float, float, np.ndarray, np.ndarray]:
        """(start s, end s, φ, φ̇ on the grid) of a cycle, its origin corrected."""
        start = maximum.time
        period = end - start
        harmonics = self.settings.flapping_harmonics
        times, (values,) = self._flapping.window(start, end)
        inside = (times >= start) & (times <= end)
        if np.count_nonzero(inside) < 2 * (2 * harmonics + 1):
            nan = np.full(self._grid.size, np.nan)
            return start, end, nan, nan
        coefficients = fit_periodic(times[inside], values[inside], start, period, harmonics)
        # The segmentation's parabola is biased on an asymmetric stroke; its bias on the
        # cycle's fitted (noise-free) stroke at the same samples is subtracted.
        bias = parabola_bias(coefficients, start, period, maximum.sample_times, ORIGIN_SEARCH)
        shift = -bias / period if abs(bias) <= ORIGIN_SEARCH * period else 0.0
        flapping_angle, flapping_rate = evaluate_periodic(coefficients, self._grid + shift,
                                                          period)
        return start + shift * period, end + shift * period, flapping_angle, flapping_rate

    def close(self, cycle: PendingCycle) -> None:
        """Close one cycle whose data are all there."""
        s = self.settings
        counts = self.counts
        index = cycle.index
        period = cycle.end - cycle.start.time
        start, end, flapping_angle, flapping_rate = self._flapping_profile(cycle.start,
                                                                           cycle.end)
        signals = self.setup.signals(start, end, start + self._grid * period)
        complete = signals.complete and bool(np.all(np.isfinite(flapping_angle)))
        if complete and s.setup == 'oscillatory':
            self.delta_v_rms = float(np.sqrt(np.mean(signals.delta_v ** 2)))
            if signals.hinge_delta_v.size:
                self.bending_rms = float(np.sqrt(np.mean(
                    (signals.delta_v - signals.hinge_delta_v) ** 2)))
        frequency = 1.0 / period
        verdict = None
        if complete:
            verdict = self._steady.update(index, frequency, signals.pendulum_angle)
        else:
            self._steady.reset()
            counts['incomplete'] += 1
            # A hole in a stream: the running mean never joins the cycles on its two sides.
            if self.accumulator.count:
                self._restart_mean(gap=True)
        steady = verdict is not None and verdict.steady
        stroboscope = self.stroboscope_at(end)
        self._checks.add_cycle(frequency, stroboscope)
        self.cycles.append(Cycle(
            index=index, start_time=start, period=period, steady=steady, setup=s.setup,
            robot_model=s.robot_model, mean_pendulum_angle=signals.pendulum_angle,
            mean_thrust=signals.mean_thrust, phase=self._grid.copy(),
            flapping_angle=flapping_angle, flapping_rate=flapping_rate,
            delta_v=signals.delta_v, thrust=signals.thrust,
            hinge_delta_v=signals.hinge_delta_v if signals.hinge_delta_v.size else None))
        counts['completed'] += 1
        if not steady:
            return
        assert verdict is not None
        counts['steady'] += 1
        accumulator = self.accumulator
        if not accumulator.matches(verdict.window_frequency, verdict.window_pendulum_angle):
            self._restart_mean(gap=False)
        elif not accumulator.follows(index):
            # A gap (a cycle dropped, φ interrupted) is never joined: a new mean starts.
            self._restart_mean(gap=True)
        accumulator.add(index, end, period, signals.pendulum_angle,
                        self.setup.cycle_thrust(signals))
        self.means.append(accumulator.estimate(
            stroboscope, self.setup.zero_correction(accumulator), counts['gap_restarts']))

    def _restart_mean(self, gap: bool) -> None:
        """Start a new running mean (``gap``: because of a hole in the cycles)."""
        self.accumulator.reset()
        self.counts['mean_resets'] += 1
        if gap:
            self.counts['gap_restarts'] += 1

