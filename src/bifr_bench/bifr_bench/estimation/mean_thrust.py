"""Running mean thrust, thrust coefficient and their standard errors across cycles.

Oscillatory test (the paper's moment balance about the hinge):
    T̄ = (m + m_r/2)·g·sin γ₀, with γ₀ the mean over the steady cycles of their mean γ.
Fixed test:
    T̄ = the mean over the steady cycles of their (tare-corrected) mean load-cell force.
Both: f̄ = N / Σ τ_k (the frequency of the cycle periods), C_T = C(T̄, f̄) with the
caller's normalization C. The standard errors are across cycles: s/√N of the per-cycle
thrust T_k (oscillatory: (m + m_r/2)·g·sin γ̄_k) and of the per-cycle C(T_k, f_k). The
uncertainty budget (bifr_bench.estimation.uncertainty) adds the correlation between
neighbouring cycles, the constants and, in the fixed test, the load cell's zero.
"""

from __future__ import annotations

import math

import numpy as np

from bifr_bench.estimation.results import MeanThrustEstimate
from bifr_bench.estimation.settings import EstimatorSettings
from bifr_bench.estimation.uncertainty import (
    ZeroCorrection,
    budget_total,
    correlated_standard_error,
    zero_correction,
)


def pendulum_thrust(pendulum_angle: np.ndarray | float, robot_mass: float, rod_mass: float,
                    gravity: float) -> np.ndarray | float:
    """Mean thrust of the oscillatory test, T = (m + m_r/2)·g·sin γ, N.

    Args:
        pendulum_angle: γ (the mean angle γ₀), rad, any shape.
        robot_mass: m, kg.
        rod_mass: m_r, kg.
        gravity: g, m/s².
    """
    return (robot_mass + 0.5 * rod_mass) * gravity * np.sin(pendulum_angle)


class RunningStatistics:
    """Mean and standard error of a growing sample (Welford's update, numerically stable)."""

    def __init__(self) -> None:
        self.reset()

    def reset(self) -> None:
        """Forget every value."""
        self.count = 0
        self.mean = math.nan
        self._m2 = 0.0

    def add(self, value: float) -> None:
        """Add one value."""
        self.count += 1
        if self.count == 1:
            self.mean, self._m2 = value, 0.0
            return
        delta = value - self.mean
        self.mean += delta / self.count
        self._m2 += delta * (value - self.mean)

    @property
    def variance(self) -> float:
        """Sample variance (ddof = 1); NaN below two values."""
        return self._m2 / (self.count - 1) if self.count >= 2 else math.nan

    @property
    def standard_error(self) -> float:
        """s/√N; NaN below two values."""
        return math.sqrt(self.variance / self.count) if self.count >= 2 else math.nan


