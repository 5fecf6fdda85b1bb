"""Synthetic bench signals for the estimator's tests, built from docs/interfaces.md alone.

A run has an analytic truth: the flapping angle φ(t) = φ₀ cos θ(t) (maxima, the cycle
starts, where θ = 2πk), the pendulum angle γ(t) = γ₀(1 − e^{−t/T}) + A sin(2·θ(t) + ψ)
(oscillatory test) and the load-cell force (fixed test). The sensors see it as the bench
does: a 2¹⁶-count encoder at 1 kHz, six markers at 200 Hz in a rotated and offset tracker
frame with 0.1 mm noise, a noisy offset load cell at 1 kHz, a stroboscope at 2 Hz rounded
to 0.1 Hz.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from bifr_bench.estimation import EstimatorSettings

RHO, SPAN, WING_AREA = 1.2, 0.1, 0.003          # kg/m³, R m, S m²
PHI_0 = 0.5                                      # rad
ROD_LENGTH, ROBOT_MASS, ROD_MASS = 0.35, 0.02, 0.01
ROD_MARKERS = (0.05, 0.25)                       # s₁, s₂, m
WING_ROOT, WING_MARKERS = 0.01, (0.01, 0.06)     # w, ρ₃, ρ₄, m
HORIZON = ((-0.10, 0.05, -0.40), (0.10, 0.05, -0.40))
MARKER_NOISE = 1e-4                              # m
COUNTS = 2 ** 16


def thrust_coefficient(thrust: float, frequency: float) -> float:
    """Model A's C_T = T / (½ρ(2πfRΦ)²SN) with Φ = 2φ₀, N = 2."""
    return thrust / (0.5 * RHO * (2 * np.pi * frequency * SPAN * 2 * PHI_0) ** 2 * WING_AREA * 2)


def settings(setup: str = 'oscillatory', **overrides: object) -> EstimatorSettings:
    """Settings of the synthetic bench."""
    base = EstimatorSettings(setup=setup, robot_model='A', rod_length=ROD_LENGTH,
                             robot_mass=ROBOT_MASS, rod_mass=ROD_MASS,
                             thrust_coefficient=thrust_coefficient)
    return replace(base, **overrides) if overrides else base


def rotation(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """R = Rz(yaw)·Ry(pitch)·Rx(roll), shape (3, 3)."""
    cr, sr, cp, sp, cy, sy = (np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch),
                              np.cos(yaw), np.sin(yaw))
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def marker_positions(pendulum_angle: np.ndarray, flapping_angle: np.ndarray) -> np.ndarray:
    """Exact positions in the bench frame (docs/interfaces.md), m, shape (n, 6, 3)."""
    n = pendulum_angle.size
    rod = np.stack([np.sin(pendulum_angle), np.zeros(n), -np.cos(pendulum_angle)], axis=-1)
    y_hat = np.array([0.0, 1.0, 0.0])
    edge = np.cos(flapping_angle)[:, None] * y_hat - np.sin(flapping_angle)[:, None] * rod
    root = ROD_LENGTH * rod + WING_ROOT * y_hat
    positions = np.empty((n, 6, 3))
    positions[:, 0] = ROD_MARKERS[0] * rod
    positions[:, 1] = ROD_MARKERS[1] * rod
    positions[:, 2] = root + WING_MARKERS[0] * edge
    positions[:, 3] = root + WING_MARKERS[1] * edge
    positions[:, 4:] = np.asarray(HORIZON)
    return positions


