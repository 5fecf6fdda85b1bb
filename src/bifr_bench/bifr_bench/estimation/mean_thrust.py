"""Running mean thrust, thrust coefficient and their standard errors across cycles.

Oscillatory test (the paper's moment balance about the hinge):
    T̄ = (m + m_r/2)·g·sin γ₀, with γ₀ the mean over the steady cycles of their mean γ.
Fixed test:
    T̄ = the mean over the steady cycles of their (tare-corrected) mean load-cell force.
Both: f̄ = N / Σ τ_k (the frequency of the cycle periods), C_T = C(T̄, f̄) with the
caller's normalization C. The standard errors are across cycles: s/√N of the per-cycle
thrust T_k (oscillatory: (m + m_r/2)·g·sin γ̄_k) and of the per-cycle C(T_k, f_k).
"""

from __future__ import annotations

import math

import numpy as np

from bifr_bench.estimation.results import MeanThrustEstimate
from bifr_bench.estimation.settings import EstimatorSettings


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
        settings: the estimator's settings (setup, masses, normalization, tolerances).
    """

    def __init__(self, settings: EstimatorSettings):
        self.settings = settings
        self.period = RunningStatistics()
        self.pendulum_angle = RunningStatistics()
        self.thrust = RunningStatistics()
        self.thrust_coefficient = RunningStatistics()
        self.last_cycle_index = -1
        self.end_time = math.nan

    @property
    def count(self) -> int:
        """Steady cycles in the mean."""
        return self.period.count

    def reset(self) -> None:
        """Start a new mean (the operating point changed)."""
        for statistics in (self.period, self.pendulum_angle, self.thrust,
                           self.thrust_coefficient):
            statistics.reset()
        self.last_cycle_index = -1
        self.end_time = math.nan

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
            thrust: N, its T_k.
        """
        frequency = 1.0 / period
        self.period.add(period)
        self.pendulum_angle.add(pendulum_angle)
        self.thrust.add(thrust)
        self.thrust_coefficient.add(float(self.settings.thrust_coefficient(thrust, frequency)))
        self.last_cycle_index = cycle_index
        self.end_time = end_time

    def estimate(self, stroboscope_frequency: float) -> MeanThrustEstimate:
        """The running estimate over the cycles added so far (at least one).

        Args:
            stroboscope_frequency: Hz, the last reading at the last cycle's end (NaN: none).
        """
        if self.count == 0:
            raise ValueError('no steady cycle yet')
        settings = self.settings
        frequency = 1.0 / self.period.mean
        if settings.setup == 'oscillatory':
            gamma_0 = self.pendulum_angle.mean
            thrust = float(pendulum_thrust(gamma_0, settings.robot_mass, settings.rod_mass,
                                           settings.gravity))
        else:
            gamma_0 = 0.0
            thrust = self.thrust.mean
        return MeanThrustEstimate(
            stamp=self.end_time,
            setup=settings.setup,
            robot_model=settings.robot_model,
            flapping_frequency=frequency,
            stroboscope_frequency=stroboscope_frequency,
            thrust=thrust,
            thrust_standard_error=self.thrust.standard_error,
            thrust_coefficient=float(settings.thrust_coefficient(thrust, frequency)),
            thrust_coefficient_standard_error=self.thrust_coefficient.standard_error,
            cycle_count=self.count,
            last_cycle_index=self.last_cycle_index,
            mean_pendulum_angle=gamma_0,
        )
