"""Inertia of flat-plate wings and the reaction they exert on the robot's body.

Body frame (right-handed, components in this order): e_T the thrust axis (the stroke
plane's normal), e_y lateral, e_u in the stroke plane, away from the rod's end. A wing's
leading-edge spar points along ê(φ) = cos φ·e_y + sin φ·e_u from the root at the mount
point P, and sweeps along ŝ = dê/dφ. A section at r pitches about the spar by η(r,t): its
chord runs from the leading edge to the trailing edge along −x̂, x̂ = cos η·e_T − sin η·ŝ
(the section frame of :mod:`bifr_model.aerodynamics`: the thrust direction is (cos η, −sin η)
and ŝ = (−sin η, −cos η) in it), so at η = 0 the chord lies along the thrust axis with the
trailing edge downstream, and the leading edge leads on both strokes.

Flat plate of areal density σ: a blade element (r, dr, chord c) has mass σc·dr, first
chordwise moment σc²/2·dr and second σc³/3·dr. Model A's second wing is the first
mirrored in e_y; Model B's four wings are the first and its mirrors in e_u (its partner:
φ is measured from the clap plane e_T–e_y), in e_y and in both. The wings move relative to a
body frame that translates with P; the body's slow rotation with the rod (γ̇ ≪ φ̇) is
neglected in the relative motion (ASSUMPTION, docs/bench.md).

The reaction of the wings on the body is minus the rate of change of their linear and
angular momentum: F = −Σ∫ä dm, M_P = −d/dt Σ∫p × ṗ dm = −Σ∫p × ä dm, both in closed form
from φ, φ̇, φ̈, η, η̇, η̈.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .config import BenchModelConfig, RobotConfig
from .geometry import BladeElements, blade_elements
from .kinematics import SpinUp, flapping_profile, flapping_state, pitch_basis, pitch_matrix

Array = NDArray[np.float64]

# mirror images of the first wing: (diagonal of the reflection, its determinant)
_MIRRORS = {'A': ((1.0, 1.0, 1.0), (1.0, -1.0, 1.0)),
            'B': ((1.0, 1.0, 1.0), (1.0, -1.0, 1.0), (1.0, 1.0, -1.0), (1.0, -1.0, -1.0))}


@dataclass(frozen=True)
class WingMassProperties:
    """One flat-plate wing at η = 0 in the wing frame (span x̂_w from the root along the
    spar, chordwise ŷ_w from the leading edge towards the trailing edge, ẑ_w normal).

    Attributes:
        mass: m_w = σS (kg).
        center_of_mass: (r̄, ξ̄, 0) (m) from the root's leading edge.
        inertia: inertia tensor about the root's leading edge (kg·m²), shape (3, 3).
    """

    mass: float
    center_of_mass: Array
    inertia: Array


def wing_mass_properties(robot: RobotConfig, elements: BladeElements) -> WingMassProperties:
    """Mass, centre of mass and inertia tensor of one wing from σ, c(r) and the elements."""
    sigma = robot.wing_areal_density
    r, c, dr = elements.radius, elements.chord, elements.width
    mass = sigma * float(np.sum(c * dr))
    first_r = sigma * float(np.sum(r * c * dr))
    first_xi = sigma * float(np.sum(0.5 * c * c * dr))
    second_r = sigma * float(np.sum(r * r * c * dr))
    second_xi = sigma * float(np.sum(c**3 / 3.0 * dr))
    product = sigma * float(np.sum(r * 0.5 * c * c * dr))
    com = np.array([first_r / mass, first_xi / mass, 0.0]) if mass > 0 else np.zeros(3)
    inertia = np.array([[second_xi, -product, 0.0],
                        [-product, second_r, 0.0],
                        [0.0, 0.0, second_r + second_xi]])
    return WingMassProperties(mass, com, inertia)


@dataclass(frozen=True)
class WingKinematics:
    """Flapping and pitch of the first wing at n_t instants (rad, rad/s, rad/s²).

    φ, φ̇, φ̈ have shape (n_t,); η, η̇, η̈ shape (n_r, n_t).
    """

    phi: Array
    phi_rate: Array
    phi_accel: Array
    eta: Array
    eta_rate: Array
    eta_accel: Array


def wing_kinematics(config: BenchModelConfig, elements: BladeElements, theta: ArrayLike,
                    omega: ArrayLike, omega_rate: ArrayLike) -> WingKinematics:
    """φ and η with their first two time derivatives from the phase θ (rad), θ̇ (rad/s) and
    θ̈ (rad/s²), each shape (n_t,) (θ̇, θ̈ broadcast)."""
    theta = np.atleast_1d(np.asarray(theta, dtype=float))
    omega = np.broadcast_to(np.asarray(omega, dtype=float), theta.shape)
    omega_rate = np.broadcast_to(np.asarray(omega_rate, dtype=float), theta.shape)
    phi, phi_rate, phi_accel = flapping_state(flapping_profile(config.robot), theta, omega,
                                              omega_rate)
    r = elements.radius
    coefficients = np.stack([r, r * r, r * r * r], axis=1) @ pitch_matrix(
        config.aerodynamics.pitch)
    basis, slope = pitch_basis(theta)
    curvature = -basis * np.array([0.0, 1.0, 1.0, 4.0, 4.0])[:, None]
    eta = coefficients @ basis
    eta_theta = coefficients @ slope
    eta_rate = eta_theta * omega
    eta_accel = (coefficients @ curvature) * omega * omega + eta_theta * omega_rate
    return WingKinematics(phi, phi_rate, phi_accel, eta, eta_rate, eta_accel)


@dataclass(frozen=True)
class WingReaction:
    """Force and moment of all wings on the body, body-frame components (T, y, u).

    Attributes:
        force: F (N), shape (3, n_t).
        moment: M about the mount point P (N·m), shape (3, n_t).
    """

    force: Array
    moment: Array


def wing_reaction(config: BenchModelConfig, elements: BladeElements,
                  kinematics: WingKinematics) -> WingReaction:
    """The inertial reaction of the flapping and pitching wings on the body."""
    sigma = config.robot.wing_areal_density
    n_t = kinematics.phi.shape[0]
    if sigma == 0.0:
        return WingReaction(np.zeros((3, n_t)), np.zeros((3, n_t)))
    k = kinematics
    r, c, dr = elements.radius[:, None], elements.chord[:, None], elements.width[:, None]
    mass = sigma * c * dr                  # (n_r, 1)
    first = 0.5 * sigma * c * c * dr       # chordwise first moment
    second = sigma * c**3 / 3.0 * dr       # chordwise second moment
    # Components in the wing's own right-handed basis (e_T, ê, ŝ) (e_T × ê = ŝ), where
    # ê = (0, 1, 0), ŝ = (0, 0, 1), ë = (0, −φ̇², φ̈) per unit radius, x̂ = (cos η, 0, −sin η)
    # and x̂̈ = (a_T, a_e, a_s); the cross products are written out.
    rate_sq = k.phi_rate * k.phi_rate
    ce, se = np.cos(k.eta), np.sin(k.eta)
    eta_rate_sq = k.eta_rate * k.eta_rate
    a_t = -(ce * eta_rate_sq + se * k.eta_accel)
    a_s = se * eta_rate_sq - ce * k.eta_accel + se * rate_sq
    a_e = 2.0 * ce * k.eta_rate * k.phi_rate + se * k.phi_accel
    mass_r, first_r = (mass * r)[:, 0], (first * r)[:, 0]
    first_, second_ = first[:, 0], second[:, 0]
    # ∫ä dm: p = r ê − ξ x̂
    accel_t = -(first_ @ a_t)
    accel_e = -mass_r.sum() * rate_sq - first_ @ a_e
    accel_s = mass_r.sum() * k.phi_accel - first_ @ a_s
    # ∫p × ä dm = Σ m r² ê×ë − s₁ r (ê×x̂̈ + x̂×ë) + s₂ x̂×x̂̈
    spin_t = ((mass_r * r[:, 0]).sum() * k.phi_accel
              - first_r @ (a_s - se * rate_sq) + second_ @ (se * a_e))
    spin_e = first_r @ (ce * k.phi_accel) - second_ @ (se * a_t + ce * a_s)
    spin_s = -first_r @ (-a_t - ce * rate_sq) + second_ @ (ce * a_e)
    cp, sp = np.cos(k.phi), np.sin(k.phi)
    # back to the body frame (T, y, u): y = e·cos φ − s·sin φ, u = e·sin φ + s·cos φ
    accel = np.stack([accel_t, accel_e * cp - accel_s * sp, accel_e * sp + accel_s * cp])
    spin = np.stack([spin_t, spin_e * cp - spin_s * sp, spin_e * sp + spin_s * cp])
    force = np.zeros((3, n_t))
    moment = np.zeros((3, n_t))
    for diagonal in _MIRRORS[config.robot.model]:
        mirror = np.array(diagonal)[:, None]
        det = float(np.prod(diagonal))
        force -= mirror * accel
        moment -= det * mirror * spin
    return WingReaction(force, moment)


def bench_wing_reaction(config: BenchModelConfig, time: ArrayLike,
                        frequency: float | None = None, spin_up_time: float | None = None
                        ) -> WingReaction:
    """The wings' reaction at bench times t (s), spin-up included (vectorised)."""
    f = config.bench.flapping_frequency if frequency is None else float(frequency)
    spin = config.bench.spin_up_time if spin_up_time is None else float(spin_up_time)
    elements = blade_elements(config.robot, config.aerodynamics.blade_elements)
    theta, omega, omega_rate = SpinUp(f, spin).evaluate(np.atleast_1d(
        np.asarray(time, dtype=float)))
    return wing_reaction(config, elements, wing_kinematics(config, elements, theta, omega,
                                                           omega_rate))
