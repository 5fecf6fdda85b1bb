"""The estimator's settings: bench constants, method parameters and robustness limits."""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable
from dataclasses import dataclass

from bifr_model.bench_physics import SETUPS
from bifr_model.config import MODELS as ROBOT_MODELS

from bifr_bench.estimation.errors import SettingsError
from bifr_bench.parameters import check_fields, setting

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


@dataclass(frozen=True)
class EstimatorSettings:
    """Everything the estimator needs to know; validated on construction.

    Each method field states its meaning, unit and allowed range once, in its metadata
    (:func:`bifr_bench.parameters.setting`): the estimator node's parameters are generated
    from it (:func:`bifr_bench.parameters.parameters_of`), and ``__post_init__`` checks the
    same rule. The bench and robot fields come from the robot's configuration file.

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

    # Bench and robot: from the robot's configuration file (not node parameters).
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
    # Differentiator (on the encoder's γ).
    encoder_sample_period: float = setting(
        1e-3, 'the uniform grid the encoder is resampled on', 's', minimum=1e-5, maximum=0.1)
    differentiator_window: int = setting(
        31, 'Savitzky-Golay window of the differentiator, encoder samples (odd, at least '
        'differentiator_order + 2); latency (N-1)/2 samples', minimum=5, maximum=201)
    differentiator_order: int = setting(3, 'polynomial order of the differentiator',
                                        minimum=2, maximum=6)
    # Cycles.
    phase_grid_size: int = setting(128, 'points of the phase grid t/tau = k/n', minimum=8,
                                   maximum=4096)
    flapping_harmonics: int = setting(5, 'harmonics of the per-cycle Fourier fit of phi',
                                      minimum=1, maximum=20)
    delta_v_harmonics: int = setting(
        3, "harmonics of the per-cycle fit of the markers' motion that gives the robot's "
        'delta_v on a compliant mount', minimum=1, maximum=20)
    hysteresis_fraction: float = setting(
        0.25, 'fraction of the last peak-to-peak phi a swing must exceed to confirm an '
        'extremum', minimum=0.01, maximum=0.49)
    min_hysteresis: float = setting(0.02, 'floor of that hysteresis (before the amplitude '
                                    'is known)', 'rad', minimum=1e-6, maximum=1.0)
    min_frequency: float = setting(1.0, 'lowest flapping frequency of a cycle (below: '
                                   'rejected)', 'Hz', minimum=0.1, maximum=200.0)
    max_frequency: float = setting(60.0, 'highest flapping frequency of a cycle (above: '
                                   'rejected; > min_frequency)', 'Hz', minimum=0.1,
                                   maximum=500.0)
    max_period_deviation: float = setting(
        0.25, 'relative deviation of a period from the median of the last periods above '
        'which the cycle is rejected (a missed or false maximum)', minimum=0.01,
        maximum=0.99)
    # Steady state.
    steady_cycles: int = setting(5, 'cycles the steady-state rule looks at', minimum=2,
                                 maximum=1000)
    steady_angle_tolerance: float = setting(
        2e-3, 'largest spread of the per-cycle mean pendulum angle over steady_cycles',
        'rad', minimum=1e-6, maximum=1.0)
    steady_frequency_tolerance: float = setting(
        0.01, 'largest relative spread of the per-cycle frequency over steady_cycles',
        minimum=1e-6, maximum=1.0)
    # Load cell.
    load_cell_offset: float = setting(0.0, 'known zero offset, subtracted from every force '
                                      'sample', 'N', minimum=-100.0, maximum=100.0)
    tare_duration: float = setting(
        0.0, 'if > 0, the mean force of the first tare_duration seconds of the load cell '
        '(robot at rest) is subtracted too', 's', minimum=0.0, maximum=3600.0)
    # Uncertainty (standard uncertainties, k = 1; 0: the term is left out). The node's
    # defaults are the configuration file's uncertainty section (uncertainty_settings).
    robot_mass_uncertainty: float = setting(0.0, 'u(m)', 'kg', minimum=0.0, maximum=10.0)
    rod_mass_uncertainty: float = setting(0.0, 'u(m_r)', 'kg', minimum=0.0, maximum=10.0)
    gravity_uncertainty: float = setting(0.0, 'u(g)', 'm/s²', minimum=0.0, maximum=10.0)
    pendulum_zero_uncertainty: float = setting(
        0.0, 'u of the encoder zero against the local horizon (markers 5 & 6)', 'rad',
        minimum=0.0, maximum=1.0)
    encoder_resolution: float = setting(
        0.0, "the encoder's count step q (quantization u = q/sqrt(12) per sample)", 'rad',
        minimum=0.0, maximum=1.0)
    normalization_uncertainty: float = setting(
        0.0, 'relative u of the normalization 1/2 rho (2 pi R Phi)^2 S N (rho, R, Phi, S)',
        minimum=0.0, maximum=1.0)
    load_cell_drift_uncertainty: float = setting(
        0.0, 'the drift rate assumed (as a standard uncertainty) while no zero after the '
        'run is read', 'N/s', minimum=0.0, maximum=1.0)
    mount_stiffness_uncertainty: float = setting(
        0.0, "u(k) of the compliant mount's stiffness (the static-deflection correction of "
        'the mean thrust)', 'N/m', minimum=0.0, maximum=1e6)
    # Robustness.
    encoder_max_gap: float = setting(
        0.005, 'longest interval between accepted encoder samples (longer: a gap, the '
        'filters restart; at least encoder_sample_period)', 's', minimum=1e-4, maximum=10.0)
    load_cell_max_gap: float = setting(
        0.005, 'longest interval between accepted load-cell samples (longer: a gap)', 's',
        minimum=1e-4, maximum=10.0)
    marker_max_gap: float = setting(
        0.03, 'longest interval between accepted marker frames (longer: a gap)', 's',
        minimum=1e-4, maximum=10.0)
    staleness_timeout: float = setting(
        2.0, 'how far a sensor stream may lag the newest one before it counts as stale and '
        'cycles close without it', 's', minimum=0.01, maximum=60.0)
    stroboscope_timeout: float = setting(
        2.0, 'the same for the (slow) stroboscope', 's', minimum=0.01, maximum=600.0)
    disagreement_window: int = setting(
        200, 'marker frames over which the marker-vs-encoder pendulum angle disagreement is '
        'computed', minimum=1, maximum=100000)
    angle_disagreement_tolerance: float = setting(
        5e-3, 'RMS marker-vs-encoder disagreement above which a warning is given', 'rad',
        minimum=1e-6, maximum=1.0)
    frequency_disagreement_tolerance: float = setting(
        0.02, 'relative cycle-vs-stroboscope frequency disagreement above which a warning '
        'is given', minimum=1e-6, maximum=1.0)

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
        # Each method field's own range: its metadata, one source with the node's parameters.
        check_fields(self, SettingsError)
        # What one field allows depends on another.
        # The window bounds the latency ((N − 1)/2 samples) and sets the noise gain.
        if self.differentiator_window < self.differentiator_order + 2:
            raise SettingsError('differentiator_window', self.differentiator_window,
                                f'>= differentiator_order + 2 = '
                                f'{self.differentiator_order + 2}')
        if self.differentiator_window % 2 == 0:
            raise SettingsError('differentiator_window', self.differentiator_window,
                                'an odd number of samples')
        if not self.max_frequency > self.min_frequency:
            raise SettingsError('max_frequency', self.max_frequency,
                                f'> min_frequency = {self.min_frequency} Hz')
        if not self.encoder_max_gap >= self.encoder_sample_period:
            raise SettingsError('encoder_max_gap', self.encoder_max_gap,
                                f'>= encoder_sample_period = {self.encoder_sample_period} s')

    @property
    def effective_mass(self) -> float:
        """m + m_r/2, kg: the mass the moment balance about the hinge sees."""
        return self.robot_mass + 0.5 * self.rod_mass

    @property
    def compliant(self) -> bool:
        """Whether the robot sits on a compliant mount (k > 0): q is a degree of freedom."""
        return self.mount_stiffness > 0.0

    @property
    def delta_v_source(self) -> str:
        """Which sensor gives the oscillatory test's Δv: ``'markers'`` on a compliant mount
        (the robot's velocity, estimation.robot_velocity), else ``'encoder'`` (l·γ̇)."""
        return 'markers' if self.compliant else 'encoder'
