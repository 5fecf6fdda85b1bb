"""Identification of the model coefficients from a phase-averaged load-cell thrust history.

Minimises Σ_k (T_model(t_k) − T_measured(t_k))² over one cycle on a uniform phase grid,
with the measured φ(t) (differentiated spectrally) and Δv = 0 (the load cell is rigid), by
``scipy.optimize.least_squares`` (trust-region reflective, bounded). Parameters:

* the 15 pitch coefficients, internally scaled as Â_ij = A_ij·R^j (rad, the value of that
  term at the tip) so that all have the same magnitude; bounds |Â_ij| ≤ 1.5 rad;
* C_t ∈ [0.05, 5], C_R ∈ [0, 10];
* Model B with the interaction on: C_F ∈ [0, 10] and, optionally, φ_int ∈ [2δ, φ₀] and
  κ ∈ [0, 1] (``fit_peel``; δ, the blend width of the fling switch, stays fixed).

The Jacobian is analytic for the pitch coefficients and C_t, C_R, C_F (the model is linear
in the three coefficients) and a central difference for φ_int and κ, taken through the
interaction alone (they enter the model only through χ, η̇_fling and c_eff, in closed
form), so that it costs no extra pass over the blade elements. With a model option
beyond the paper (``added_mass``, ``added_mass_reference``, ``inflow``, ``rotational_force``
not the paper's; the options are kept, not fitted) every column is a central difference
(relative step 1e-6) of the option's thrust, with the inflow solved at every evaluation. The
multi-start is
deterministic: start 0 is the configuration's current coefficients, the others a scrambled
Sobol sequence (fixed seed) in a box around it; the best result wins, and the starts stop
early once the two best agree (``agreement``).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import least_squares
from scipy.stats import qmc

from .aerodynamics import section_loads, thrust_terms
from .config import PITCH_KEYS, AerodynamicsConfig, BenchModelConfig
from .errors import FitError, InputError
from .geometry import blade_elements
from .inflow import apparent_mass, disc_area, dynamic_inflow, momentum_inflow
from .interaction import PeelState, clap_and_peel
from .kinematics import _PITCH_SLOTS, periodic_derivatives, pitch_basis, pitch_matrix
from .prediction import check_phase, check_samples

Array = NDArray[np.float64]
ProgressCallback = Callable[[str], None]

_PITCH_BOUND = 1.5


@dataclass(frozen=True)
class FitResult:
    """Result of :func:`fit_thrust`.

    Attributes:
        config: the input configuration with the fitted ``aerodynamics`` section.
        parameters: fitted values by name (A01…B23 in rad/m^j, C_t, C_R, C_F,
            interaction_angle_deg, peel_chord_fraction).
        rms: root-mean-square residual (N).
        r_squared: coefficient of determination of the thrust history.
        model_thrust: fitted model thrust on the grid (N), shape (n,).
        evaluations: number of model evaluations (residuals and Jacobians) over all starts.
        starts: number of starts run (fewer than asked when two agreed early).
    """

    config: BenchModelConfig
    parameters: dict[str, float]
    rms: float
    r_squared: float
    model_thrust: Array
    evaluations: int
    starts: int


class _Problem:
    """Residuals and Jacobian of one fit (cached per parameter vector)."""

    def __init__(self, config: BenchModelConfig, phase: Array, phi: Array, rate: Array,
                 accel: Array, period: float, thrust: Array, fit_peel: bool) -> None:
        self.config = config
        self.robot = config.robot
        self.elements = blade_elements(config.robot, config.aerodynamics.blade_elements)
        self.phi, self.rate, self.accel = phi, rate, accel
        self.theta = 2.0 * np.pi * phase
        self.omega = 2.0 * np.pi / period
        self.measured = thrust
        self.scale = float(np.sqrt(np.mean(thrust * thrust))) or 1.0
        self.interaction = config.aerodynamics.interaction
        self.fit_peel = fit_peel and self.interaction
        length = self.robot.wing_length
        self.pitch_scale = np.array([length ** int(k[2]) for k in PITCH_KEYS])
        x = self.elements.radius / length
        weight = self.robot.wing_count * self.elements.width
        self.powers = np.stack([weight * x, weight * x * x, weight * x**3])  # (3, n_r)
        self.basis, self.slope = pitch_basis(self.theta)
        # Column of each pitch key in (power, basis) order of the Jacobian assembly.
        self.slots = [_PITCH_SLOTS[k] for k in PITCH_KEYS]
        # Everything that depends on the measured kinematics only, weighted by N·dr.
        rho = config.bench.air_density
        r = self.elements.radius[:, None]
        c = self.elements.chord[:, None]
        w, w_rate = r * rate, r * accel
        lift = -0.5 * rho * c * np.abs(w) * w                 # × C_t sin 2η
        rot_base = 0.5 * rho * c * c * w                      # × C_R η̇
        column = weight[:, None]
        self._kinematic = {'w': w, 'w_rate': w_rate, 'lift': lift, 'rot_base': rot_base,
                           'lift_w': lift * column, 'rot_w': rot_base * column,
                           'rot_w_sum': weight @ rot_base, 'w_w': w * column,
                           'w_rate_w': w_rate * column}
        self.radial = np.stack([r[:, 0], r[:, 0] ** 2, r[:, 0] ** 3], axis=1)
        self.evaluations = 0
        self._cache: tuple[bytes, Array, Array | None] | None = None

    def bounds(self) -> tuple[Array, Array]:
        low = [-_PITCH_BOUND] * 15 + [0.05, 0.0]
        high = [_PITCH_BOUND] * 15 + [5.0, 10.0]
        if self.interaction:
            low.append(0.0)
            high.append(10.0)
        if self.fit_peel:
            # the fling blend must fit twice into the zone (config validation)
            smallest = 2.0 * self.config.aerodynamics.fling_transition_deg
            low += [smallest, 0.0]
            high += [max(self.robot.flapping_amplitude_deg, smallest + 1e-3), 1.0]
        return np.array(low), np.array(high)

    def vector(self, aero: AerodynamicsConfig) -> Array:
        values = [aero.pitch[k] for k in PITCH_KEYS] * self.pitch_scale
        extra = [aero.translational_coefficient, aero.rotational_coefficient]
        if self.interaction:
            extra.append(aero.fling_coefficient)
        if self.fit_peel:
            extra += [aero.interaction_angle_deg, aero.peel_chord_fraction]
        return np.concatenate([values, extra])

    def aerodynamics(self, x: Array) -> AerodynamicsConfig:
        pitch = dict(zip(PITCH_KEYS, (x[:15] / self.pitch_scale).tolist(), strict=True))
        aero = self.config.aerodynamics
        changes: dict[str, Any] = {'pitch': pitch, 'translational_coefficient': float(x[15]),
                                      'rotational_coefficient': float(x[16])}
        if self.interaction:
            changes['fling_coefficient'] = float(x[17])
        if self.fit_peel:
            changes['interaction_angle_deg'] = float(x[18])
            changes['peel_chord_fraction'] = float(x[19])
        return replace(aero, **changes)

    def thrust(self, aero: AerodynamicsConfig) -> Array:
        rho = self.config.bench.air_density
        if aero.inflow != 'none':
            terms = thrust_terms(self.robot, aero, self.elements, rho, self.phi, self.rate,
                                 self.accel, self.theta, self.omega)
            area = disc_area(self.robot)
            if aero.inflow == 'momentum':
                return terms.with_inflow(momentum_inflow(terms, rho, area).velocity).thrust()
            wake = dynamic_inflow(terms, rho, area, apparent_mass(self.robot, rho),
                                  2.0 * np.pi / self.omega)
            return terms.with_inflow(wake.velocity, wake.rate).thrust()
        loads = section_loads(self.robot, aero, self.elements, rho,
                              self.phi, self.rate, self.accel, self.theta, self.omega)
        weight = self.robot.wing_count * self.elements.width
        return weight @ (np.abs(loads.speed) * loads.q + loads.rotational + loads.am_rest)

    def _evaluate_variant(self, x: Array, jacobian: bool) -> tuple[Array, Array | None]:
        """Residuals and a central-difference Jacobian for the model options beyond the
        paper (the analytic Jacobian is the paper model's)."""
        residual = (self.thrust(self.aerodynamics(x)) - self.measured) / self.scale
        if not jacobian:
            return residual, None
        count = x.size - (2 if self.fit_peel else 0)
        columns = []
        for index in range(count):
            step = 1e-6 * max(1.0, abs(float(x[index])))
            high, low = x.copy(), x.copy()
            high[index] += step
            low[index] -= step
            self.evaluations += 2
            columns.append((self.thrust(self.aerodynamics(high))
                            - self.thrust(self.aerodynamics(low))) / (2.0 * step))
        jac = np.stack(columns, axis=1)
        if self.fit_peel:
            jac = np.concatenate([jac, self._peel_columns(x)], axis=1)
        return residual, jac / self.scale

    def _evaluate(self, x: Array, jacobian: bool) -> tuple[Array, Array | None]:
        key = x.tobytes()
        if self._cache is not None and self._cache[0] == key and (
                self._cache[2] is not None or not jacobian):
            return self._cache[1], self._cache[2]
        self.evaluations += 1
        if not self.config.aerodynamics.is_paper_model:
            residual, jac = self._evaluate_variant(x, jacobian)
            self._cache = (key, residual, jac)
            return residual, jac
        aero = self.aerodynamics(x)
        k = self._kinematic
        matrix = self.radial @ pitch_matrix(aero.pitch)
        eta = matrix @ self.basis
        eta_rate = matrix @ self.slope
        eta_rate *= self.omega
        eta *= 2.0
        sin2 = np.sin(eta)
        cos2 = np.cos(eta, out=eta)
        share, fling_rate, plus, minus = self._interaction(aero)
        ct, cr = aero.translational_coefficient, aero.rotational_coefficient
        translational = np.einsum('rt,rt->t', k['lift_w'], sin2)
        rotational = np.einsum('rt,rt->t', k['rot_w'], eta_rate) * (1.0 - share)
        # added mass: ẇ·minus·sin 2η + w·η̇·(plus + minus·cos 2η), weighted by N·dr
        inertia = minus * cos2
        inertia += plus
        added = (np.einsum('rt,rt->t', k['w_rate_w'] * minus, sin2)
                 + np.einsum('rt,rt->t', k['w_w'] * eta_rate, inertia))
        model = ct * translational + cr * rotational + added
        fling_part = None
        if self.interaction:
            fling_part = k['rot_w_sum'] * (share * fling_rate)
            model += aero.fling_coefficient * fling_part
        residual = (model - self.measured) / self.scale
        if not jacobian:
            self._cache = (key, residual, None)
            return residual, None
        d_eta = ct * k['lift'] + k['w_rate'] * minus
        d_eta *= cos2
        coupling = k['w'] * eta_rate
        coupling *= minus
        coupling *= sin2
        d_eta -= coupling
        d_eta *= 2.0
        d_rate = k['w'] * inertia
        d_rate += (cr * k['rot_base']) * (1.0 - share)
        u = self.powers @ d_eta                                # (3, n_t)
        v = (self.powers @ d_rate) * self.omega
        columns = [u[p] * self.basis[b] + v[p] * self.slope[b] for p, b in self.slots]
        columns += [translational, rotational]
        if fling_part is not None:
            columns.append(fling_part)
        jac = np.stack(columns, axis=1)
        if self.fit_peel:
            unshared = np.einsum('rt,rt->t', k['rot_w'], eta_rate)
            jac = np.concatenate([jac, self._peel_columns(x, aero, unshared, eta_rate, sin2,
                                                          cos2)], axis=1)
        jac /= self.scale
        self._cache = (key, residual, jac)
        return residual, jac

    def _interaction(self, aero: AerodynamicsConfig) -> tuple[Array, Array, Array, Array]:
        """Fling share χ, η̇_fling, ½(m11 + m22) and ½(m11 − m22) for the peel parameters."""
        rho = self.config.bench.air_density
        m11 = 0.25 * np.pi * rho * self.robot.section_thickness ** 2
        chord_sq = self.elements.chord[:, None] ** 2
        if not self.interaction:
            m22 = 0.25 * np.pi * rho * chord_sq
            zeros = np.zeros(self.phi.shape)
            return zeros, zeros, 0.5 * (m11 + m22), 0.5 * (m11 - m22)
        peel = self._peel(aero)
        m22 = 0.25 * np.pi * rho * chord_sq * peel.chord_factor ** 2
        return peel.fling_weight, peel.fling_rate, 0.5 * (m11 + m22), 0.5 * (m11 - m22)

    def _peel(self, aero: AerodynamicsConfig) -> PeelState:
        return clap_and_peel(self.phi, self.rate, aero.interaction_angle,
                             aero.peel_chord_fraction, aero.fling_transition)

    def _peel_columns(self, x: Array, aero: AerodynamicsConfig, unshared: Array,
                      eta_rate: Array, sin2: Array, cos2: Array) -> Array:
        """∂T/∂φ_int and ∂T/∂κ by central differences, at the cost of the interaction alone.

        φ_int and κ enter the model only through χ, η̇_fling and c_eff/c = q, and the model
        is exactly T = C_t·T_t + C_R·(1 − χ)·R + E₀ + q²·E₁ + C_F·Σ_r(N dr ½ρc²w)·χ·η̇_fling,
        with R = Σ N dr ½ρc²w·η̇ and E₁ = Σ_r N dr ·⅛πρc²·(w·η̇·(1 − cos 2η) − ẇ·sin 2η).
        So the difference of two models that differ only in φ_int or κ is that of these
        terms, evaluated from the interaction at the two points: the same central
        difference as of the whole model, without the (n_r, n_t) passes.
        """
        k = self._kinematic
        half_k = 0.125 * np.pi * self.config.bench.air_density * self.elements.chord ** 2
        spread = k['w_w'] * eta_rate
        spread *= 1.0 - cos2
        spread -= k['w_rate_w'] * sin2
        squared_chord = half_k @ spread                        # E₁, (n_t,)
        cr, cf = aero.rotational_coefficient, aero.fling_coefficient
        columns = []
        for index, step in ((18, 0.05), (19, 1e-4)):
            high, low = x.copy(), x.copy()
            high[index] += step
            low[index] -= step
            up, down = self._peel(self.aerodynamics(high)), self._peel(self.aerodynamics(low))
            change = cr * unshared * (down.fling_weight - up.fling_weight)
            change += squared_chord * (up.chord_factor ** 2 - down.chord_factor ** 2)
            change += cf * k['rot_w_sum'] * (up.fling_weight * up.fling_rate
                                             - down.fling_weight * down.fling_rate)
            columns.append(change / (2.0 * step))
        return np.stack(columns, axis=1)

    def residual(self, x: Array) -> Array:
        return self._evaluate(x, jacobian=False)[0]

    def jacobian(self, x: Array) -> Array:
        jac = self._evaluate(x, jacobian=True)[1]
        assert jac is not None
        return jac


def r_squared(measured: ArrayLike, model: ArrayLike) -> float:
    """Coefficient of determination R² = 1 − Σ(model − measured)² / Σ(measured − mean)².

    NaN for a constant measurement (no variance to explain).
    """
    y, m = np.asarray(measured, dtype=float), np.asarray(model, dtype=float)
    total = float(np.sum((y - y.mean()) ** 2))
    return 1.0 - float(np.sum((m - y) ** 2)) / total if total > 0.0 else float('nan')


def fit_thrust(config: BenchModelConfig, phase: ArrayLike, flapping_angle: ArrayLike,
               thrust: ArrayLike, period: float, *, starts: int = 4, seed: int = 0,
               fit_peel: bool = True, max_harmonic: int | None = None,
               max_evaluations: int = 400, agreement: float = 1e-6,
               progress: ProgressCallback | None = None) -> FitResult:
    """Fit the model coefficients to a measured, phase-averaged thrust history.

    Args:
        config: starting configuration (robot, bench ρ and the initial coefficients).
        phase: t/τ on a uniform grid in [0, 1), shape (n,).
        flapping_angle: measured φ on the grid (rad, the model's reference), shape (n,).
        thrust: measured thrust on the grid (N), shape (n,).
        period: τ (s).
        starts: number of starts of the multi-start (≥ 1).
        seed: seed of the Sobol sequence of the starts (the fit is deterministic).
        fit_peel: also fit φ_int and κ (Model B with the interaction on).
        max_harmonic: low-pass φ to this harmonic before differentiating.
        max_evaluations: limit of residual evaluations per start.
        agreement: the multi-start stops once its two best starts' RMS residuals agree to
            this fraction of the measured thrust's RMS (the same minimum found twice; the
            remaining starts could only find it a third time); 0: run every start.
        progress: called with a one-line message after each start.

    Raises:
        InputError: malformed arrays. FitError: no start converged to a finite result.
    """
    grid = check_phase(phase)
    measured = check_samples(thrust, 'thrust', grid.size)
    if isinstance(starts, bool) or not isinstance(starts, int) or starts < 1:
        raise InputError(f'starts = {starts!r} must be a positive integer')
    if not (math.isfinite(agreement) and agreement >= 0.0):
        raise InputError(f'agreement = {agreement!r} must be a finite number >= 0')
    phi, rate, accel = periodic_derivatives(check_samples(flapping_angle, 'flapping_angle',
                                                          grid.size), period, max_harmonic)
    problem = _Problem(config, grid, phi, rate, accel, period, measured, fit_peel)
    low, high = problem.bounds()
    first = np.clip(problem.vector(config.aerodynamics), low, high)
    candidates = [first]
    if starts > 1:
        sobol = qmc.Sobol(len(first), scramble=True, seed=seed).random(2 ** math.ceil(
            math.log2(starts - 1)) if starts > 2 else 1)[:starts - 1]
        half_width = 0.25 * (high - low)
        for point in sobol:
            candidates.append(np.clip(first + (2.0 * point - 1.0) * half_width, low, high))
    best = None
    relative_rms: list[float] = []   # of the finished starts, over the thrust's RMS
    for index, start in enumerate(candidates):
        solution = least_squares(problem.residual, start, jac=problem.jacobian,
                                 bounds=(low, high), method='trf', x_scale='jac',
                                 max_nfev=max_evaluations, ftol=1e-12, xtol=1e-12,
                                 gtol=1e-12)
        if np.isfinite(solution.cost) and (best is None or solution.cost < best.cost):
            best = solution
        if np.isfinite(solution.cost):
            relative_rms = sorted([*relative_rms, math.sqrt(2.0 * solution.cost / grid.size)])
        agreed = len(relative_rms) >= 2 and relative_rms[1] - relative_rms[0] <= agreement
        if progress is not None:
            progress(f'start {index + 1}/{len(candidates)}: cost {solution.cost:.3e}, '
                     f'best {best.cost if best is not None else float("nan"):.3e}, '
                     f'{problem.evaluations} evaluations'
                     + (', the two best starts agree: done' if agreed
                        and index + 1 < len(candidates) else ''))
        if agreed:
            break
    run = index + 1
    if best is None:
        raise FitError('no start of the fit reached a finite cost')
    aero = problem.aerodynamics(best.x)
    model = problem.thrust(aero)
    residual = model - measured
    fitted = config.replace(aerodynamics=aero)
    parameters = {name: float(v) for name, v in zip(PITCH_KEYS, aero.pitch.values(), strict=True)}
    parameters['translational_coefficient'] = aero.translational_coefficient
    parameters['rotational_coefficient'] = aero.rotational_coefficient
    if problem.interaction:
        parameters['fling_coefficient'] = aero.fling_coefficient
        parameters['interaction_angle_deg'] = aero.interaction_angle_deg
        parameters['peel_chord_fraction'] = aero.peel_chord_fraction
    return FitResult(fitted, parameters, float(np.sqrt(np.mean(residual ** 2))),
                     r_squared(measured, model),
                     model, problem.evaluations, run)
