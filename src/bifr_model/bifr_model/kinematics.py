"""Kinematics of the wing: flapping angle φ(t), pitch η(r,t) and their derivatives.

Conventions (fixed once, here and in docs/model.md):

* **Phase.** θ = 2π·t/τ is the flapping phase angle; t/τ = 0 at the start of the down-stroke,
  at the maximum flapping angle (the paper). The pitch Fourier series uses 2πft = θ with t
  measured from that origin; for a measured cycle, t = (t/τ)·τ. While the motor spins up,
  θ(t) = ∫2πf dt and every quantity is a function of θ.
* **Flapping-angle reference.** Model A: φ = φ₀·p(θ), swept about the body's mid plane,
  stroke Φ = 2φ₀. Model B: φ is the angle of a wing from the clap plane (where it meets its
  partner), φ = (φ₀/2)(1 + p(θ)) ∈ [0, φ₀], stroke Φ = φ₀, the clap at the end of the
  down-stroke (t/τ = 0.5 for the sinusoid). p(θ) is the normalised profile, p(0) = 1,
  p ∈ [−1, 1]: cos θ for the sinusoid, the rescaled output of a four-bar for the crank-rocker.

Derivatives are analytic where the input is analytic (sinusoid, crank-rocker: a Fourier
series exact to rounding), spectral (FFT) for uniformly sampled periodic input, and from an
interpolating quintic spline (errors O(h⁵) in φ̇, O(h⁴) in φ̈) for non-uniform samples.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import make_interp_spline

from .config import PITCH_KEYS, ProfileConfig, RobotConfig
from .errors import InputError

Array = NDArray[np.float64]

# Row j (power r^(j+1)) and column k (time basis 1, cos θ, sin θ, cos 2θ, sin 2θ) of each
# pitch coefficient in the 3×5 matrix used by pitch_angle.
_PITCH_SLOTS = {f'{letter}{order}{power}': (power - 1, column)
                for letter, order, column in (('A', 0, 0), ('A', 1, 1), ('B', 1, 2),
                                              ('A', 2, 3), ('B', 2, 4))
                for power in (1, 2, 3)}


@dataclass(frozen=True)
class FourierProfile:
    """A periodic angle f(θ) = mean + Σ_m a_m cos mθ + b_m sin mθ (rad).

    Attributes:
        mean: the constant term (rad).
        cos_coefficients: a_1…a_K (rad), shape (K,).
        sin_coefficients: b_1…b_K (rad), shape (K,).
    """

    mean: float
    cos_coefficients: Array
    sin_coefficients: Array

    def evaluate(self, phase_angle: ArrayLike) -> tuple[Array, Array, Array]:
        """Return f, df/dθ, d²f/dθ² at phase angles θ (rad), each the shape of θ."""
        theta = np.asarray(phase_angle, dtype=float)
        order = np.arange(1, len(self.cos_coefficients) + 1, dtype=float)
        angle = np.multiply.outer(theta, order)
        cos, sin = np.cos(angle), np.sin(angle)
        a, b = self.cos_coefficients, self.sin_coefficients
        value = self.mean + cos @ a + sin @ b
        first = sin @ (-order * a) + cos @ (order * b)
        second = cos @ (-order**2 * a) + sin @ (-order**2 * b)
        return value, first, second


def _four_bar_output(theta: Array, crank: float, coupler: float, rocker: float,
                     ground: float) -> Array:
    # Rocker angle of a crank-rocker (crank pivot at the origin, rocker pivot at (ground, 0)),
    # measured from the -x axis so that the angle never wraps.
    s2 = crank**2 + ground**2 - 2.0 * crank * ground * np.cos(theta)
    s = np.sqrt(s2)
    towards_crank = np.arctan2(-crank * np.sin(theta), ground - crank * np.cos(theta))
    opening = np.arccos(np.clip((rocker**2 + s2 - coupler**2) / (2.0 * rocker * s), -1, 1))
    return towards_crank + opening


def _shift(profile: FourierProfile, offset: float) -> FourierProfile:
    """g(θ) = f(θ + offset)."""
    order = np.arange(1, len(profile.cos_coefficients) + 1)
    c, s = np.cos(order * offset), np.sin(order * offset)
    a, b = profile.cos_coefficients, profile.sin_coefficients
    return FourierProfile(profile.mean, a * c + b * s, b * c - a * s)


def _extremum(profile: FourierProfile, guess: float) -> float:
    theta = guess
    for _ in range(50):
        _, first, second = profile.evaluate(theta)
        step = float(first / second)
        theta -= step
        if abs(step) < 1e-15:
            break
    return theta


def crank_rocker_profile(config: ProfileConfig, samples: int = 2048) -> FourierProfile:
    """Normalised crank-rocker profile p(θ): p(0) = 1 (maximum), min p = −1.

    The four-bar output is expanded in a Fourier series (FFT of ``samples`` exact values,
    truncated where the coefficients fall below 1e-15 of the largest), shifted so that its
    maximum is at θ = 0 and rescaled to [−1, 1]. The series is exact to rounding because the
    output of a non-degenerate crank-rocker is analytic in θ.
    """
    theta = 2.0 * np.pi * np.arange(samples) / samples
    psi = _four_bar_output(theta, config.crank, config.coupler, config.rocker, config.ground)
    spectrum = np.fft.rfft(psi) / samples
    a = 2.0 * spectrum.real[1:samples // 2]
    b = -2.0 * spectrum.imag[1:samples // 2]
    keep = np.nonzero(np.hypot(a, b) > 1e-15 * np.abs(np.hypot(a, b)).max())[0]
    count = keep[-1] + 1
    raw = FourierProfile(float(spectrum.real[0]), a[:count], b[:count])
    top = _extremum(raw, float(theta[np.argmax(psi)]))
    bottom = _extremum(raw, float(theta[np.argmin(psi)]))
    high = float(raw.evaluate(top)[0])
    low = float(raw.evaluate(bottom)[0])
    shifted = _shift(raw, top)
    half = 0.5 * (high - low)
    return FourierProfile((shifted.mean - 0.5 * (high + low)) / half,
                          shifted.cos_coefficients / half, shifted.sin_coefficients / half)


def flapping_profile(robot: RobotConfig) -> FourierProfile:
    """φ(θ) of the robot (rad) in the convention of its model (see the module docstring)."""
    half_stroke = 0.5 * robot.stroke_amplitude
    if robot.flapping_profile.kind == 'sinusoid':
        shape = FourierProfile(0.0, np.array([1.0]), np.array([0.0]))
    else:
        shape = crank_rocker_profile(robot.flapping_profile)
    return FourierProfile(robot.mid_stroke_angle + half_stroke * shape.mean,
                          half_stroke * shape.cos_coefficients,
                          half_stroke * shape.sin_coefficients)


@dataclass(frozen=True)
class SpinUp:
    """Phase of a motor that ramps its frequency from 0 to f, then runs steadily.

    The frequency follows a smoothstep f(t) = f·(3s² − 2s³), s = t/T_spin, so that the
    angular acceleration is continuous; θ(t) = ∫2πf dt in closed form, so there is no
    accumulated rounding. ``spin_up_time = 0`` gives the steady phase θ = 2πft.

    Attributes:
        frequency: final flapping frequency f (Hz).
        spin_up_time: ramp duration T_spin (s).
    """

    frequency: float
    spin_up_time: float = 0.0

    def evaluate(self, time: ArrayLike) -> tuple[Array, Array, Array]:
        """Return θ (rad), ω = θ̇ (rad/s) and ω̇ (rad/s²) at times t (s)."""
        t = np.asarray(time, dtype=float)
        omega = 2.0 * np.pi * self.frequency
        if self.spin_up_time <= 0.0:
            return omega * t, np.full_like(t, omega), np.zeros_like(t)
        span = self.spin_up_time
        s = np.clip(t / span, 0.0, 1.0)
        ramping = t < span
        theta_ramp = omega * span * (s**3 - 0.5 * s**4)
        theta = np.where(ramping, theta_ramp, omega * (t - 0.5 * span))
        rate = omega * s * s * (3.0 - 2.0 * s)
        accel = np.where(ramping, omega * 6.0 * s * (1.0 - s) / span, 0.0)
        return theta, rate, accel


def flapping_state(profile: FourierProfile, phase_angle: ArrayLike, phase_rate: ArrayLike,
                   phase_accel: ArrayLike = 0.0) -> tuple[Array, Array, Array]:
    """φ (rad), φ̇ (rad/s), φ̈ (rad/s²) from the profile and the phase θ, θ̇, θ̈."""
    value, first, second = profile.evaluate(phase_angle)
    rate = np.asarray(phase_rate, dtype=float)
    return value, first * rate, second * rate * rate + first * np.asarray(phase_accel)


def periodic_derivatives(values: ArrayLike, period: float, max_harmonic: int | None = None
                         ) -> tuple[Array, Array, Array]:
    """Spectral first and second time derivatives of one uniformly sampled period.

    Args:
        values: samples x_k = x(t₀ + kτ/n), k = 0…n−1, shape (n,) (the end point t₀ + τ is
            not repeated).
        period: τ (s).
        max_harmonic: keep harmonics up to this order only (low-pass for noisy measurements;
            the returned values are filtered consistently). None keeps all.

    Returns:
        x (filtered if max_harmonic is given), ẋ, ẍ, each shape (n,). The Nyquist mode of an
        even n is dropped from ẋ (it has no well-defined odd derivative).
    """
    x = _finite_vector(values, 'values')
    if not np.isfinite(period) or period <= 0.0:
        raise InputError(f'period = {period!r} must be a positive number of seconds')
    n = x.size
    spectrum = np.fft.rfft(x)
    harmonic = np.arange(spectrum.size)
    if max_harmonic is not None:
        if max_harmonic < 0:
            raise InputError(f'max_harmonic = {max_harmonic!r} must be >= 0')
        spectrum = np.where(harmonic <= max_harmonic, spectrum, 0.0)
    omega = 2.0 * np.pi * harmonic / period
    first = 1j * omega * spectrum
    if n % 2 == 0:
        first[-1] = 0.0
    filtered = x if max_harmonic is None else np.fft.irfft(spectrum, n)
    return filtered, np.fft.irfft(first, n), np.fft.irfft(-omega * omega * spectrum, n)


def _finite_vector(values: ArrayLike, name: str) -> Array:
    x = np.asarray(values, dtype=float)
    if x.ndim != 1 or x.size < 2:
        raise InputError(f'{name} must be a 1-D array of at least 2 samples, got shape {x.shape}')
    bad = np.flatnonzero(~np.isfinite(x))
    if bad.size:
        raise InputError(f'{name}[{bad[0]}] = {float(x[bad[0]])!r} is not finite')
    return x


class SampledSignal:
    """A measured signal x(t) with possibly non-uniform stamps, and its derivatives.

    An interpolating quintic B-spline (``scipy.interpolate.make_interp_spline``, k = 5)
    through the samples; with ``period`` the spline is periodic (for a phase-averaged cycle),
    evaluation then wraps t into one period.

    Args:
        time: strictly increasing sample times (s), shape (n,), n ≥ 6.
        values: samples, shape (n,).
        period: τ (s) for a periodic signal (then time[-1] < time[0] + τ), or None.

    Raises:
        InputError: non-finite samples, unequal lengths, stamps out of order, or a period
            shorter than the span of the samples.
    """

    def __init__(self, time: ArrayLike, values: ArrayLike, period: float | None = None) -> None:
        stamps = _finite_vector(time, 'time')
        samples = _finite_vector(values, 'values')
        if stamps.size != samples.size:
            raise InputError(f'time has {stamps.size} samples but values has {samples.size}')
        if stamps.size < 6:
            raise InputError(f'a sampled signal needs at least 6 samples, got {stamps.size}')
        step = np.diff(stamps)
        if np.any(step <= 0):
            k = int(np.flatnonzero(step <= 0)[0]) + 1
            raise InputError(f'time[{k}] = {float(stamps[k])!r} does not increase '
                             f'(time[{k - 1}] = {float(stamps[k - 1])!r})')
        if period is not None:
            if not np.isfinite(period) or stamps[-1] >= stamps[0] + period:
                raise InputError(f'period = {period!r} must exceed the span of the '
                                 f'samples ({float(stamps[-1] - stamps[0])!r} s)')
            spline = make_interp_spline(np.append(stamps, stamps[0] + period),
                                        np.append(samples, samples[0]), k=5,
                                        bc_type='periodic')
        else:
            spline = make_interp_spline(stamps, samples, k=5)
        self.time = stamps
        self.values = samples
        self.period = period
        self._splines = (spline, spline.derivative(1), spline.derivative(2))

    def evaluate(self, time: ArrayLike) -> tuple[Array, Array, Array]:
        """Return x, ẋ, ẍ at times t (s)."""
        t = np.asarray(time, dtype=float)
        if self.period is not None:
            t = self.time[0] + np.mod(t - self.time[0], self.period)
        spline, first, second = self._splines
        return spline(t), first(t), second(t)


def pitch_matrix(pitch: Mapping[str, float]) -> Array:
    """The 15 pitch coefficients as a 3×5 matrix M[j, k] (coefficient of r^(j+1)·basis_k)."""
    matrix = np.zeros((3, 5))
    for key in PITCH_KEYS:
        row, column = _PITCH_SLOTS[key]
        matrix[row, column] = pitch[key]
    return matrix


def pitch_basis(phase_angle: ArrayLike) -> tuple[Array, Array]:
    """Time basis (1, cos θ, sin θ, cos 2θ, sin 2θ) and its θ-derivative, each (5, n)."""
    theta = np.atleast_1d(np.asarray(phase_angle, dtype=float))
    c1, s1, c2, s2 = np.cos(theta), np.sin(theta), np.cos(2 * theta), np.sin(2 * theta)
    basis = np.stack([np.ones_like(theta), c1, s1, c2, s2])
    slope = np.stack([np.zeros_like(theta), -s1, c1, -2.0 * s2, 2.0 * c2])
    return basis, slope


def pitch_angle(pitch: Mapping[str, float], radius: ArrayLike, phase_angle: ArrayLike,
                phase_rate: ArrayLike) -> tuple[Array, Array]:
    """Pitch η(r,t) (rad) and its rate η̇ = ∂η/∂t (rad/s).

    η = a₀(r) + a₁(r)cos θ + b₁(r)sin θ + a₂(r)cos 2θ + b₂(r)sin 2θ with
    a_i = A_i1 r + A_i2 r² + A_i3 r³, b_i = B_i1 r + B_i2 r² + B_i3 r³ (the paper), θ = 2πft.

    Args:
        pitch: mapping of the 15 coefficients A01…B23 (rad/m^j).
        radius: blade-element radii r (m), shape (n_r,).
        phase_angle: θ (rad), shape (n_t,).
        phase_rate: θ̇ (rad/s), scalar or shape (n_t,).

    Returns:
        η and η̇, each shape (n_r, n_t).
    """
    r = np.atleast_1d(np.asarray(radius, dtype=float))
    powers = np.stack([r, r * r, r * r * r], axis=1)
    coefficients = powers @ pitch_matrix(pitch)
    basis, slope = pitch_basis(phase_angle)
    return coefficients @ basis, (coefficients @ slope) * np.asarray(phase_rate, dtype=float)
