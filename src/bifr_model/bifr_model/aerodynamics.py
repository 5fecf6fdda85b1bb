"""Quasi-steady blade-element thrust of flapping wings (Berman & Wang 2007; the paper).

Per unit span (section frame x along the chord, y normal to it, both at the leading edge):

    T′ = F′x cos η − F′y sin η
    F′x = −ρΓv_y − m11 a_x − F′v_x,        F′y = ρΓv_x − m22 a_y − F′v_y
    Γ = −½C_t c|v| sin 2α + ½C_R c² η̇,      F′v = ½ρ c C_D |v| (v_x, v_y),  C_D = 2C_t sin²α
    m11 = ¼πρa²,  m22 = ¼πρc²,  α = atan(v_y/v_x)
    v_x = Δv cos η − rφ̇ sin η,  v_y = −Δv sin η − rφ̇ cos η,  a = d/dt (v_x, v_y)

Sign of Δv: the thrust direction in the section frame is e = (cos η, −sin η), and
(v_x, v_y) = Δv·e + rφ̇·(−sin η, −cos η) with the drag opposing v, so v is the velocity of
the section through the air and Δv > 0 means the robot moves in the direction of its own
thrust (on the pendulum: γ increasing).

Evaluated without arctangent: sin 2α = 2v_xv_y/|v|² and sin²α = v_y²/|v|² hold in every
quadrant. With w = rφ̇, |v|² = Δv² + w² and the projection onto e simplifies exactly to

    T′ = −ρC_t c |v| sin η (Δv sin η + w cos η) + ½ρC_R c² η̇ w
         + m11 (ẇ sη cη + w η̇ cη² − Δv̇ cη² + Δv η̇ sη cη)
         − m22 (ẇ sη cη − w η̇ sη² + Δv̇ sη² + Δv η̇ sη cη)

(sη = sin η, cη = cos η), i.e. T = Σ |v|(PΔv + Q) + A + BΔv + M_aΔv̇ over the elements:
the added-mass part is linear in Δv̇ with M_a = −Σ(m11 cη² + m22 sη²)dr ≤ 0, which the
pendulum integrator moves to its inertia. The four-wing model replaces ½C_R c²η̇ by
½C_F c²η̇_fling while η̇_fling > 0 (blended over a small opening angle, see
:mod:`bifr_model.interaction`) and c by c_eff in m22.
Total thrust = N × the spanwise integral.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .config import AerodynamicsConfig, RobotConfig
from .geometry import BladeElements
from .interaction import clap_and_peel
from .kinematics import pitch_angle

Array = NDArray[np.float64]


@dataclass(frozen=True)
class SectionLoads:
    """Per-unit-span thrust of every blade element along a time history, in the form
    T′ = |v|(pΔv + q) + rotational + am_rest + am_dv·Δv + am_dvdot·Δv̇.

    All attributes have shape (n_r, n_t), in N/m per the unit of the factor they multiply.

    Attributes:
        speed: w = rφ̇ (m/s).
        p: −ρC_t c sin²η (N·s²/m³), multiplies |v|·Δv.
        q: −ρC_t c sin η cos η · w (N·s/m²), multiplies |v|.
        rotational: ρΓ_rot w, Γ_rot = ½C_R c²η̇ (or ½C_F c²η̇_fling) (N/m).
        am_rest: added-mass thrust with Δv = Δv̇ = 0 (N/m).
        am_dv: coefficient of Δv in the added-mass thrust (N·s/m²).
        am_dvdot: coefficient of Δv̇, −(m11 cos²η + m22 sin²η) (kg/m).
    """

    speed: Array
    p: Array
    q: Array
    rotational: Array
    am_rest: Array
    am_dv: Array
    am_dvdot: Array

    def thrust_per_span(self, delta_v: ArrayLike = 0.0, delta_v_rate: ArrayLike = 0.0
                        ) -> Array:
        """T′ (N/m), shape (n_r, n_t), for Δv (m/s) and Δv̇ (m/s²) of shape () or (n_t,)."""
        dv = np.asarray(delta_v, dtype=float)
        speed = np.sqrt(dv * dv + self.speed * self.speed)
        return np.asarray(speed * (self.p * dv + self.q) + self.rotational
                          + self.added_mass_per_span(dv, delta_v_rate), dtype=np.float64)

    def added_mass_per_span(self, delta_v: ArrayLike = 0.0, delta_v_rate: ArrayLike = 0.0
                            ) -> Array:
        """The added-mass part of T′ (N/m), shape (n_r, n_t)."""
        return np.asarray(self.am_rest + self.am_dv * np.asarray(delta_v, dtype=float)
                          + self.am_dvdot * np.asarray(delta_v_rate, dtype=float),
                          dtype=np.float64)


@dataclass(frozen=True)
class ThrustTerms:
    """Total thrust of the robot, T = Σ_r |v|(PΔv + Q) + A + BΔv + M_a Δv̇.

    Attributes:
        speed: w = rφ̇ per element (m/s), shape (n_r, n_t).
        p: N·dr·p per element, shape (n_r, n_t).
        q: N·dr·q per element, shape (n_r, n_t).
        offset: A (N), shape (n_t,): rotational and added-mass thrust at Δv = Δv̇ = 0.
        slope: B (N·s/m), shape (n_t,): added-mass thrust per unit Δv.
        added_mass: M_a (kg), shape (n_t,), ≤ 0: thrust per unit Δv̇.
    """

    speed: Array
    p: Array
    q: Array
    offset: Array
    slope: Array
    added_mass: Array

    def rest(self, delta_v: ArrayLike = 0.0) -> Array:
        """T_rest(t, Δv) = T − M_aΔv̇ (N), shape (n_t,)."""
        dv = np.asarray(delta_v, dtype=float)
        if not np.any(dv):
            circulatory = np.einsum('rt,rt->t', np.abs(self.speed), self.q)
        else:
            speed = np.sqrt(dv * dv + self.speed * self.speed)
            circulatory = np.einsum('rt,rt->t', speed, self.p * dv + self.q)
        return np.asarray(circulatory + self.offset + self.slope * dv, dtype=np.float64)

    def thrust(self, delta_v: ArrayLike = 0.0, delta_v_rate: ArrayLike = 0.0) -> Array:
        """T(t, Δv, Δv̇) (N), shape (n_t,)."""
        return np.asarray(self.rest(delta_v)
                          + self.added_mass * np.asarray(delta_v_rate, dtype=float),
                          dtype=np.float64)


def section_loads(robot: RobotConfig, aerodynamics: AerodynamicsConfig,
                  elements: BladeElements, air_density: float,
                  flapping_angle: ArrayLike, flapping_rate: ArrayLike,
                  flapping_accel: ArrayLike, phase_angle: ArrayLike,
                  phase_rate: ArrayLike) -> SectionLoads:
    """Per-span load terms of every element along a time history.

    Args:
        robot: the robot (section thickness a, model).
        aerodynamics: coefficients (pitch, C_t, C_R, C_F, interaction).
        elements: blade elements, n_r of them.
        air_density: ρ (kg/m³).
        flapping_angle: φ (rad), shape (n_t,) (used by the four-wing interaction only).
        flapping_rate: φ̇ (rad/s), shape (n_t,).
        flapping_accel: φ̈ (rad/s²), shape (n_t,).
        phase_angle: θ = 2πft (rad), shape (n_t,), the argument of the pitch series.
        phase_rate: θ̇ = 2πf (rad/s), scalar or shape (n_t,).
    """
    rho = air_density
    r = elements.radius[:, None]
    c = elements.chord[:, None]
    eta, eta_rate = pitch_angle(aerodynamics.pitch, elements.radius, phase_angle, phase_rate)
    # In-place arithmetic on few (n_r, n_t) buffers: the cost is dominated by memory
    # traffic, not by the arithmetic, once sin η and cos η are known.
    sin = np.sin(eta)
    cos = np.cos(eta, out=eta)
    sin2 = sin * sin
    sincos = np.multiply(sin, cos, out=sin)
    speed = r * np.asarray(flapping_rate, dtype=float)
    speed_rate = r * np.asarray(flapping_accel, dtype=float)
    m11 = 0.25 * np.pi * rho * robot.section_thickness**2
    chord_sq = c * c
    rotation = aerodynamics.rotational_coefficient * eta_rate
    if aerodynamics.interaction:
        peel = clap_and_peel(flapping_angle, flapping_rate, aerodynamics.interaction_angle,
                             aerodynamics.peel_chord_fraction, aerodynamics.fling_transition)
        weight = peel.fling_weight
        rotation *= 1.0 - weight
        rotation += weight * (aerodynamics.fling_coefficient * peel.fling_rate)
        m22 = 0.25 * np.pi * rho * chord_sq * peel.chord_factor**2
    else:
        m22 = 0.25 * np.pi * rho * chord_sq
    # m11 cos²η + m22 sin²η and (m11 − m22) sin η cos η
    inertia = np.multiply(m22 - m11, sin2)
    inertia += m11
    difference = np.multiply(m11 - m22, sincos, out=cos)
    lift = -rho * aerodynamics.translational_coefficient * c
    q = np.multiply(sincos, speed, out=sincos)
    q *= lift
    p = np.multiply(sin2, lift, out=sin2)
    rotation *= speed
    rotation *= 0.5 * rho * chord_sq
    am_rest = np.multiply(speed_rate, difference, out=speed_rate)
    coupling = speed * eta_rate
    coupling *= inertia
    am_rest += coupling
    return SectionLoads(
        speed=np.broadcast_to(speed, eta.shape),
        p=p,
        q=q,
        rotational=rotation,
        am_rest=am_rest,
        am_dv=np.multiply(eta_rate, difference, out=difference),
        am_dvdot=np.negative(inertia, out=inertia))


def thrust_terms(robot: RobotConfig, aerodynamics: AerodynamicsConfig,
                 elements: BladeElements, air_density: float,
                 flapping_angle: ArrayLike, flapping_rate: ArrayLike,
                 flapping_accel: ArrayLike, phase_angle: ArrayLike,
                 phase_rate: ArrayLike) -> ThrustTerms:
    """Spanwise-integrated thrust terms of the whole robot (N wings); arguments as
    :func:`section_loads`."""
    loads = section_loads(robot, aerodynamics, elements, air_density, flapping_angle,
                          flapping_rate, flapping_accel, phase_angle, phase_rate)
    weight = robot.wing_count * elements.width
    column = weight[:, None]
    return ThrustTerms(
        speed=loads.speed,
        p=loads.p * column,
        q=loads.q * column,
        offset=weight @ (loads.rotational + loads.am_rest),
        slope=weight @ loads.am_dv,
        added_mass=weight @ loads.am_dvdot)
