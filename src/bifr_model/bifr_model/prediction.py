"""Per-cycle prediction of C_T0 (no vibration) and C_Tv (with the measured Δv).

This is the computation of the model node: one flapping cycle on a uniform phase grid
t/τ ∈ [0, 1) with the measured φ and Δv on that grid. Derivatives of the sampled φ and Δv
are spectral (FFT, :func:`~bifr_model.kinematics.periodic_derivatives`), so the cycle must
be periodic — a phase-averaged cycle is. The functions are pure and bitwise deterministic.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .aerodynamics import ThrustTerms, thrust_terms
from .config import BenchModelConfig
from .errors import InputError
from .geometry import BladeElements, blade_elements
from .inflow import apparent_mass, disc_area, dynamic_inflow, momentum_inflow
from .kinematics import flapping_profile, flapping_state, periodic_derivatives
from .normalization import cycle_mean, relative_change, thrust_scale

Array = NDArray[np.float64]


@dataclass(frozen=True)
class CyclePrediction:
    """Model thrust over one cycle.

    Attributes:
        phase: t/τ, shape (n,).
        ct0: C_T0(t/τ), Δv ≡ 0, shape (n,).
        ctv: C_Tv(t/τ), with Δv, shape (n,).
        mean_ct0: C̄_T0.
        mean_ctv: C̄_Tv.
        relative_change: (C̄_Tv − C̄_T0)/C̄_T0 (fraction).
        thrust0: T0 (N), shape (n,).
        thrustv: Tv (N), shape (n,).
        inflow0: induced inflow v_i without vibration (m/s; its cycle mean for ``inflow:
            dynamic``), 0 for ``inflow: none``.
        inflowv: v_i with the vibration Δv (m/s).
        inflow_iterations: root-finder evaluations (momentum) or Newton iterations (dynamic)
            of the two inflow solutions.
    """

    phase: Array
    ct0: Array
    ctv: Array
    mean_ct0: float
    mean_ctv: float
    relative_change: float
    thrust0: Array
    thrustv: Array
    inflow0: float = 0.0
    inflowv: float = 0.0
    inflow_iterations: int = 0


def uniform_phase(samples: int) -> Array:
    """The phase grid t/τ = k/n, k = 0…n−1."""
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 4:
        raise InputError(f'samples = {samples!r} must be an integer >= 4')
    return np.arange(samples) / samples


def check_phase(phase: ArrayLike) -> Array:
    """Validate a uniform phase grid in [0, 1) (t/τ = t₀/τ + k/n) and return it."""
    grid = np.asarray(phase, dtype=float)
    if grid.ndim != 1 or grid.size < 4:
        raise InputError(f'phase must be a 1-D array of at least 4 samples, got shape '
                         f'{grid.shape}')
    if not np.all(np.isfinite(grid)):
        raise InputError('phase contains a value that is not finite')
    n = grid.size
    if not 0.0 <= grid[0] < 1.0 / n + 1e-12:
        raise InputError(f'phase[0] = {float(grid[0])!r} must lie in [0, 1/n) (n = {n})')
    expected = grid[0] + np.arange(n) / n
    worst = int(np.argmax(np.abs(grid - expected)))
    if abs(grid[worst] - expected[worst]) > 1e-9:
        raise InputError(f'phase[{worst}] = {float(grid[worst])!r} is off the uniform '
                         f'grid (expected {float(expected[worst])!r}); resample the cycle '
                         f'to k/n')
    return grid


def check_samples(values: ArrayLike, name: str, size: int) -> Array:
    """Validate finite samples on a phase grid of ``size`` points, shape (size,); return them."""
    x = np.asarray(values, dtype=float)
    if x.shape != (size,):
        raise InputError(f'{name} must have shape ({size},) like phase, got {x.shape}')
    bad = np.flatnonzero(~np.isfinite(x))
    if bad.size:
        raise InputError(f'{name}[{bad[0]}] = {float(x[bad[0]])!r} is not finite')
    return x


def cycle_terms(config: BenchModelConfig, phase: Array, flapping_angle: Array,
                flapping_rate: Array, flapping_accel: Array, period: float,
                elements: BladeElements | None = None) -> ThrustTerms:
    """Thrust terms of the robot along one steady cycle (θ = 2π·t/τ, θ̇ = 2π/τ).

    Args:
        phase: t/τ (1); flapping_angle: φ (rad); flapping_rate: φ̇ (rad/s);
            flapping_accel: φ̈ (rad/s²); each shape (n,).
        period: τ (s).
    """
    if elements is None:
        elements = blade_elements(config.robot, config.aerodynamics.blade_elements)
    return thrust_terms(config.robot, config.aerodynamics, elements,
                        config.bench.air_density, flapping_angle, flapping_rate,
                        flapping_accel, 2.0 * np.pi * phase, 2.0 * np.pi / period)


def _delta_v(delta_v: ArrayLike | None, size: int, period: float,
             max_harmonic: int | None = None) -> tuple[Array, Array]:
    """Δv (m/s) and Δv̇ (m/s²) on the grid; zeros for None."""
    if delta_v is None:
        return np.zeros(size), np.zeros(size)
    dv, dv_rate, _ = periodic_derivatives(check_samples(delta_v, 'delta_v', size), period,
                                          max_harmonic)
    return dv, dv_rate


def _prediction(config: BenchModelConfig, phase: Array, terms: ThrustTerms, period: float,
                delta_v: Array, delta_v_rate: Array) -> CyclePrediction:
    rho = config.bench.air_density
    scale = thrust_scale(config.robot, rho, 1.0 / period)
    if config.aerodynamics.inflow == 'momentum':
        area = disc_area(config.robot)
        still = momentum_inflow(terms, rho, area)
        moving = momentum_inflow(terms, rho, area, delta_v, delta_v_rate)
        thrust0 = terms.with_inflow(still.velocity).thrust()
        thrustv = terms.with_inflow(moving.velocity).thrust(delta_v, delta_v_rate)
        inflow = (still.velocity, moving.velocity, still.iterations + moving.iterations)
    elif config.aerodynamics.inflow == 'dynamic':
        area, mass = disc_area(config.robot), apparent_mass(config.robot, rho)
        lagging = dynamic_inflow(terms, rho, area, mass, period)
        following = dynamic_inflow(terms, rho, area, mass, period, delta_v, delta_v_rate)
        thrust0 = terms.with_inflow(lagging.velocity, lagging.rate).thrust()
        thrustv = terms.with_inflow(following.velocity, following.rate).thrust(delta_v,
                                                                               delta_v_rate)
        inflow = (lagging.mean, following.mean, lagging.iterations + following.iterations)
    else:
        thrust0 = terms.thrust()
        thrustv = terms.thrust(delta_v, delta_v_rate)
        inflow = (0.0, 0.0, 0)
    ct0, ctv = thrust0 / scale, thrustv / scale
    mean0, meanv = cycle_mean(ct0), cycle_mean(ctv)
    return CyclePrediction(phase, ct0, ctv, mean0, meanv, relative_change(meanv, mean0),
                           thrust0, thrustv, *inflow)


def predict_cycle(config: BenchModelConfig, phase: ArrayLike, flapping_angle: ArrayLike,
                  period: float, delta_v: ArrayLike | None = None,
                  max_harmonic: int | None = None) -> CyclePrediction:
    """C_T0 and C_Tv over one measured cycle.

    Args:
        config: robot, bench (ρ) and model coefficients.
        phase: t/τ on a uniform grid in [0, 1), shape (n,).
        flapping_angle: measured φ on that grid (rad, the model's reference), shape (n,).
        period: τ (s); the frequency of the normalisation is 1/τ.
        delta_v: measured Δv on that grid (m/s), shape (n,); None for zeros.
        max_harmonic: low-pass φ and Δv to this harmonic before differentiating (for noisy
            measurements); None keeps every harmonic.

    Raises:
        InputError: a malformed grid or sample array.
    """
    grid = check_phase(phase)
    phi, rate, accel = periodic_derivatives(check_samples(flapping_angle, 'flapping_angle',
                                                          grid.size), period, max_harmonic)
    dv, dv_rate = _delta_v(delta_v, grid.size, period, max_harmonic)
    terms = cycle_terms(config, grid, phi, rate, accel, period)
    return _prediction(config, grid, terms, period, dv, dv_rate)


def model_cycle(config: BenchModelConfig, samples: int = 256, frequency: float | None = None,
                delta_v: ArrayLike | None = None) -> CyclePrediction:
    """C_T0 and C_Tv over one cycle of the configured (analytic) flapping profile.

    Args:
        config: the configuration.
        samples: n, phase grid k/n.
        frequency: f (Hz); default the configured flapping frequency.
        delta_v: Δv on the grid (m/s), shape (n,), differentiated spectrally; None: zeros.
    """
    f = config.bench.flapping_frequency if frequency is None else float(frequency)
    if not np.isfinite(f) or f <= 0.0:
        raise InputError(f'frequency = {frequency!r} must be a positive number of Hz')
    grid = uniform_phase(samples)
    omega = 2.0 * np.pi * f
    phi, rate, accel = flapping_state(flapping_profile(config.robot), 2.0 * np.pi * grid, omega)
    dv, dv_rate = _delta_v(delta_v, grid.size, 1.0 / f)
    terms = cycle_terms(config, grid, phi, rate, accel, 1.0 / f)
    return _prediction(config, grid, terms, 1.0 / f, dv, dv_rate)