class MeanThrustAccumulator:
    """The steady cycles of the current operating point, and the estimate they give.

    Args:
        settings: the estimator's settings (setup, masses, normalization, tolerances,
            the uncertainties of the constants).
    """

    def __init__(self, settings: EstimatorSettings):
        self.settings = settings
        self.period = RunningStatistics()
        self.pendulum_angle = RunningStatistics()
        self.thrust = RunningStatistics()
        self.thrust_coefficient = RunningStatistics()
        self._periods: list[float] = []
        self._thrusts: list[float] = []
        self._mid_times: list[float] = []
        self.first_cycle_index = -1
        self.last_cycle_index = -1
        self.start_time = math.nan
        self.end_time = math.nan

    @property
    def count(self) -> int:
        """Steady cycles in the mean."""
        return self.period.count

    def reset(self) -> None:
        """Start a new mean (the operating point changed, or a gap interrupted the cycles)."""
        for statistics in (self.period, self.pendulum_angle, self.thrust,
                           self.thrust_coefficient):
            statistics.reset()
        self._periods.clear()
        self._thrusts.clear()
        self._mid_times.clear()
        self.first_cycle_index = -1
        self.last_cycle_index = -1
        self.start_time = math.nan
        self.end_time = math.nan

    def follows(self, cycle_index: int) -> bool:
        """Whether a cycle continues the mean without a gap (or the mean is empty)."""
        return self.count == 0 or cycle_index == self.last_cycle_index + 1

    def matches(self, frequency: float, pendulum_angle: float) -> bool:
        """Whether a steady window (its mean f and γ̄) belongs to the accumulated point.

        Args:
            frequency: Hz.
            pendulum_angle: rad (ignored in the fixed test).
        """
        if self.count == 0:
            return True
        settings = self.settings
        mean_frequency = 1.0 / self.period.mean
        if abs(frequency - mean_frequency) > settings.steady_frequency_tolerance * mean_frequency:
            return False
        if settings.setup == 'oscillatory':
            change = abs(pendulum_angle - self.pendulum_angle.mean)
            return change <= settings.steady_angle_tolerance
        return True

    def add(self, cycle_index: int, end_time: float, period: float, pendulum_angle: float,
            thrust: float) -> None:
        """Add one steady cycle.

        Args:
            cycle_index: its index.
            end_time: s, its end.
            period: τ, s.
            pendulum_angle: rad, its mean γ (0 in the fixed test).
            thrust: N, its T_k (fixed test: before the zero's drift correction).
        """
        frequency = 1.0 / period
        if self.count == 0:
            self.first_cycle_index = cycle_index
            self.start_time = end_time - period
        self.period.add(period)
        self.pendulum_angle.add(pendulum_angle)
        self.thrust.add(thrust)
        self.thrust_coefficient.add(float(self.settings.thrust_coefficient(thrust, frequency)))
        self._periods.append(period)
        self._thrusts.append(thrust)
        self._mid_times.append(end_time - 0.5 * period)
        self.last_cycle_index = cycle_index
        self.end_time = end_time

    @property
    def mean_time(self) -> float:
        """s: mean of the cycles' mid times (where a linear zero correction is taken)."""
        return sum(self._mid_times) / len(self._mid_times) if self._mid_times else math.nan

    def estimate(self, stroboscope_frequency: float, zero: ZeroCorrection | None = None,
                 gap_restarts: int = 0) -> MeanThrustEstimate:
        """The running estimate over the cycles added so far (at least one).

        Args:
            stroboscope_frequency: Hz, the last reading at the last cycle's end (NaN: none).
            zero: fixed test: the load-cell zero correction of these cycles.
            gap_restarts: restarts of the mean after a gap since the estimator started.
        """
        if self.count == 0:
            raise ValueError('no steady cycle yet')
        s = self.settings
        frequency = 1.0 / self.period.mean
        total_time = sum(self._periods)
        # Στ is the distance between the first and last boundaries: the boundaries' jitter
        # enters once, not per cycle (the period scatter s_τ bounds it, ≈ √2 σ_boundary).
        frequency_u = (frequency * math.sqrt(self.period.variance) / total_time
                       if self.count >= 2 else math.nan)
        values = np.array(self._thrusts)
        correction = None
        if s.setup != 'oscillatory':
            correction = zero if zero is not None else zero_correction(
                None, None, self.mean_time, s.load_cell_drift_uncertainty)
            if correction.drift_corrected:
                # The measured drift is not cycle-to-cycle scatter: taken out of the T_k,
                # it would otherwise count as a correlation (a trend).
                values = values - correction.drift_rate * (np.array(self._mid_times)
                                                           - self.mean_time)
        statistical = correlated_standard_error(values)
        terms: dict[str, float] = {'statistical': statistical}
        if s.setup == 'oscillatory':
            gamma_0 = self.pendulum_angle.mean
            thrust = float(pendulum_thrust(gamma_0, s.robot_mass, s.rod_mass, s.gravity))
            weight = s.effective_mass * s.gravity
            sin_g, cos_g = math.sin(gamma_0), math.cos(gamma_0)
            samples = total_time / s.encoder_sample_period
            terms.update({
                'robot_mass': s.gravity * sin_g * s.robot_mass_uncertainty,
                'rod_mass': 0.5 * s.gravity * sin_g * s.rod_mass_uncertainty,
                'gravity': s.effective_mass * sin_g * s.gravity_uncertainty,
                'pendulum_zero': weight * cos_g * s.pendulum_zero_uncertainty,
                'encoder_quantization': weight * cos_g * s.encoder_resolution
                / math.sqrt(12.0 * samples)})
        else:
            assert correction is not None
            gamma_0 = 0.0
            thrust = self.thrust.mean - correction.correction
            terms.update({'zero': correction.zero_uncertainty,
                          'drift': correction.drift_uncertainty})
        total = budget_total(terms)
        coefficient = float(s.thrust_coefficient(thrust, frequency))
        relative_f = 2.0 * frequency_u / frequency
        relative_stat = math.hypot(statistical / thrust, relative_f) if thrust else math.nan
        relative_total = (math.sqrt((total / thrust) ** 2 + relative_f ** 2
                                    + s.normalization_uncertainty ** 2)
                          if thrust else math.nan)
        return MeanThrustEstimate(
            stamp=self.end_time,
            setup=s.setup,
            robot_model=s.robot_model,
            flapping_frequency=frequency,
            stroboscope_frequency=stroboscope_frequency,
            thrust=thrust,
            thrust_standard_error=self.thrust.standard_error,
            thrust_coefficient=coefficient,
            thrust_coefficient_standard_error=self.thrust_coefficient.standard_error,
            cycle_count=self.count,
            last_cycle_index=self.last_cycle_index,
            mean_pendulum_angle=gamma_0,
            thrust_uncertainty=total,
            thrust_statistical_uncertainty=statistical,
            thrust_coefficient_uncertainty=abs(coefficient) * relative_total,
            thrust_coefficient_statistical_uncertainty=abs(coefficient) * relative_stat,
            flapping_frequency_uncertainty=frequency_u,
            budget=tuple(terms.items()),
            first_cycle_index=self.first_cycle_index,
            start_time=self.start_time,
            gap_restarts=gap_restarts,
            zero=correction,
        )
