"""Induced inflow of the flapping wings (``aerodynamics.inflow: momentum``).

The paper's quasi-steady model lets every section move through still air. The wings,
though, work in the jet they make. Rankine–Froude momentum theory of an actuator disc
(the swept area A_d of the wings, as in Ellington 1984, "The aerodynamics of hovering
insect flight. V. A vortex theory") estimates the mean induced velocity v_i of that jet
at the disc from the mean thrust:

    T̄ = 2ρA_d·v_i·(v_i + V̄),      A_d = N·½ΦR²,

with V̄ the mean velocity of the robot along its thrust (the cycle mean of Δv, 0 on the
pendulum's periodic vibration and on the fixed mount). The air at the disc moves at v_i
against the thrust direction e, so the velocity of every section through the air along e
is Δv + v_i: the inflow enters the model exactly where Δv does (the circulatory, rotational
and added-mass terms; :meth:`~bifr_model.aerodynamics.ThrustTerms.with_inflow`), and
T̄(v_i) is the cycle mean of the model's thrust with Δv + v_i.

ASSUMPTIONS: the inflow is uniform over the disc and steady over a cycle (the mean wake,
no periodic or spanwise variation, no wake contraction or swirl); A_d is the area the
wings sweep (each wing a sector of angle Φ and radius R); no correction for the pulsed,
partial disc of a flapping stroke (Ellington's κ ≈ 1.1–1.2 is not applied); the
momentum balance holds for climb and weak descent (V̄ > −v_i), not in the vortex-ring
state; a disc with T̄ ≤ 0 at v_i = 0 has no wake (v_i = 0).

``inflow: dynamic`` gives the disc the apparent mass of the air it accelerates, as the
uniform mode of the dynamic-inflow models of rotors (Pitt & Peters 1981; Peters, Boyd &
He 1989): m_d·v̇_i = T(t) − 2ρA_d·v_i·|v_i + Δv(t)|, m_d = (8/3)ρR_d³ the apparent mass of
an impermeable circular disc of the same area (R_d = √(A_d/π); ASSUMPTION: the flapping
disc, sectors of a circle, acts as that circle). Linearised about the steady inflow v̄ at
a fixed thrust, the inflow follows a step of thrust with the time constant
τ_i = m_d/(4ρA_d v̄) (:func:`time_constant`; ≈ 0.04 s for both robots, a quarter of a
6 Hz cycle), so it follows the periodic thrust in part and the body's motion through the
momentum flux. The periodic solution over a cycle on the uniform grid (spectral time
derivative) is found by Newton's method from the momentum solution; every iteration
reports, and no convergence in 50 iterations raises
:class:`~bifr_model.errors.ConvergenceError`. The thrust includes the wings' added mass
M_a·(Δv̇ + v̇_i).

The momentum equations are solved per cycle by Brent's method on
g(v) = T̄(v) − 2ρA_d·v(v + V̄), bracketed by v = 0 (g = T̄(0) > 0) and the momentum
inflow of the still-air thrust (where g ≤ 0 as the thrust falls with inflow; the bracket
is widened if not); the iterations are reported, and a failure raises
:class:`~bifr_model.errors.ConvergenceError`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import brentq

from .aerodynamics import ThrustTerms
from .config import RobotConfig
from .errors import ConvergenceError

_MAX_WIDENINGS = 60


def disc_area(robot: RobotConfig) -> float:
    """A_d = N·½ΦR² (m²), the area swept by the N wings (stroke Φ, wing length R)."""
    return robot.wing_count * 0.5 * robot.stroke_amplitude * robot.wing_length ** 2


@dataclass(frozen=True)
class InflowSolution:
    """The momentum inflow of one cycle.

    Attributes:
        velocity: v_i (m/s), ≥ 0, along −e (against the thrust).
        mean_thrust: T̄ at the solution (N).
        climb: V̄, the cycle mean of Δv (m/s).
        disc_area: A_d (m²).
        iterations: function evaluations of the root finder (0: no thrust, no wake).
    """

    velocity: float
    mean_thrust: float
    climb: float
    disc_area: float
    iterations: int


def momentum_inflow(terms: ThrustTerms, air_density: float, area: float,
                    delta_v: ArrayLike = 0.0, delta_v_rate: ArrayLike = 0.0,
                    tolerance: float = 1e-14) -> InflowSolution:
    """Solve T̄(v_i) = 2ρA_d v_i(v_i + V̄) over one cycle on a uniform grid.

    Args:
        terms: the cycle's thrust terms in still air (no inflow), shape (n_t,) on t/τ = k/n.
        air_density: ρ (kg/m³), > 0.
        area: A_d (m²), > 0.
        delta_v: Δv (m/s) on the grid, shape () or (n_t,).
        delta_v_rate: Δv̇ (m/s²) on the grid.
        tolerance: absolute tolerance of v_i (m/s).

    Raises:
        ConvergenceError: no bracket of the root, or the root finder did not converge.
    """
    dv = np.asarray(delta_v, dtype=float)
    climb = float(np.mean(dv)) if dv.ndim else float(dv)

    def mean_thrust(velocity: float) -> float:
        return float(np.mean(terms.with_inflow(velocity).thrust(dv, delta_v_rate)))

    def balance(velocity: float) -> float:
        return mean_thrust(velocity) - 2.0 * air_density * area * velocity * (velocity + climb)

    still = mean_thrust(0.0)
    if not still > 0.0:
        return InflowSolution(0.0, still, climb, area, 0)
    high = -0.5 * climb + math.sqrt(0.25 * climb * climb + still / (2.0 * air_density * area))
    evaluations = 1
    for _ in range(_MAX_WIDENINGS):
        evaluations += 1
        if balance(high) <= 0.0:
            break
        high *= 2.0
    else:
        raise ConvergenceError(f'momentum inflow: no inflow up to {high:.3g} m/s balances the '
                               f'mean thrust (T̄(0) = {still:.3g} N); the model thrust does not '
                               f'fall with the inflow')
    root, result = brentq(balance, 0.0, high, xtol=tolerance, rtol=4.0 * np.finfo(float).eps,
                          maxiter=100, full_output=True, disp=False)
    if not result.converged:
        raise ConvergenceError(f'momentum inflow: Brent did not converge in {result.iterations} '
                               f'iterations ({result.flag})')
    velocity = float(root)
    return InflowSolution(velocity, mean_thrust(velocity), climb, area,
                          evaluations + int(result.function_calls))


def apparent_mass(robot: RobotConfig, air_density: float) -> float:
    """m_d = (8/3)ρR_d³ (kg), R_d = √(A_d/π): apparent mass of the flapping disc."""
    radius = math.sqrt(disc_area(robot) / math.pi)
    return 8.0 / 3.0 * air_density * radius ** 3


def time_constant(velocity: float, air_density: float, area: float, mass: float) -> float:
    """τ_i = m_d/(4ρA_d v̄) (s): the inflow's response to a small step of thrust at v̄ > 0."""
    return mass / (4.0 * air_density * area * velocity)


