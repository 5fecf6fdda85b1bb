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

Model options beyond the paper (``aerodynamics.added_mass``, ``added_mass_reference``,
``rotational_force``; docs/model.md, "Beyond the paper") take :func:`_option_loads`; the
paper's options (the defaults) take the code above, bitwise unchanged. The induced inflow
(``inflow``) is added to Δv by :meth:`ThrustTerms.with_inflow` (:mod:`bifr_model.inflow`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .config import AerodynamicsConfig, RobotConfig
from .geometry import BladeElements
from .interaction import clap_and_peel
from .kinematics import pitch_angle, pitch_basis, pitch_matrix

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
        rotational: thrust of the rotational circulation at Δv = 0: ρΓ_rot w,
            Γ_rot = ½C_R c²η̇ (or ½C_F c²η̇_fling) (N/m); ρΓ_rot w sin²η with
            ``rotational_force: plate_normal``.
        am_rest: added-mass thrust with Δv = Δv̇ = 0 (N/m).
        am_dv: coefficient of Δv in the added-mass thrust (N·s/m²).
        am_dvdot: coefficient of Δv̇, −(m11 cos²η + m22 sin²η) (kg/m).
        rotational_dv: coefficient of Δv in the rotational thrust, −ρΓ_rot sin η cos η
            (N·s/m²), with ``rotational_force: plate_normal``; None (zero) otherwise.
    """

    speed: Array
    p: Array
    q: Array
    rotational: Array
    am_rest: Array
    am_dv: Array
    am_dvdot: Array
    rotational_dv: Array | None = None

    def thrust_per_span(self, delta_v: ArrayLike = 0.0, delta_v_rate: ArrayLike = 0.0
                        ) -> Array:
        """T′ (N/m), shape (n_r, n_t), for Δv (m/s) and Δv̇ (m/s²) of shape () or (n_t,)."""
        dv = np.asarray(delta_v, dtype=float)
        speed = np.sqrt(dv * dv + self.speed * self.speed)
        total = (speed * (self.p * dv + self.q) + self.rotational
                 + self.added_mass_per_span(dv, delta_v_rate))
        if self.rotational_dv is not None:
            total += self.rotational_dv * dv
        return np.asarray(total, dtype=np.float64)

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
        slope: B (N·s/m), shape (n_t,): added-mass (and plate-normal rotational) thrust per
            unit Δv.
        added_mass: M_a (kg), shape (n_t,), ≤ 0: thrust per unit Δv̇.
        inflow: induced inflow v_i (m/s), shape (n_t,), added to Δv (:mod:`bifr_model.inflow`);
            None: still air (the paper).
        inflow_rate: v̇_i (m/s²), shape (n_t,), with ``inflow``.
    """

    speed: Array
    p: Array
    q: Array
    offset: Array
    slope: Array
    added_mass: Array
    inflow: Array | None = None
    inflow_rate: Array | None = None

    def with_inflow(self, velocity: ArrayLike, rate: ArrayLike = 0.0) -> ThrustTerms:
        """The same terms in an induced inflow v_i (m/s) along −e, v̇_i (m/s²): every
        section's velocity along the thrust axis becomes Δv + v_i (and Δv̇ + v̇_i)."""
        shape = self.offset.shape
        return dataclasses.replace(
            self, inflow=np.broadcast_to(np.asarray(velocity, dtype=float), shape),
            inflow_rate=np.broadcast_to(np.asarray(rate, dtype=float), shape))

    def rest(self, delta_v: ArrayLike = 0.0) -> Array:
        """T_rest(t, Δv) = T − M_aΔv̇ (N), shape (n_t,)."""
        dv = np.asarray(delta_v, dtype=float)
        if self.inflow is not None:
            # the air moves at v_i against the thrust: the section's velocity through it
            # along e is Δv + v_i; M_a·v̇_i is known, not part of the state's Δv̇
            assert self.inflow_rate is not None
            return (self._rest(dv + self.inflow)
                    + self.added_mass * self.inflow_rate)
        return self._rest(dv)

    def rest_slope(self, delta_v: ArrayLike = 0.0) -> Array:
        """∂T_rest/∂Δv (N·s/m), shape (n_t,), of the terms without inflow at Δv (m/s)."""
        u = np.broadcast_to(np.asarray(delta_v, dtype=float), self.offset.shape)
        speed = np.sqrt(u * u + self.speed * self.speed)
        # ∂|v|/∂Δv = Δv/|v|, 0 where the section is at rest (Δv = w = 0)
        ratio = np.divide(u, speed, out=np.zeros_like(speed), where=speed > 0.0)
        slope: Array = (np.einsum('rt,rt->t', ratio, self.p * u + self.q)
                        + np.einsum('rt,rt->t', speed, self.p) + self.slope)
        return slope

    def _rest(self, dv: Array) -> Array:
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
                  phase_rate: ArrayLike, phase_accel: ArrayLike = 0.0) -> SectionLoads:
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
        phase_accel: θ̈ (rad/s²), scalar or shape (n_t,), 0 in steady flapping (used for η̈
            by ``added_mass_reference: mid_chord`` only).
    """
    if (aerodynamics.added_mass, aerodynamics.added_mass_reference,
            aerodynamics.rotational_force) != ('paper', 'leading_edge', 'kutta_joukowski'):
        return _option_loads(robot, aerodynamics, elements, air_density, flapping_angle,
                             flapping_rate, flapping_accel, phase_angle, phase_rate,
                             phase_accel)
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


def _option_loads(robot: RobotConfig, aerodynamics: AerodynamicsConfig,
                  elements: BladeElements, rho: float, flapping_angle: ArrayLike,
                  flapping_rate: ArrayLike, flapping_accel: ArrayLike,
                  phase_angle: ArrayLike, phase_rate: ArrayLike,
                  phase_accel: ArrayLike) -> SectionLoads:
    """:func:`section_loads` with the model options (docs/model.md, "Beyond the paper").

    With w = rφ̇, sη = sin η, cη = cos η, the chord carrying added mass c_m (c, or c_eff of
    the four-wing model), m22 = ¼πρc_m², Δm = m22 − m11, I = m11cη² + m22sη² and
    h = c_m/2 for ``added_mass_reference: mid_chord`` (0 at the leading edge; the section's
    mid-chord point lies at −h along x, so its normal velocity is v_y − hη̇):

    * ``added_mass: paper``: T′_am = −m11 a_x cη + m22 a_y sη with the component
      derivatives a = d/dt(v_x, v_y − hη̇) (the paper's form; extra −m22 sη(ḣη̇ + hη̈));
    * ``added_mass: potential_flow``: T′_am = −d(P·e)/dt with the added-mass momentum
      P = m11 v_x x̂ + m22 (v_y − hη̇) ŷ (Kirchhoff; the frame turns at η̇, dx̂/dt = η̇ŷ,
      dŷ/dt = −η̇x̂), P·e = Δv·I + w sη cη Δm + m22 h η̇ sη:
      T′_am = −Δv̇ I − Δv(2Δm sη cη η̇ + ṁ22 sη²) − ẇ sη cη Δm
              − w((cη² − sη²)η̇Δm + sη cη ṁ22) − (ṁ22 h + m22 ḣ)η̇ sη − m22 h(η̈ sη + η̇² cη);
    * ``rotational_force: plate_normal``: the rotational (and fling) circulation's force
      keeps only its plate-normal part ρΓ_rot v_x ŷ: T′_rot = ρΓ_rot(w sη² − Δv sη cη).
    """
    r = elements.radius[:, None]
    c = elements.chord[:, None]
    eta, eta_rate = pitch_angle(aerodynamics.pitch, elements.radius, phase_angle, phase_rate)
    sin, cos = np.sin(eta), np.cos(eta)
    speed = r * np.asarray(flapping_rate, dtype=float)
    speed_rate = r * np.asarray(flapping_accel, dtype=float)
    m11 = 0.25 * np.pi * rho * robot.section_thickness**2
    rotation = aerodynamics.rotational_coefficient * eta_rate
    chord = c * np.ones_like(eta)
    chord_rate = np.zeros_like(eta)
    if aerodynamics.interaction:
        peel = clap_and_peel(flapping_angle, flapping_rate, aerodynamics.interaction_angle,
                             aerodynamics.peel_chord_fraction, aerodynamics.fling_transition)
        weight = peel.fling_weight
        rotation = ((1.0 - weight) * rotation
                    + weight * (aerodynamics.fling_coefficient * peel.fling_rate))
        chord = c * peel.chord_factor
        chord_rate = c * peel.chord_factor_rate
    m22 = 0.25 * np.pi * rho * chord * chord
    m22_rate = 0.5 * np.pi * rho * chord * chord_rate
    gap = m22 - m11
    sin2, sincos = sin * sin, sin * cos
    inertia = m11 + gap * sin2
    lift = -rho * aerodynamics.translational_coefficient * c
    rho_gamma = 0.5 * rho * c * c * rotation            # ρΓ_rot (full chord, as the paper)
    if aerodynamics.rotational_force == 'plate_normal':
        rotational = rho_gamma * speed * sin2
        rotational_dv: Array | None = -rho_gamma * sincos
    else:
        rotational, rotational_dv = rho_gamma * speed, None
    if aerodynamics.added_mass_reference == 'mid_chord':
        arm, arm_rate = 0.5 * chord, 0.5 * chord_rate
        eta_accel = _pitch_accel(aerodynamics, elements, phase_angle, phase_rate, phase_accel)
    else:
        arm = arm_rate = eta_accel = np.zeros_like(eta)
    if aerodynamics.added_mass == 'potential_flow':
        am_dv = -(2.0 * gap * sincos * eta_rate + m22_rate * sin2)
        am_rest = (-speed_rate * sincos * gap
                   - speed * ((cos * cos - sin2) * eta_rate * gap + sincos * m22_rate)
                   - (m22_rate * arm + m22 * arm_rate) * eta_rate * sin
                   - m22 * arm * (eta_accel * sin + eta_rate * eta_rate * cos))
    else:
        am_dv = -gap * sincos * eta_rate
        am_rest = (-speed_rate * sincos * gap + speed * eta_rate * inertia
                   - m22 * sin * (arm_rate * eta_rate + arm * eta_accel))
    return SectionLoads(
        speed=np.broadcast_to(speed, eta.shape), p=lift * sin2, q=lift * sincos * speed,
        rotational=rotational, am_rest=am_rest, am_dv=am_dv, am_dvdot=-inertia,
        rotational_dv=rotational_dv)


def _pitch_accel(aerodynamics: AerodynamicsConfig, elements: BladeElements,
                 phase_angle: ArrayLike, phase_rate: ArrayLike, phase_accel: ArrayLike
                 ) -> Array:
    """η̈ = ∂²η/∂θ²·θ̇² + ∂η/∂θ·θ̈ (rad/s²), shape (n_r, n_t)."""
    r = elements.radius
    coefficients = np.stack([r, r * r, r * r * r], axis=1) @ pitch_matrix(aerodynamics.pitch)
    basis, slope = pitch_basis(phase_angle)
    curvature = -basis * np.array([0.0, 1.0, 1.0, 4.0, 4.0])[:, None]
    omega = np.asarray(phase_rate, dtype=float)
    accel: Array = ((coefficients @ curvature) * (omega * omega)
                    + (coefficients @ slope) * np.asarray(phase_accel, dtype=float))
    return accel


def thrust_terms(robot: RobotConfig, aerodynamics: AerodynamicsConfig,
                 elements: BladeElements, air_density: float,
                 flapping_angle: ArrayLike, flapping_rate: ArrayLike,
                 flapping_accel: ArrayLike, phase_angle: ArrayLike,
                 phase_rate: ArrayLike, phase_accel: ArrayLike = 0.0) -> ThrustTerms:
    """Spanwise-integrated thrust terms of the whole robot (N wings); arguments as
    :func:`section_loads`. The induced inflow (``inflow: momentum``) needs a whole cycle and
    is added by the callers (:mod:`bifr_model.inflow`)."""
    loads = section_loads(robot, aerodynamics, elements, air_density, flapping_angle,
                          flapping_rate, flapping_accel, phase_angle, phase_rate, phase_accel)
    weight = robot.wing_count * elements.width
    column = weight[:, None]
    slope = weight @ loads.am_dv
    if loads.rotational_dv is not None:
        slope += weight @ loads.rotational_dv
    return ThrustTerms(
        speed=loads.speed,
        p=loads.p * column,
        q=loads.q * column,
        offset=weight @ (loads.rotational + loads.am_rest),
        slope=slope,
        added_mass=weight @ loads.am_dvdot)
