"""The estimator's settings: bench constants, method parameters and robustness limits."""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable
from dataclasses import dataclass

from bifr_model.bench_physics import SETUPS
from bifr_model.config import MODELS as ROBOT_MODELS

from bifr_bench.estimation.errors import SettingsError

#: Signature of the caller's normalization: C_T = f(T in N, f in Hz), dimensionless.
ThrustCoefficient = Callable[[float, float], float]


def _is_real(value: object) -> bool:
    return (isinstance(value, numbers.Real) and not isinstance(value, bool)
            and math.isfinite(value))


def _positive(name: str, value: float, unit: str) -> None:
    if not (_is_real(value) and value > 0):
        raise SettingsError(name, value, f'a finite number > 0 {unit}'.rstrip())


def _non_negative(name: str, value: float, unit: str) -> None:
    if not (_is_real(value) and value >= 0):
        raise SettingsError(name, value, f'a finite number >= 0 {unit}'.rstrip())


def _open_interval(name: str, value: float, low: float, high: float) -> None:
    if not (_is_real(value) and low < value < high):
        raise SettingsError(name, value, f'in ({low}, {high})')


def _integer(name: str, value: int, low: int, high: int | None = None) -> None:
    if (not isinstance(value, numbers.Integral) or isinstance(value, bool) or value < low
            or (high is not None and value > high)):
        allowed = f'an integer >= {low}' if high is None else f'an integer in [{low}, {high}]'
        raise SettingsError(name, value, allowed)