@dataclass
class Run:
    """One synthetic run: the truth and what the sensors deliver."""

    setup: str
    duration: float
    frequency: float
    gamma_0: float
    rise_time: float
    vibration: float
    mean_force: float
    force_offset: float
    rest: float
    ramp: float
    seed: int
    step_time: float = np.inf      # s: the operating point changes here…
    gamma_1: float = 0.0           # rad: …to this mean angle (oscillatory test)
    encoder: tuple[np.ndarray, np.ndarray] = field(init=False)
    load_cell: tuple[np.ndarray, np.ndarray] = field(init=False)
    markers: tuple[np.ndarray, np.ndarray, np.ndarray] = field(init=False)
    stroboscope: tuple[np.ndarray, np.ndarray] = field(init=False)

    def __post_init__(self) -> None:
        rng = np.random.default_rng(self.seed)
        # θ(t) on a fine grid: at rest until ``rest``, then f ramps from 0.7 f to f.
        self._fine = np.arange(0.0, self.duration + 0.01, 1e-5)
        since = np.clip(self._fine - self.rest, 0, None)
        rate = np.where(self._fine < self.rest, 0.0,
                        self.frequency * (1 - 0.3 * np.exp(-since / self.ramp))
                        if self.ramp > 0 else self.frequency)
        self._theta = 2 * np.pi * np.concatenate(
            ([0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(self._fine))))
        self._rate = rate
        t = np.arange(0.0, self.duration, 1e-3)
        self.encoder = (t, np.round(self.pendulum_angle(t) / (2 * np.pi / COUNTS))
                        * (2 * np.pi / COUNTS))
        self.load_cell = (t, self.force(t) + self.force_offset
                          + rng.normal(0.0, 0.01 * max(self.mean_force, 0.01), t.size))
        tm = np.arange(0.0, self.duration, 1 / 200)
        pose = rotation(0.05, -0.08, 0.6)
        offset = np.array([1.2, -0.4, 0.9])
        positions = marker_positions(self.pendulum_angle(tm), self.flapping_angle(tm))
        positions = positions @ pose.T + offset + rng.normal(0.0, MARKER_NOISE, (tm.size, 6, 3))
        self.markers = (tm, positions, np.ones((tm.size, 6), dtype=bool))
        ts = np.arange(0.25, self.duration, 0.5)
        self.stroboscope = (ts, np.round(self.frequency_at(ts), 1))

    def theta(self, t: np.ndarray) -> np.ndarray:
        """Flapping phase θ, rad."""
        return np.interp(t, self._fine, self._theta)

    def frequency_at(self, t: np.ndarray) -> np.ndarray:
        """Instantaneous flapping frequency, Hz."""
        return np.interp(t, self._fine, self._rate)

    def cycle_starts(self) -> np.ndarray:
        """True maxima of φ (θ = 2πk after the rest), s."""
        k = np.arange(1, int(self._theta[-1] / (2 * np.pi)) + 1)
        return np.interp(2 * np.pi * k, self._theta, self._fine)

    def flapping_angle(self, t: np.ndarray) -> np.ndarray:
        """φ, rad."""
        return PHI_0 * np.cos(self.theta(t))

    def pendulum_angle(self, t: np.ndarray) -> np.ndarray:
        """γ, rad (0 in the fixed test)."""
        if self.setup == 'fixed':
            return np.zeros_like(t)
        after = np.clip(t - self.step_time, 0, None)
        step = np.where(t < self.step_time, 0.0,
                        (self.gamma_1 - self.gamma_0) * (1 - np.exp(-after / self.rise_time)))
        return (self.gamma_0 * (1 - np.exp(-t / self.rise_time)) + step
                + self.vibration * np.sin(2 * self.theta(t) + 0.7))

    def delta_v(self, t: np.ndarray) -> np.ndarray:
        """Analytic Δv = l·γ̇, m/s (constant f after the ramp)."""
        omega = 2 * np.pi * self.frequency_at(t)
        rate = (self.gamma_0 / self.rise_time * np.exp(-t / self.rise_time)
                + self.vibration * 2 * omega * np.cos(2 * self.theta(t) + 0.7))
        return ROD_LENGTH * rate

    def force(self, t: np.ndarray) -> np.ndarray:
        """True thrust on the load cell, N: zero at rest, whole-cycle mean ``mean_force``."""
        theta = self.theta(t)
        flapping = self.mean_force * (1 + 0.8 * np.sin(2 * theta) + 0.3 * np.sin(theta + 0.4))
        return np.where(t < self.rest, 0.0, flapping)


def oscillatory_run(duration: float = 10.0, seed: int = 1) -> Run:
    """Pendulum rising to γ₀ = 0.3 rad (T = 0.4 s), vibrating 5 mrad at 2f, f = 6 Hz."""
    return Run('oscillatory', duration, 6.0, 0.3, 0.4, 5e-3, 0.0, 0.0, 0.0, 0.0, seed)


def fixed_run(duration: float = 8.0, seed: int = 2) -> Run:
    """Load cell, 1 s at rest (tare), then f ramping to 6 Hz, mean thrust 0.07 N."""
    return Run('fixed', duration, 6.0, 0.0, 1.0, 0.0, 0.07, 0.15, 1.0, 0.3, seed)


@dataclass
class Collected:
    """Everything a sequence of outputs carried, concatenated."""

    cycles: list
    means: list
    delta_v_time: np.ndarray
    delta_v: np.ndarray
    delta_v_angle: np.ndarray
    diagnostics: list


def collect(outputs: list) -> Collected:
    """Concatenate the outputs of an estimator run."""
    batches = [o.delta_v for o in outputs if o.delta_v is not None]
    return Collected(
        cycles=[c for o in outputs for c in o.cycles],
        means=[m for o in outputs for m in o.mean_thrust],
        delta_v_time=np.concatenate([b.time for b in batches]) if batches else np.empty(0),
        delta_v=np.concatenate([b.delta_v for b in batches]) if batches else np.empty(0),
        delta_v_angle=(np.concatenate([b.pendulum_angle for b in batches]) if batches
                       else np.empty(0)),
        diagnostics=[o.diagnostics for o in outputs])


def true_mean_thrust(gamma_0: float) -> float:
    """(m + m_r/2)·g·sin γ₀, N."""
    return (ROBOT_MASS + ROD_MASS / 2) * 9.80665 * np.sin(gamma_0)
