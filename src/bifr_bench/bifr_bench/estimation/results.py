"""What the estimator produces: Δv batches, cycles, running mean thrust (plain data)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bifr_bench.estimation.diagnostics import DiagnosticsSnapshot
from bifr_bench.estimation.uncertainty import ZeroCorrection


@dataclass(frozen=True)
class DeltaVBatch:
    """Consecutive samples of the vibration-velocity stream (bifr_msgs/VibrationVelocity).

    Attributes:
        time: s, sample times (latency already compensated), shape (k,).
        pendulum_angle: γ, rad: the differentiator's smoothed angle, shape (k,).
        delta_v: Δv = l·γ̇, m/s, > 0 when γ increases, shape (k,).
        latency: s: the differentiator's delay: a sample for time t is emitted once
            the encoder has delivered t + latency.
    """

    time: np.ndarray
    pendulum_angle: np.ndarray
    delta_v: np.ndarray
    latency: float

    def __len__(self) -> int:
        return int(self.time.size)


@dataclass(frozen=True)
class Cycle:
    """One flapping cycle, from a maximum of φ to the next (bifr_msgs/CycleKinematics).

    Attributes:
        index: 0, 1, 2, … counted from the estimator's start (dropped cycles included).
        start_time: s, the maximum of φ at t/τ = 0 (the start of the down-stroke).
        period: τ, s.
        steady: the bench had settled and the cycle is complete; only steady cycles
            enter the means.
        setup: ``'fixed'`` | ``'oscillatory'``.
        robot_model: ``'A'`` | ``'B'``.
        mean_pendulum_angle: rad: mean encoder γ over the cycle (0 in the fixed test;
            NaN when the encoder did not cover it).
        mean_thrust: N: mean tare-corrected load-cell force over the cycle (NaN in the
            oscillatory test or when the load cell did not cover it).
        phase: t/τ = k/n, k = 0..n−1, shape (n,).
        flapping_angle: φ, rad, shape (n,).
        flapping_rate: φ̇, rad/s, shape (n,).
        delta_v: Δv, m/s, shape (n,) (zeros in the fixed test; NaN where not covered).
        thrust: load-cell thrust, N, shape (n,) (fixed test) or (0,) (oscillatory test).
        hinge_delta_v: m/s, l·γ̇ from the hinge encoder on the grid, shape (n,), when
            ``delta_v`` is the robot's from the markers (a compliant mount; the difference
            is the mount's part); None when the two are the same (rigid mount, fixed test).
    """

    index: int
    start_time: float
    period: float
    steady: bool
    setup: str
    robot_model: str
    mean_pendulum_angle: float
    mean_thrust: float
    phase: np.ndarray
    flapping_angle: np.ndarray
    flapping_rate: np.ndarray
    delta_v: np.ndarray
    thrust: np.ndarray
    hinge_delta_v: np.ndarray | None = None

    @property
    def frequency(self) -> float:
        """Hz: 1/τ."""
        return 1.0 / self.period

    @property
    def end_time(self) -> float:
        """s: start of the next cycle."""
        return self.start_time + self.period


@dataclass(frozen=True)
class MeanThrustEstimate:
    """Running mean thrust and C_T over the steady cycles so far (bifr_msgs/MeanThrust).

    Attributes:
        stamp: s, end time of the last cycle included.
        setup, robot_model: as the settings.
        flapping_frequency: f, Hz: from the cycle periods, N/Στ.
        stroboscope_frequency: Hz: last reading at the last cycle's end (NaN if none).
        thrust: T̄, N.
        thrust_standard_error: N, across cycles (NaN below 2 cycles).
        thrust_coefficient: C_T = C(T̄, f), 1.
        thrust_coefficient_standard_error: 1, across cycles (NaN below 2 cycles).
        cycle_count: steady cycles in the mean.
        last_cycle_index: index of the last cycle included.
        mean_pendulum_angle: γ₀, rad (0 in the fixed test).
        thrust_uncertainty: u_c(T̄), N: combined standard uncertainty (k = 1), the
            quadrature sum of ``budget``.
        thrust_statistical_uncertainty: N: its statistical part (cycle to cycle, corrected
            for the correlation of neighbouring cycles).
        thrust_coefficient_uncertainty: u_c(C_T), 1: T̄'s budget, the frequency and the
            normalization's geometry (ρ, R, Φ, S).
        thrust_coefficient_statistical_uncertainty: 1: from T̄'s and f's statistical parts.
        flapping_frequency_uncertainty: u(f), Hz, statistical (the cycle boundaries).
        budget: (term, N) pairs of T̄'s uncertainty budget (docs/estimator.md).
        first_cycle_index: index of the first cycle included.
        start_time: s, start of the first cycle included.
        gap_restarts: how often the mean restarted after a gap in the cycles (a sensor
            gap, a dropped cycle) since the estimator started: the mean never spans one.
        zero: fixed test: the load cell's zeros and the drift correction applied (None in
            the oscillatory test).
    """

    stamp: float
    setup: str
    robot_model: str
    flapping_frequency: float
    stroboscope_frequency: float
    thrust: float
    thrust_standard_error: float
    thrust_coefficient: float
    thrust_coefficient_standard_error: float
    cycle_count: int
    last_cycle_index: int
    mean_pendulum_angle: float
    thrust_uncertainty: float = float('nan')
    thrust_statistical_uncertainty: float = float('nan')
    thrust_coefficient_uncertainty: float = float('nan')
    thrust_coefficient_statistical_uncertainty: float = float('nan')
    flapping_frequency_uncertainty: float = float('nan')
    budget: tuple[tuple[str, float], ...] = ()
    first_cycle_index: int = -1
    start_time: float = float('nan')
    gap_restarts: int = 0
    zero: ZeroCorrection | None = None


@dataclass(frozen=True)
class EstimatorOutput:
    """What became available since the previous ``poll``.

    Attributes:
        delta_v: the new Δv samples (None when there are none).
        cycles: the cycles completed, in index order.
        mean_thrust: one running estimate per steady cycle added, in order.
        diagnostics: counters and stream health at the poll's time.
    """

    delta_v: DeltaVBatch | None
    cycles: tuple[Cycle, ...]
    mean_thrust: tuple[MeanThrustEstimate, ...]
    diagnostics: DiagnosticsSnapshot