@dataclass(frozen=True)
class EstimatorSettings:
    """Everything the estimator needs to know; validated on construction.

    Bench and robot:
        setup: ``'fixed'`` (load cell) or ``'oscillatory'`` (pendulum).
        robot_model: ``'A'`` (two wings) or ``'B'`` (four wings).
        rod_length: l, m: hinge to robot; Δv = l·γ̇.
        robot_mass: m, kg.
        rod_mass: m_r, kg; T = (m + m_r/2)·g·sin γ₀.
        thrust_coefficient: the robot's normalization C_T = T / (½ρ(2πfRΦ)²SN) as a
            callable ``(thrust N, frequency Hz) -> C_T``; Φ, R, S, N, ρ are the caller's.
        gravity: g, m/s².

    Mount (docs/bench.md; the robot at P = l·d̂ + q·t̂ on a compliant mount):
        mount_stiffness: k, N/m, of the mount between the rod's end and the robot;
            0: rigid (q ≡ 0).
        mount_gravity_mass: μ_g, kg: the deflection's gravity force is g·μ_g·sin γ
            (m for the ``spring`` mount).
        stroke_plane_angle: β, rad: the thrust axis e_T = cos β·t̂ − sin β·d̂.
        rod_marker_distance: s₂, m from the hinge to marker 2 along the rod (markers 1 &
            2 ride on the robot's side of the mount); None: at the robot, s₂ = l.

    Differentiator (on the encoder's γ):
        encoder_sample_period: s: the uniform grid the encoder is resampled on.
        differentiator_window: N, samples of the Savitzky–Golay window (odd, <= 201);
            the latency is (N − 1)/2 samples.
        differentiator_order: polynomial order of the Savitzky–Golay fit.

    Cycles:
        phase_grid_size: n: points of the phase grid t/τ = k/n, k = 0..n−1.
        flapping_harmonics: harmonics of the per-cycle Fourier fit of φ.
        delta_v_harmonics: harmonics of the per-cycle fit of the markers' motion that gives
            the robot's Δv on a compliant mount (each harmonic k adds noise ∝ k; the mount
            passes little above 2f: harmonics 4 and up carry < 1.5 % of Δv's RMS on the
            presets, measured noise-free).
        hysteresis_fraction: fraction of the last peak-to-peak φ a swing must exceed to
            confirm an extremum (noise cannot make false maxima).
        min_hysteresis: rad: floor of that hysteresis (before the amplitude is known).
        min_frequency, max_frequency: Hz: cycles outside are rejected.
        max_period_deviation: relative deviation of a period from the median of the last
            periods above which the cycle is rejected (a missed or false maximum).

    Steady state:
        steady_cycles: K: consecutive complete cycles the rule looks at.
        steady_angle_tolerance: rad: largest spread of the per-cycle mean γ over K cycles.
        steady_frequency_tolerance: largest relative spread of the per-cycle frequency.

    Load cell:
        load_cell_offset: N: known zero offset, subtracted from every force sample.
        tare_duration: s: if > 0, the mean force of the first ``tare_duration`` seconds
            of the load cell (robot at rest) is subtracted too.

    Uncertainty (standard uncertainties, k = 1; 0: the term is left out):
        robot_mass_uncertainty: u(m), kg.
        rod_mass_uncertainty: u(m_r), kg.
        gravity_uncertainty: u(g), m/s².
        pendulum_zero_uncertainty: rad: of the encoder's zero against the local horizon
            (markers 5 & 6).
        encoder_resolution: rad: the encoder's count step q (quantization u = q/√12 per
            sample).
        normalization_uncertainty: relative u of the normalization ½ρ(2πRΦ)²SN (ρ, R, Φ,
            S; shared by both tests of a robot), 1.
        load_cell_drift_uncertainty: N/s: the drift rate assumed (as a standard
            uncertainty) while no zero after the run is read.
        mount_stiffness_uncertainty: u(k), N/m: of the compliant mount's stiffness (the
            static-deflection correction of T̄).

    Robustness:
        encoder_max_gap, load_cell_max_gap, marker_max_gap: s: a longer interval between
            accepted samples is a gap: the stream's filters restart and nothing
            interpolates across it.
        staleness_timeout: s: a sensor stream whose last sample is older is stale; a
            cycle waits at most this long (in data time) for a lagging stream.
        stroboscope_timeout: s: the same for the (slow) stroboscope.
        disagreement_window: marker frames over which the marker-vs-encoder γ
            disagreement is computed.
        angle_disagreement_tolerance: rad: RMS disagreement above which a warning is given.
        frequency_disagreement_tolerance: relative cycle-vs-stroboscope frequency
            disagreement above which a warning is given.
    """

    setup: str
    robot_model: str
    rod_length: float
    robot_mass: float
    rod_mass: float
    thrust_coefficient: ThrustCoefficient
    gravity: float = 9.80665
    mount_stiffness: float = 0.0
    mount_gravity_mass: float = 0.0
    stroke_plane_angle: float = 0.0
    rod_marker_distance: float | None = None
    encoder_sample_period: float = 1e-3
    differentiator_window: int = 31
    differentiator_order: int = 3
    phase_grid_size: int = 128
    flapping_harmonics: int = 5
    delta_v_harmonics: int = 3
    hysteresis_fraction: float = 0.25
    min_hysteresis: float = 0.02
    min_frequency: float = 1.0
    max_frequency: float = 60.0
    max_period_deviation: float = 0.25
    steady_cycles: int = 5
    steady_angle_tolerance: float = 2e-3
    steady_frequency_tolerance: float = 0.01
    load_cell_offset: float = 0.0
    tare_duration: float = 0.0
    robot_mass_uncertainty: float = 0.0
    rod_mass_uncertainty: float = 0.0
    gravity_uncertainty: float = 0.0
    pendulum_zero_uncertainty: float = 0.0
    encoder_resolution: float = 0.0
    normalization_uncertainty: float = 0.0
    load_cell_drift_uncertainty: float = 0.0
    mount_stiffness_uncertainty: float = 0.0
    encoder_max_gap: float = 0.005
    load_cell_max_gap: float = 0.005
    marker_max_gap: float = 0.03
    staleness_timeout: float = 0.5
    stroboscope_timeout: float = 2.0
    disagreement_window: int = 200
    angle_disagreement_tolerance: float = 5e-3
    frequency_disagreement_tolerance: float = 0.02

    def __post_init__(self) -> None:
        if self.setup not in SETUPS:
            raise SettingsError('setup', self.setup, ' or '.join(map(repr, SETUPS)))
        if self.robot_model not in ROBOT_MODELS:
            raise SettingsError('robot_model', self.robot_model,
                                ' or '.join(map(repr, ROBOT_MODELS)))
        _positive('rod_length', self.rod_length, 'm')
        _positive('robot_mass', self.robot_mass, 'kg')
        _non_negative('rod_mass', self.rod_mass, 'kg')
        if not callable(self.thrust_coefficient):
            raise SettingsError('thrust_coefficient', self.thrust_coefficient,
                                'a callable (thrust N, frequency Hz) -> C_T')
        _positive('gravity', self.gravity, 'm/s²')
        _non_negative('mount_stiffness', self.mount_stiffness, 'N/m')
        _non_negative('mount_gravity_mass', self.mount_gravity_mass, 'kg')
        _open_interval('stroke_plane_angle', self.stroke_plane_angle, -0.5 * math.pi,
                       0.5 * math.pi)
        if self.rod_marker_distance is not None:
            _positive('rod_marker_distance', self.rod_marker_distance, 'm')
        _positive('encoder_sample_period', self.encoder_sample_period, 's')
        _integer('differentiator_order', self.differentiator_order, 2, 6)
        # The window bounds the latency ((N − 1)/2 samples) and sets the noise gain.
        _integer('differentiator_window', self.differentiator_window,
                 self.differentiator_order + 2, 201)
        if self.differentiator_window % 2 == 0:
            raise SettingsError('differentiator_window', self.differentiator_window,
                                'an odd number of samples')
        _integer('phase_grid_size', self.phase_grid_size, 8)
        _integer('flapping_harmonics', self.flapping_harmonics, 1, 20)
        _integer('delta_v_harmonics', self.delta_v_harmonics, 1, 20)
        _open_interval('hysteresis_fraction', self.hysteresis_fraction, 0.0, 0.5)
        _positive('min_hysteresis', self.min_hysteresis, 'rad')
        _positive('min_frequency', self.min_frequency, 'Hz')
        _positive('max_frequency', self.max_frequency, 'Hz')
        if not self.max_frequency > self.min_frequency:
            raise SettingsError('max_frequency', self.max_frequency,
                                f'> min_frequency = {self.min_frequency} Hz')
        _open_interval('max_period_deviation', self.max_period_deviation, 0.0, 1.0)
        _integer('steady_cycles', self.steady_cycles, 2)
        _positive('steady_angle_tolerance', self.steady_angle_tolerance, 'rad')
        _positive('steady_frequency_tolerance', self.steady_frequency_tolerance, '')
        if not _is_real(self.load_cell_offset):
            raise SettingsError('load_cell_offset', self.load_cell_offset, 'a finite number N')
        _non_negative('tare_duration', self.tare_duration, 's')
        for name, unit in (('robot_mass_uncertainty', 'kg'), ('rod_mass_uncertainty', 'kg'),
                           ('gravity_uncertainty', 'm/s²'), ('pendulum_zero_uncertainty', 'rad'),
                           ('encoder_resolution', 'rad'), ('normalization_uncertainty', ''),
                           ('load_cell_drift_uncertainty', 'N/s'),
                           ('mount_stiffness_uncertainty', 'N/m')):
            _non_negative(name, getattr(self, name), unit)
        for name in ('encoder_max_gap', 'load_cell_max_gap', 'marker_max_gap'):
            _positive(name, getattr(self, name), 's')
        if not self.encoder_max_gap >= self.encoder_sample_period:
            raise SettingsError('encoder_max_gap', self.encoder_max_gap,
                                f'>= encoder_sample_period = {self.encoder_sample_period} s')
        _positive('staleness_timeout', self.staleness_timeout, 's')
        _positive('stroboscope_timeout', self.stroboscope_timeout, 's')
        _integer('disagreement_window', self.disagreement_window, 1)
        _positive('angle_disagreement_tolerance', self.angle_disagreement_tolerance, 'rad')
        _positive('frequency_disagreement_tolerance', self.frequency_disagreement_tolerance,
                  '')

    @property
    def compliant(self) -> bool:
        """Whether the robot sits on a compliant mount (k > 0): q is a degree of freedom."""
        return self.mount_stiffness > 0.0

    @property
    def effective_mass(self) -> float:
        """m + m_r/2, kg: the mass the moment balance about the hinge sees."""
        return self.robot_mass + 0.5 * self.rod_mass
