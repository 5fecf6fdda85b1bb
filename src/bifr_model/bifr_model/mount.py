"""Mechanics of the pendulum with a compliant mount: the swing γ and the mount deflection q.

Coordinates (docs/bench.md): γ is the angle of the rod at the hinge (what the encoder
reads); q is the deflection of the robot along the swing's tangent t̂ relative to the
rod's straight line through the hinge at angle γ. The robot's mount point is at
P = l·d̂(γ) + q·t̂(γ), d̂ = (sin γ, 0, −cos γ), t̂ = dd̂/dγ, and moves at
v_P = (l·γ̇ + q̇)·t̂ (the term −q·γ̇·d̂ along the rod is second order in the small
deflection and dropped, consistently in the kinetic and the potential energy, so the model
below is an exact Lagrangian system of its own).

With x = (γ, q), the kinetic energy is ½ẋᵀMẋ with the constant mass matrix

    M = [[(m + m_r/3)l²,  μ₁₂·l], [μ₁₂·l,  μ₂₂]],

the potential U = −W·l·cos γ + g·μ_g·q·sin γ + ½k·q², W = (m + m_r/2)g, and the dampers
dissipate c_h·γ̇² + c_m·q̇². The mount kinds differ in μ₁₂, μ₂₂, μ_g and k:

* ``spring``: a massless spring–damper between the rod's end and the robot (a flexure),
  k given; μ₁₂ = μ₂₂ = μ_g = m.
* ``rod``: the rod's first bending mode in the Rayleigh–Ritz approximation with the static
  cantilever shape ψ(ξ) = (3ξ² − ξ³)/2, ξ = s/l, measured from the hinge's tangent line
  (the encoder's γ): k = 3EI/l³, I = πd⁴/64, μ₁₂ = m + (11/40)m_r, μ₂₂ = m + (33/140)m_r,
  μ_g = m + (3/8)m_r (∫ξψ, ∫ψ², ∫ψ over the rod).
* ``rigid``: q ≡ 0 — the pendulum of the first version.

The robot's mass m (wings included) is lumped at P; its own rotation with the rod's tip
slope is neglected (ASSUMPTION, docs/bench.md). The thrust axis e_T makes the angle β
with t̂ (``bench.stroke_plane_angle_deg``), so Δv = v_P·e_T = (l·γ̇ + q̇)·cos β and the
thrust's generalized force is T·cos β·(l, 1).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .config import BenchModelConfig
from .errors import InputError

Array = NDArray[np.float64]

#: Rayleigh–Ritz integrals of the cantilever shape ψ(ξ) = (3ξ² − ξ³)/2 over ξ ∈ [0, 1]
ROD_COUPLING = 11.0 / 40.0        # ∫ξψ dξ
ROD_MODAL_MASS = 33.0 / 140.0     # ∫ψ² dξ
ROD_GRAVITY = 3.0 / 8.0           # ∫ψ dξ


@dataclass(frozen=True)
class MountMechanics:
    """The 2-DOF pendulum's constant matrices (SI units).

    Attributes:
        kind: ``rigid``, ``spring`` or ``rod``.
        length: l (m).
        swing_inertia: M₁₁ = (m + m_r/3)l² (kg·m²).
        coupling: M₁₂ = μ₁₂·l (kg·m).
        modal_mass: M₂₂ = μ₂₂ (kg).
        weight: W = (m + m_r/2)g (N), the swing's gravity moment is W·l·sin γ.
        gravity_mass: μ_g (kg): the deflection's gravity force is g·μ_g·sin γ.
        gravity: g (m/s²).
        stiffness: k (N/m), 0 for the rigid mount.
        hinge_damping: c_h (N·m·s/rad).
        mount_damping: c_m (N·s/m).
        thrust_cos: cos β; thrust_sin: sin β.
    """

    kind: str
    length: float
    swing_inertia: float
    coupling: float
    modal_mass: float
    weight: float
    gravity_mass: float
    gravity: float
    stiffness: float
    hinge_damping: float
    mount_damping: float
    thrust_cos: float
    thrust_sin: float

    @property
    def compliant(self) -> bool:
        """Whether the mount has its own degree of freedom q."""
        return self.kind != 'rigid'

    def mass_matrix(self) -> Array:
        """M (2, 2)."""
        return np.array([[self.swing_inertia, self.coupling],
                         [self.coupling, self.modal_mass]])

    def stiffness_matrix(self, angle: float = 0.0, deflection: float = 0.0) -> Array:
        """K = ∂²U/∂x² at (γ rad, q m), shape (2, 2) (N·m/rad, N/rad, N/m)."""
        g_mu = self.gravity * self.gravity_mass
        return np.array([
            [self.weight * self.length * math.cos(angle) - g_mu * deflection * math.sin(angle),
             g_mu * math.cos(angle)],
            [g_mu * math.cos(angle), self.stiffness]])

    def damping_matrix(self) -> Array:
        """C (2, 2)."""
        return np.diag([self.hinge_damping, self.mount_damping])

    def energy(self, angle: Array, deflection: Array, rate: Array, deflection_rate: Array
               ) -> Array:
        """Mechanical energy ½ẋᵀMẋ + U (J), U = 0 hanging at rest, vectorised over states
        γ (rad), q (m), γ̇ (rad/s), q̇ (m/s) of one shape."""
        g, q, v, w = (np.asarray(a, dtype=float) for a in (angle, deflection, rate,
                                                           deflection_rate))
        kinetic = 0.5 * (self.swing_inertia * v * v + 2.0 * self.coupling * v * w
                         + self.modal_mass * w * w)
        potential = (self.weight * self.length * (1.0 - np.cos(g))
                     + self.gravity * self.gravity_mass * q * np.sin(g)
                     + 0.5 * self.stiffness * q * q)
        return np.asarray(kinetic + potential, dtype=np.float64)


@dataclass(frozen=True)
class Modes:
    """Linear modes about the hanging equilibrium, swing first, compliant second.

    Attributes:
        frequency: undamped natural frequencies (Hz), shape (2,).
        damped_frequency: |Im λ|/2π of the damped eigenvalues (Hz), shape (2,).
        damping_ratio: ζ = −Re λ/|λ|, shape (2,) (NaN for an over-damped mode).
        shape: undamped mode shapes (γ, q) as columns, shape (2, 2), q = 1 for the
            compliant mode, γ = 1 for the swing.
    """

    frequency: Array
    damped_frequency: Array
    damping_ratio: Array
    shape: Array


def _undamped(mass: Array, stiffness: Array) -> tuple[Array, Array]:
    # det(K − λM) = 0 as a λ² + b λ + c = 0, in closed form
    a = np.linalg.det(mass)
    b = -(stiffness[0, 0] * mass[1, 1] + stiffness[1, 1] * mass[0, 0]
          - 2.0 * stiffness[0, 1] * mass[0, 1])
    c = np.linalg.det(stiffness)
    root = math.sqrt(max(b * b - 4.0 * a * c, 0.0))
    lam = np.array([(-b - root) / (2.0 * a), (-b + root) / (2.0 * a)])
    shape = np.empty((2, 2))
    # swing: γ = 1, q from row 2; compliant: q = 1, γ from row 2
    shape[:, 0] = (1.0, -(stiffness[1, 0] - lam[0] * mass[1, 0])
                   / (stiffness[1, 1] - lam[0] * mass[1, 1]))
    shape[:, 1] = (-(stiffness[1, 1] - lam[1] * mass[1, 1])
                   / (stiffness[1, 0] - lam[1] * mass[1, 0]), 1.0)
    return lam, shape


def mount_modes(mechanics: MountMechanics) -> Modes:
    """Natural frequencies, damping ratios and shapes of the linearised 2-DOF pendulum
    hanging at rest (γ = q = 0), from the closed-form 2×2 eigenproblem and the
    eigenvalues of the damped 4×4 state matrix."""
    if not mechanics.compliant:
        raise InputError('the rigid mount has one mode only (bench.mount = rigid)')
    mass, stiffness = mechanics.mass_matrix(), mechanics.stiffness_matrix()
    lam, shape = _undamped(mass, stiffness)
    inverse = np.linalg.inv(mass)
    state = np.block([[np.zeros((2, 2)), np.eye(2)],
                      [-inverse @ stiffness, -inverse @ mechanics.damping_matrix()]])
    eig = np.linalg.eigvals(state)
    oscillating = eig[eig.imag > 0]
    omega = np.sqrt(lam)
    damped, ratio = np.zeros(2), np.full(2, np.nan)
    # each oscillating pair belongs to the undamped mode nearest in |λ|; an over-damped
    # mode has none (damped frequency 0, damping ratio NaN)
    for value in oscillating:
        mode = int(np.argmin(np.abs(np.abs(value) - omega)))
        damped[mode] = abs(value.imag) / (2 * np.pi)
        ratio[mode] = -value.real / abs(value)
    return Modes(omega / (2 * np.pi), damped, ratio, shape)


def _parts(config: BenchModelConfig) -> tuple[float, float, float, float, float, float]:
    robot, bench = config.robot, config.bench
    m, m_r, l = robot.mass, bench.rod_mass, bench.rod_length
    if bench.mount == 'rod':
        area_moment = math.pi * bench.rod_diameter**4 / 64.0
        stiffness = 3.0 * bench.rod_youngs_modulus * area_moment / l**3
        return (m + ROD_COUPLING * m_r, m + ROD_MODAL_MASS * m_r, m + ROD_GRAVITY * m_r,
                stiffness, m, m_r)
    stiffness = bench.mount_stiffness if bench.mount == 'spring' else 0.0
    return m, m, m, stiffness, m, m_r


def mount_mechanics(config: BenchModelConfig) -> MountMechanics:
    """The matrices of the configured bench (``bench.mount`` and its parameters).

    The mount's damper c_m is set so that, alone, it gives the compliant mode of the
    undamped system the damping ratio ζ_m = ``bench.mount_damping_ratio``:
    c_m = 2ζ_m·ω_c·m_c with m_c = φᵀMφ the modal mass of the shape φ = (φ_γ, 1).
    """
    bench = config.bench
    mu12, mu22, mu_g, stiffness, m, m_r = _parts(config)
    l = bench.rod_length
    beta = bench.stroke_plane_angle
    mechanics = MountMechanics(
        kind=bench.mount, length=l, swing_inertia=(m + m_r / 3.0) * l * l,
        coupling=mu12 * l, modal_mass=mu22, weight=(m + 0.5 * m_r) * bench.gravity,
        gravity_mass=mu_g, gravity=bench.gravity, stiffness=stiffness,
        hinge_damping=bench.hinge_damping, mount_damping=0.0,
        thrust_cos=math.cos(beta), thrust_sin=math.sin(beta))
    if not mechanics.compliant:
        return mechanics
    lam, shape = _undamped(mechanics.mass_matrix(), mechanics.stiffness_matrix())
    phi = shape[:, 1]
    modal_mass = float(phi @ mechanics.mass_matrix() @ phi)
    damping = 2.0 * bench.mount_damping_ratio * math.sqrt(lam[1]) * modal_mass
    return MountMechanics(**{**mechanics.__dict__, 'mount_damping': damping})


def compliant_frequency(config: BenchModelConfig) -> float:
    """f_n (Hz): undamped frequency of the compliant mode, hanging at rest."""
    return float(mount_modes(mount_mechanics(config)).frequency[1])


def stiffness_for_frequency(config: BenchModelConfig, natural_frequency: float) -> float:
    """The mount stiffness k (N/m) that puts the compliant mode at f_n (Hz), the other
    parameters of the configured compliant mount kept (closed form of det(K − ω²M) = 0:
    k = ω²M₂₂ + (K₁₂ − ω²M₁₂)²/(K₁₁ − ω²M₁₁))."""
    if config.bench.mount == 'rigid':
        raise InputError('bench.mount = rigid has no stiffness to choose (use spring or rod)')
    mech = mount_mechanics(config)
    lam = (2.0 * math.pi * natural_frequency)**2
    k11 = mech.weight * mech.length
    k12 = mech.gravity * mech.gravity_mass
    if not lam * mech.swing_inertia > k11:
        raise InputError(f'natural frequency {natural_frequency!r} Hz is not above the '
                         f'swing mode ({math.sqrt(k11 / mech.swing_inertia) / 2 / math.pi:.3g} '
                         f'Hz)')
    return (lam * mech.modal_mass
            + (k12 - lam * mech.coupling)**2 / (k11 - lam * mech.swing_inertia))


def with_natural_frequency(config: BenchModelConfig, natural_frequency: float
                           ) -> BenchModelConfig:
    """A copy of a compliant configuration whose compliant mode is at f_n (Hz): the
    spring's k, or the rod's E (k = 3EI/l³), is changed; everything else is kept."""
    k = stiffness_for_frequency(config, natural_frequency)
    bench = config.bench
    if bench.mount == 'spring':
        return config.replace(bench=dataclasses.replace(bench, mount_stiffness=k))
    area_moment = math.pi * bench.rod_diameter**4 / 64.0
    modulus = k * bench.rod_length**3 / (3.0 * area_moment)
    return config.replace(bench=dataclasses.replace(bench, rod_youngs_modulus=modulus))