@dataclass(frozen=True)
class DynamicInflow:
    """The periodic dynamic inflow of one cycle.

    Attributes:
        velocity: v_i(t) (m/s) on the cycle's grid, shape (n,).
        rate: v̇_i(t) (m/s²), shape (n,) (spectral derivative).
        mean: the cycle mean of v_i (m/s).
        time_constant: τ_i at the mean inflow (s); inf without inflow.
        apparent_mass: m_d (kg).
        iterations: Newton iterations.
    """

    velocity: NDArray[np.float64]
    rate: NDArray[np.float64]
    mean: float
    time_constant: float
    apparent_mass: float
    iterations: int


def derivative_matrix(samples: int, period: float) -> NDArray[np.float64]:
    """D (1/s), shape (n, n): the spectral time derivative of one period of n samples, as
    :func:`~bifr_model.kinematics.periodic_derivatives` (the Nyquist mode dropped)."""
    spectrum = np.fft.rfft(np.eye(samples), axis=0)
    harmonic = np.arange(spectrum.shape[0])
    factor = 2j * np.pi * harmonic / period
    if samples % 2 == 0:
        factor[-1] = 0.0
    matrix: NDArray[np.float64] = np.fft.irfft(spectrum * factor[:, None], samples, axis=0)
    return matrix


def dynamic_inflow(terms: ThrustTerms, air_density: float, area: float, mass: float,
                   period: float, delta_v: ArrayLike = 0.0, delta_v_rate: ArrayLike = 0.0,
                   tolerance: float = 1e-12, max_iterations: int = 50) -> DynamicInflow:
    """Solve m_d v̇_i = T(t, Δv + v_i) − 2ρA_d v_i|v_i + Δv| periodically over one cycle.

    Args:
        terms: the cycle's thrust terms in still air, on the uniform grid t/τ = k/n.
        air_density: ρ (kg/m³); area: A_d (m²); mass: m_d (kg); period: τ (s).
        delta_v: Δv (m/s), shape () or (n,); delta_v_rate: Δv̇ (m/s²).
        tolerance: the largest Newton step (m/s) at convergence.
        max_iterations: Newton iterations allowed.

    Raises:
        ConvergenceError: Newton did not converge.
    """
    n = terms.offset.size
    dv = np.broadcast_to(np.asarray(delta_v, dtype=float), (n,))
    dv_rate = np.broadcast_to(np.asarray(delta_v_rate, dtype=float), (n,))
    start = momentum_inflow(terms, air_density, area, dv, dv_rate)
    if start.velocity == 0.0:
        zero = np.zeros(n)
        return DynamicInflow(zero, zero, 0.0, math.inf, mass, 0)
    derivative = derivative_matrix(n, period)
    flux = 2.0 * air_density * area
    velocity = np.full(n, start.velocity)
    for iteration in range(1, max_iterations + 1):
        rate = derivative @ velocity
        flow = velocity + dv
        thrust = terms.rest(flow) + terms.added_mass * (rate + dv_rate)
        residual = mass * rate - thrust + flux * velocity * np.abs(flow)
        jacobian = (mass - terms.added_mass)[:, None] * derivative
        jacobian[np.diag_indices(n)] += (flux * (np.abs(flow) + velocity * np.sign(flow))
                                         - terms.rest_slope(flow))
        step = np.linalg.solve(jacobian, -residual)
        velocity += step
        if not np.all(np.isfinite(velocity)):
            break
        if float(np.max(np.abs(step))) <= tolerance:
            mean = float(np.mean(velocity))
            return DynamicInflow(velocity, derivative @ velocity, mean,
                                 time_constant(mean, air_density, area, mass), mass, iteration)
    raise ConvergenceError(f'dynamic inflow: Newton did not converge in {max_iterations} '
                           f'iterations (last step {float(np.max(np.abs(step))):.3g} m/s)')
