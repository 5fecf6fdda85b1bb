"""Physics of the virtual bench: the robot on a rigid load-cell mount or on the pendulum.

The robot starts at rest and spins up (:class:`~bifr_model.kinematics.SpinUp`: the flapping
frequency ramps smoothly from 0 to f; θ = ∫2πf dt), so that on the pendulum it rises to
its equilibrium γ₀ and then vibrates about it.

Fixed mount (``setup='fixed'``): Δv ≡ 0, γ ≡ 0; the mount force is the thrust.

Pendulum (``setup='oscillatory'``) on a compliant mount (``bench.mount`` ``spring`` or
``rod``, :mod:`bifr_model.mount`, docs/bench.md): the swing γ and the mount deflection q are
integrated together, M·ẍ = Q with the constant 2×2 mass matrix of the mount kind, the
thrust T(t, Δv, Δv̇) with the robot's Δv = (l·γ̇ + q̇)·cos β, and the inertial reaction of the
wings (:mod:`bifr_model.wing_inertia`); the added mass M_a·Δv̇ is moved to the left side
with the coupled inertia, a 2×2 solve per stage. On the rigid mount (``bench.mount:
rigid``, below; with massless wings and β = 0 exactly the first version's pendulum):
with I = (m + m_r/3)l² and W = (m + m_r/2)g,

    I·γ̈ = l·T(t, Δv, Δv̇) − W·l·sin γ − c·γ̇,     Δv = l·γ̇,
    T = T_rest(t, Δv) + M_a(t)·Δv̇               (M_a ≤ 0: added mass of the wings),

solved for γ̈ implicitly, (I − l²M_a)·γ̈ = l·T_rest − W·l·sin γ − c·γ̇, and integrated with
the classical fourth-order Runge–Kutta scheme at a fixed step dt. The aerodynamic terms are
evaluated exactly at the stage times (the kinematics are analytic in t), so the scheme is
fourth-order accurate for Model A; with dt = 1 ms (≈ 170 steps per cycle at 6 Hz, ≈ 33 per
period of the fifth harmonic) halving dt changes γ₀ and the vibration amplitude by
~1e-8 relative for Model A and ~2e-6 / 1e-5 for Model B, whose clap-and-peel terms are
less smooth in time (c_eff has kinks at the zone edge) (docs/model.md,
bench/bench_physics.py, test_bench_physics.py).

The mount force is what a uni-axial load cell between the robot and its mount reads along
the thrust axis: T + F_T − m·(Δv̇ + g·sin(γ + β)) with the wings' reaction F_T along it
(T − m·(l·γ̈ + g·sin γ) on the first version's pendulum); on the fixed mount it equals T.

Everything that does not depend on the state (kinematics, pitch, the thrust terms of every
blade element, the wings' reaction) is precomputed in blocks of steps aligned to absolute
step numbers, so the result is bitwise the same however :meth:`Bench.advance` is called.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .aerodynamics import ThrustTerms, thrust_terms
from .config import FLAPPING_FREQUENCY_RANGE, MOUNT_KINDS, BenchModelConfig
from .cycles import fourier_shift
from .errors import InputError
from .geometry import BladeElements, blade_elements
from .inflow import apparent_mass, disc_area, dynamic_inflow, momentum_inflow
from .kinematics import FourierProfile, SpinUp, flapping_profile, flapping_state
from .mount import MountMechanics, mount_mechanics, mount_modes
from .wing_inertia import wing_kinematics, wing_reaction

Array = NDArray[np.float64]
SETUPS = ('fixed', 'oscillatory')
# Fewest integration steps per flapping cycle the step size dt may give (dt <= 1/(10 f)).
MIN_STEPS_PER_CYCLE = 10


@dataclass(frozen=True)
class BenchSamples:
    """Samples of the bench at the end of each step, each array shape (n_steps,).

    Attributes:
        time: t (s).
        flapping_angle: φ (rad).
        flapping_rate: φ̇ (rad/s).
        pendulum_angle: γ (rad), the hinge angle (what the encoder reads); 0 on the fixed mount.
        pendulum_rate: γ̇ (rad/s).
        delta_v: Δv (m/s), the robot's velocity along its thrust axis,
            (l·γ̇ + q̇)·cos β (l·γ̇ on the rigid pendulum with β = 0).
        thrust: T (N), aerodynamic thrust including the added-mass part.
        mount_force: force along the thrust axis read by a load cell at the mount (N).
        mount_deflection: q (m), the robot's deflection along the swing's tangent from the
            rod's line through the hinge (0 on a rigid mount).
        mount_deflection_rate: q̇ (m/s).
        wing_force: the wings' inertial reaction along the swing's tangent, F·t̂ (N).
        wing_moment: the wings' reaction moment about the swing axis, raising γ (N·m).
    """

    time: Array
    flapping_angle: Array
    flapping_rate: Array
    pendulum_angle: Array
    pendulum_rate: Array
    delta_v: Array
    thrust: Array
    mount_force: Array
    mount_deflection: Array
    mount_deflection_rate: Array
    wing_force: Array
    wing_moment: Array


@dataclass(frozen=True)
class _Block:
    """State-independent terms at the step and half-step times of ``steps`` steps."""

    first_step: int
    phi: list[float]            # (2K+1) values at half steps
    phi_rate: list[float]
    speed_sq: Array             # (2K+1, n_r): w²
    pq: Array                   # (2K+1, 2, n_r): P and Q
    offset: list[float]         # A
    slope: list[float]          # B
    added_mass: list[float]     # M_a
    rigid_thrust: list[float]   # T at Δv = Δv̇ = 0
    wing_force: list[float]     # F·t̂ of the wings (N)
    wing_moment: list[float]    # −M_y of the wings about the swing axis (N·m)
    wing_thrust: list[float]    # F·e_T of the wings (N)
    inflow: list[float] | None = None   # v_i (m/s) added to Δv (aerodynamics.inflow)


class _BlockTable:
    """The state-independent terms of one bench (kinematics, pitch, the thrust terms of every
    blade element, the wings' reaction) in blocks of ``steps`` steps aligned to absolute step
    numbers, so that they are the same however :meth:`Bench.advance` is called.

    Args:
        config, setup, mechanics, clock, dt: those of the :class:`Bench`.
        elements: number of blade elements.
        steps: steps a block holds.
        cache: shared blocks (see :class:`Bench`), or None.
        clock_key: (f (Hz), spin-up time (s)) as the bench was given them, for the cache key.
    """

    def __init__(self, config: BenchModelConfig, setup: str, mechanics: MountMechanics,
                 clock: SpinUp, dt: float, elements: int, steps: int,
                 cache: dict[tuple[str, int], _Block] | None,
                 clock_key: tuple[float, float]) -> None:
        self.config = config
        self.setup = setup
        self.mechanics = mechanics
        self.clock = clock
        self.dt = dt
        self.steps = steps
        self._profile = flapping_profile(config.robot)
        self._elements = blade_elements(config.robot, elements)
        self._inflow = steady_inflow(config, clock_key[0], elements)
        self._cache = cache
        # everything the blocks depend on (not the mount's stiffness, damping or masses)
        self._cache_key = repr((config.robot, config.aerodynamics, config.bench.air_density, setup,
                                mechanics.length, mechanics.thrust_cos, mechanics.thrust_sin,
                                *clock_key, dt, elements, steps))

    def compute(self, block: int) -> _Block:
        """Block ``block``: the terms of steps [block·steps, (block + 1)·steps)."""
        first = block * self.steps
        half = np.arange(2 * first, 2 * (first + self.steps) + 1)
        time = np.asarray(half * (0.5 * self.dt), dtype=np.float64)
        phi, phi_rate, terms = _terms_at(self.config, self._profile, self._elements,
                                         self.clock, time, self._inflow)
        mech = self.mechanics
        # the wings' reaction moves the pendulum only (the load cell's history stays T)
        if self.config.robot.wing_areal_density > 0.0 and self.setup == 'oscillatory':
            theta, omega, omega_rate = self.clock.evaluate(time)
            wings = wing_reaction(self.config, self._elements, wing_kinematics(
                self.config, self._elements, theta, omega, omega_rate))
            thrust_part, _, radial = wings.force
            tangent = thrust_part * mech.thrust_cos - radial * mech.thrust_sin
            moment = -wings.moment[1]
            along_thrust = thrust_part
        else:
            tangent = moment = along_thrust = np.zeros(time.size)
        offset = terms.offset
        inflow = None
        if terms.inflow is not None and terms.inflow_rate is not None:
            offset = offset + terms.added_mass * terms.inflow_rate
            inflow = terms.inflow.tolist()
        return _Block(first, phi.tolist(), phi_rate.tolist(),
                      np.ascontiguousarray((terms.speed * terms.speed).T),
                      np.ascontiguousarray(np.stack([terms.p, terms.q]).transpose(2, 0, 1)),
                      offset.tolist(), terms.slope.tolist(), terms.added_mass.tolist(),
                      terms.rest().tolist(), tangent.tolist(),
                      (mech.length * tangent + moment).tolist(), along_thrust.tolist(),
                      inflow)

    def block(self, index: int) -> _Block:
        """Block ``index``, from the shared cache when there is one."""
        if self._cache is None:
            return self.compute(index)
        key = (self._cache_key, index)
        if key not in self._cache:
            self._cache[key] = self.compute(index)
        return self._cache[key]


class Bench:
    """A real-time-capable stepper of the virtual bench.

    Args:
        config: robot, bench and model coefficients.
        setup: ``'fixed'`` (rigid load-cell mount) or ``'oscillatory'`` (pendulum).
        frequency: flapping frequency f after spin-up (Hz); default from the config.
        dt: fixed time step (s).
        spin_up_time: frequency ramp duration (s); default from the config.
        elements: number of blade elements; default from the config.
        block_steps: steps precomputed at once (memory ∝ block_steps × blade_elements).
        mount: ``'rigid'``, ``'spring'`` or ``'rod'`` overrides ``bench.mount`` (the
            preset's other parameters are kept); None keeps the configuration's.
        block_cache: a dict shared by benches that differ only in the mount's stiffness
            and damping (or in nothing): the state-independent blocks are computed once
            (keyed by everything they depend on, so sharing is always safe).
    """

    def __init__(self, config: BenchModelConfig, setup: str = 'fixed',
                 frequency: float | None = None, dt: float = 1e-3,
                 spin_up_time: float | None = None, elements: int | None = None,
                 block_steps: int = 256, mount: str | None = None,
                 block_cache: dict[tuple[str, int], _Block] | None = None) -> None:
        if setup not in SETUPS:
            raise InputError(f'setup = {setup!r} is not allowed (allowed: fixed, oscillatory)')
        if mount is not None:
            if mount not in MOUNT_KINDS:
                raise InputError(f'mount = {mount!r} is not allowed (allowed: '
                                 f'{", ".join(MOUNT_KINDS)})')
            config = config.with_mount(mount)
        f = config.bench.flapping_frequency if frequency is None else float(frequency)
        spin = config.bench.spin_up_time if spin_up_time is None else float(spin_up_time)
        if not np.isfinite(f) or not FLAPPING_FREQUENCY_RANGE.contains(f):
            raise InputError(f'frequency = {frequency!r} is outside the allowed range '
                             f'{FLAPPING_FREQUENCY_RANGE}')
        if not np.isfinite(dt) or not 0.0 < dt <= 1.0 / (MIN_STEPS_PER_CYCLE * f):
            raise InputError(f'dt = {dt!r} is outside the allowed range '
                             f'(0, {1.0 / (MIN_STEPS_PER_CYCLE * f):g}] s (at least '
                             f'{MIN_STEPS_PER_CYCLE} steps per flapping cycle)')
        if not np.isfinite(spin) or spin < 0.0:
            raise InputError(f'spin_up_time = {spin_up_time!r} must be >= 0 s')
        if not isinstance(block_steps, int) or block_steps < 1:
            raise InputError(f'block_steps = {block_steps!r} must be a positive integer')
        count = config.aerodynamics.blade_elements if elements is None else elements
        self.config = config
        self.setup = setup
        self.frequency = f
        self.dt = float(dt)
        self.clock = SpinUp(f, spin)
        self.mechanics = mount_mechanics(config)
        self._blocks = _BlockTable(config, setup, self.mechanics, self.clock, self.dt, count,
                                   block_steps, block_cache, (f, spin))
        self._block: _Block | None = None
        mech = self.mechanics
        if setup == 'oscillatory' and mech.compliant:
            modes = mount_modes(mech)
            if modes.frequency[1] * self.dt > 0.25:
                raise InputError(f'dt = {dt!r} s is too long for the compliant mode at '
                                 f'{modes.frequency[1]:.4g} Hz (allowed: at most 0.25 of '
                                 f'its period, {0.25 / modes.frequency[1]:.3g} s)')
        self._length = mech.length
        self._lever = mech.length * mech.thrust_cos      # l·cos β: Δv = l·cos β·γ̇ on a rigid mount
        self._inertia = mech.swing_inertia
        self._weight = mech.weight
        self._damping = mech.hinge_damping
        self._step = 0
        self._angle = 0.0
        self._rate = 0.0
        self._deflection = 0.0
        self._deflection_rate = 0.0
        self._start_accel: tuple[float, float] | None = None

    @property
    def step(self) -> int:
        """Number of steps taken."""
        return self._step

    @property
    def time(self) -> float:
        """Time of the current state (s)."""
        return self._step * self.dt

    @property
    def angle(self) -> float:
        """Current pendulum angle γ (rad)."""
        return self._angle

    @property
    def rate(self) -> float:
        """Current pendulum rate γ̇ (rad/s)."""
        return self._rate

    @property
    def deflection(self) -> float:
        """Current mount deflection q (m)."""
        return self._deflection

    def set_state(self, angle: float = 0.0, rate: float = 0.0, deflection: float = 0.0,
                  deflection_rate: float = 0.0) -> None:
        """Place the pendulum at γ (rad), γ̇ (rad/s), q (m), q̇ (m/s) (q only if compliant)."""
        values = (angle, rate, deflection, deflection_rate)
        if not all(np.isfinite(v) for v in values):
            raise InputError(f'state {values!r} must be finite')
        if not self.mechanics.compliant and (deflection or deflection_rate):
            raise InputError('a rigid mount has no deflection (bench.mount = rigid)')
        self._angle, self._rate = float(angle), float(rate)
        self._deflection, self._deflection_rate = float(deflection), float(deflection_rate)
        self._start_accel = None

    def _rest(self, block: _Block, j: int, delta_v: float) -> float:
        """T_rest (N) at half-step j of the block for the velocity Δv (m/s)."""
        # Σ|v|(PΔv + Q) as one product of the (2, n_r) rows P, Q with |v| = √(Δv² + w²)
        if block.inflow is not None:
            # the section's velocity through the jet along e (M_a·v̇_i is in the offset)
            delta_v = delta_v + block.inflow[j]
        along, rest0 = (block.pq[j] @ np.sqrt(block.speed_sq[j] + delta_v * delta_v)).tolist()
        return float(along * delta_v + rest0 + block.offset[j] + block.slope[j] * delta_v)

    def _accel(self, block: _Block, j: int, angle: float, rate: float) -> tuple[float, float]:
        """Rigid mount: γ̈ and T_rest at half-step j of the block for the state (γ, γ̇)."""
        lever = self._lever
        rest = self._rest(block, j, lever * rate)
        inertia = self._inertia - lever * lever * block.added_mass[j]
        moment = (lever * rest - self._weight * self._length * math.sin(angle)
                  - self._damping * rate + block.wing_moment[j])
        return moment / inertia, rest

    def _accel2(self, block: _Block, j: int, angle: float, deflection: float, rate: float,
                deflection_rate: float) -> tuple[float, float, float]:
        """Compliant mount: γ̈, q̈ and T_rest, the added mass on the coupled inertia."""
        m = self.mechanics
        cos = m.thrust_cos
        rest = self._rest(block, j, cos * (m.length * rate + deflection_rate))
        added = block.added_mass[j] * cos * cos
        a11 = m.swing_inertia - added * m.length * m.length
        a12 = m.coupling - added * m.length
        a22 = m.modal_mass - added
        force = cos * rest + block.wing_force[j]
        g_mu = m.gravity * m.gravity_mass
        sin_g, cos_g = math.sin(angle), math.cos(angle)
        r1 = (m.length * cos * rest + block.wing_moment[j] - m.weight * m.length * sin_g
              - g_mu * deflection * cos_g - m.hinge_damping * rate)
        r2 = force - g_mu * sin_g - m.stiffness * deflection - m.mount_damping * deflection_rate
        det = a11 * a22 - a12 * a12
        return (a22 * r1 - a12 * r2) / det, (a11 * r2 - a12 * r1) / det, rest

    def _step_rigid(self, block: _Block, j: int, h: float) -> tuple[float, float]:
        y0, v0 = self._angle, self._rate
        if self._start_accel is None:
            self._start_accel = (self._accel(block, j, y0, v0)[0], 0.0)
        a1 = self._start_accel[0]
        v2 = v0 + 0.5 * h * a1
        a2, _ = self._accel(block, j + 1, y0 + 0.5 * h * v0, v2)
        v3 = v0 + 0.5 * h * a2
        a3, _ = self._accel(block, j + 1, y0 + 0.5 * h * v2, v3)
        v4 = v0 + h * a3
        a4, _ = self._accel(block, j + 2, y0 + h * v3, v4)
        self._angle = y0 + h / 6.0 * (v0 + 2.0 * v2 + 2.0 * v3 + v4)
        self._rate = v0 + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
        # γ̈ at the new state: the sample's Δv̇, and the first stage of the next step
        accel, rest = self._accel(block, j + 2, self._angle, self._rate)
        self._start_accel = (accel, 0.0)
        return self._lever * accel, rest

    def _step_compliant(self, block: _Block, j: int, h: float) -> tuple[float, float]:
        y0, v0, q0, w0 = self._angle, self._rate, self._deflection, self._deflection_rate
        if self._start_accel is None:
            self._start_accel = self._accel2(block, j, y0, q0, v0, w0)[:2]
        a1, b1 = self._start_accel
        v2, w2 = v0 + 0.5 * h * a1, w0 + 0.5 * h * b1
        a2, b2, _ = self._accel2(block, j + 1, y0 + 0.5 * h * v0, q0 + 0.5 * h * w0, v2, w2)
        v3, w3 = v0 + 0.5 * h * a2, w0 + 0.5 * h * b2
        a3, b3, _ = self._accel2(block, j + 1, y0 + 0.5 * h * v2, q0 + 0.5 * h * w2, v3, w3)
        v4, w4 = v0 + h * a3, w0 + h * b3
        a4, b4, _ = self._accel2(block, j + 2, y0 + h * v3, q0 + h * w3, v4, w4)
        self._angle = y0 + h / 6.0 * (v0 + 2.0 * v2 + 2.0 * v3 + v4)
        self._deflection = q0 + h / 6.0 * (w0 + 2.0 * w2 + 2.0 * w3 + w4)
        self._rate = v0 + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
        self._deflection_rate = w0 + h / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4)
        accel, deflection_accel, rest = self._accel2(block, j + 2, self._angle,
                                                     self._deflection, self._rate,
                                                     self._deflection_rate)
        self._start_accel = (accel, deflection_accel)
        return self.mechanics.thrust_cos * (self._length * accel + deflection_accel), rest

    def advance(self, n_steps: int) -> BenchSamples:
        """Integrate ``n_steps`` steps and return the samples at the end of each step."""
        if isinstance(n_steps, bool) or not isinstance(n_steps, (int, np.integer)) or n_steps < 0:
            raise InputError(f'n_steps = {n_steps!r} must be a non-negative integer')
        out = np.zeros((int(n_steps), 12))
        h = self.dt
        oscillatory = self.setup == 'oscillatory'
        step = self._step_compliant if self.mechanics.compliant else self._step_rigid
        mass, gravity = self.config.robot.mass, self.config.bench.gravity
        beta, cos = self.config.bench.stroke_plane_angle, self.mechanics.thrust_cos
        for k in range(int(n_steps)):
            block_index = self._step // self._blocks.steps
            if self._block is None or self._block.first_step != block_index * self._blocks.steps:
                self._block = self._blocks.block(block_index)
            block = self._block
            j = 2 * (self._step - block.first_step)
            if oscillatory:
                # Δv̇ (along the thrust axis) at the new state and T_rest there
                delta_v_rate, rest = step(block, j, h)
                thrust = rest + block.added_mass[j + 2] * delta_v_rate
                mount = (thrust + block.wing_thrust[j + 2]
                         - mass * (delta_v_rate + gravity * math.sin(self._angle + beta)))
                delta_v = cos * (self._length * self._rate + self._deflection_rate)
                wing_force, wing_moment = block.wing_force[j + 2], (
                    block.wing_moment[j + 2] - self._length * block.wing_force[j + 2])
            else:
                thrust = mount = block.rigid_thrust[j + 2]
                delta_v = wing_force = wing_moment = 0.0
            self._step += 1
            out[k] = (self._step * h, block.phi[j + 2], block.phi_rate[j + 2], self._angle,
                      self._rate, delta_v, thrust, mount, self._deflection,
                      self._deflection_rate, wing_force, wing_moment)
        return BenchSamples(*out.T.copy())


def steady_inflow(config: BenchModelConfig, frequency: float, elements: int | None = None,
                  samples: int = 256) -> FourierProfile | None:
    """The bench's induced inflow v_i(θ) (m/s) in steady flapping at f; None for ``inflow: none``.

    ASSUMPTION: the bench holds the inflow of the steadily flapping robot on the fixed mount
    (Δv = 0; :mod:`bifr_model.inflow` on ``samples`` phase samples): constant for
    ``momentum``, the periodic solution for ``dynamic``, a function of the phase θ. The wake
    does not follow the vibration (the pendulum's Δv has zero mean; its effect on the mean
    thrust, a few %, would change v_i by half that); the cycle predictions solve the inflow
    with the vibration. During the spin-up every velocity of the quasi-steady model (and of
    the inflow equations) scales with θ̇, so v_i(t) = v_i(θ)·θ̇/(2πf).
    """
    kind = config.aerodynamics.inflow
    if kind == 'none':
        return None
    count = config.aerodynamics.blade_elements if elements is None else elements
    omega = 2.0 * np.pi * frequency
    theta = 2.0 * np.pi * np.arange(samples) / samples
    phi, rate, accel = flapping_state(flapping_profile(config.robot), theta, omega)
    rho = config.bench.air_density
    terms = thrust_terms(config.robot, config.aerodynamics,
                         blade_elements(config.robot, count), rho, phi, rate, accel, theta,
                         omega)
    area = disc_area(config.robot)
    if kind == 'momentum':
        velocity = momentum_inflow(terms, rho, area).velocity
        return FourierProfile(velocity, np.zeros(0), np.zeros(0))
    cycle = dynamic_inflow(terms, rho, area, apparent_mass(config.robot, rho), 1.0 / frequency)
    spectrum = np.fft.rfft(cycle.velocity) * (2.0 / samples)
    harmonics = slice(1, (samples + 1) // 2)        # the Nyquist mode dropped
    return FourierProfile(float(np.mean(cycle.velocity)), spectrum[harmonics].real.copy(),
                          -spectrum[harmonics].imag.copy())


def _terms_at(config: BenchModelConfig, profile: FourierProfile, elements: BladeElements,
              clock: SpinUp, time: Array, inflow: FourierProfile | None = None
              ) -> tuple[Array, Array, ThrustTerms]:
    theta, omega, omega_rate = clock.evaluate(time)
    phi, phi_rate, phi_accel = flapping_state(profile, theta, omega, omega_rate)
    terms = thrust_terms(config.robot, config.aerodynamics, elements,
                         config.bench.air_density, phi, phi_rate, phi_accel, theta, omega,
                         omega_rate)
    if inflow is not None:
        # v_i(t) = g(θ)·θ̇/(2πf), v̇_i = g′(θ)·θ̇²/(2πf) + g(θ)·θ̈/(2πf)
        value, slope, _ = inflow.evaluate(theta)
        scale = 1.0 / (2.0 * np.pi * clock.frequency)
        terms = terms.with_inflow(value * omega * scale,
                                  (slope * omega * omega + value * omega_rate) * scale)
    return phi, phi_rate, terms


def bench_thrust_terms(config: BenchModelConfig, time: ArrayLike,
                       frequency: float | None = None, spin_up_time: float | None = None
                       ) -> ThrustTerms:
    """Thrust terms T = T_rest(t, Δv) + M_a(t)·Δv̇ at bench times t (s), all blade elements.

    The kinematics are the configured, analytic ones with the motor spin-up; vectorised over
    any number of instants (shape (n_t,)). ``.thrust(Δv, Δv̇)``, ``.rest(Δv)`` and
    ``.added_mass`` give T, T_rest and M_a.
    """
    f = config.bench.flapping_frequency if frequency is None else float(frequency)
    spin = config.bench.spin_up_time if spin_up_time is None else float(spin_up_time)
    t = np.atleast_1d(np.asarray(time, dtype=float))
    elements = blade_elements(config.robot, config.aerodynamics.blade_elements)
    return _terms_at(config, flapping_profile(config.robot), elements, SpinUp(f, spin), t,
                     steady_inflow(config, f))[2]


def fixed_mount_thrust(config: BenchModelConfig, time: ArrayLike,
                       frequency: float | None = None, spin_up_time: float | None = None
                       ) -> Array:
    """Thrust history on the rigid mount (Δv = 0) at times t (s), vectorised."""
    return bench_thrust_terms(config, time, frequency, spin_up_time).thrust()


@dataclass(frozen=True)
class PendulumCycle:
    """The steady vibration of the pendulum, phase-averaged onto the grid t/τ = k/n.

    Attributes:
        phase: t/τ, shape (n,).
        flapping_angle: φ (rad), shape (n,).
        pendulum_angle: γ (rad), shape (n,).
        delta_v: Δv (m/s), shape (n,).
        thrust: T (N), shape (n,).
        mean_angle: γ₀ (rad).
        vibration_amplitude: half the peak-to-peak γ̃ (rad).
        mean_thrust: T̄ over whole cycles (N).
        deflection_amplitude: half the peak-to-peak mount deflection q (m), 0 if rigid.
    """

    phase: Array
    flapping_angle: Array
    pendulum_angle: Array
    delta_v: Array
    thrust: Array
    mean_angle: float
    vibration_amplitude: float
    mean_thrust: float
    deflection_amplitude: float = 0.0


def pendulum_cycle(config: BenchModelConfig, samples: int = 256, cycles: int = 10,
                   settle_time: float | None = None, frequency: float | None = None,
                   mount: str | None = None,
                   block_cache: dict[tuple[str, int], _Block] | None = None) -> PendulumCycle:
    """Simulate the oscillatory test to steady state and phase-average the last cycles.

    The step is dt = τ/samples, so that every sample of a cycle lands on the same phase.

    Args:
        config: the configuration.
        samples: n, samples per cycle.
        cycles: number of cycles averaged after settling.
        settle_time: simulated time before averaging (s); default the spin-up time + 12 s.
        frequency: f (Hz); default from the config.
        mount: overrides ``bench.mount`` (see :class:`Bench`).
        block_cache: shared precomputed blocks (see :class:`Bench`).
    """
    f = config.bench.flapping_frequency if frequency is None else float(frequency)
    if isinstance(samples, bool) or not isinstance(samples, int) or samples < 16:
        raise InputError(f'samples = {samples!r} must be an integer >= 16')
    if isinstance(cycles, bool) or not isinstance(cycles, int) or cycles < 1:
        raise InputError(f'cycles = {cycles!r} must be a positive integer')
    settle = config.bench.spin_up_time + 12.0 if settle_time is None else float(settle_time)
    bench = Bench(config, 'oscillatory', frequency=f, dt=1.0 / (f * samples), mount=mount,
                  block_cache=block_cache)
    settle_steps = samples * int(np.ceil(settle * f))
    bench.advance(settle_steps)
    run = bench.advance(samples * cycles)

    def average(values: Array) -> Array:
        return np.asarray(values.reshape(cycles, samples).mean(axis=0), dtype=np.float64)

    # In steady running θ = 2πf(t − T_spin/2): the grid of a cycle starting at a multiple of
    # n steps sits at phases k/n − δ; shift it back onto k/n.
    offset = float(np.mod(0.5 * f * bench.clock.spin_up_time, 1.0))
    # The samples are the states at the end of each step: one step later than k/n.
    offset = float(np.mod(offset - 1.0 / samples, 1.0))
    shifted = {name: fourier_shift(average(getattr(run, name)), offset)
               for name in ('flapping_angle', 'pendulum_angle', 'delta_v', 'thrust',
                            'mount_deflection')}
    angle, deflection = shifted['pendulum_angle'], shifted['mount_deflection']
    return PendulumCycle(np.arange(samples) / samples, shifted['flapping_angle'], angle,
                         shifted['delta_v'], shifted['thrust'], float(np.mean(run.pendulum_angle)),
                         0.5 * float(angle.max() - angle.min()), float(np.mean(run.thrust)),
                         0.5 * float(deflection.max() - deflection.min()))
