"""Robot, bench and model-coefficient configuration, loaded from and saved to YAML.

A configuration file holds one robot on one bench. Three top-level sections are read here:

``robot``
    the flapping robot: model ``A`` (two wings) or ``B`` (four wings, clap-and-peel),
    wing count N, wing length R, area S of one wing, chord distribution c(r), flapping
    amplitude φ₀, flapping profile, mass m and section thickness a.
``bench``
    the test stand: pendulum rod length l and mass m_r, hinge damping c, gravity g, air
    density ρ, flapping frequency f and spin-up time of the motor.
``aerodynamics``
    the coefficients of the quasi-steady model: the pitch coefficients A01…A23, B11…B23,
    C_t, C_R, C_F, the clap-and-peel parameters and the number of blade elements.

Any other top-level section (``sensors``, …) belongs to other parts of the bench and is
ignored by :func:`load_config`; read it with :func:`read_section`.

A file with a top-level ``model: A`` (or ``B``) is an **overlay**: its sections are merged
over the shipped default of that model (:func:`default_config_path`), mapping by mapping,
key by key, and any other value (a number, a list) replaces the default's. The bench's
per-robot files are overlays (they add ``uncertainty``, ``simulation`` and ``sensors``), so
that every value of the model exists once, here; a fit writes a whole file (no ``model``).

Inside the three sections validation is strict: an unknown key, a missing key, a wrong
type or a value out of range raises :class:`~bifr_model.errors.ConfigError` naming
``section.key``, the value and the allowed range. SI units everywhere; angles in degrees
only in keys ending ``_deg``.
"""

from __future__ import annotations

import copy
import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from .errors import ConfigError

MODELS = ('A', 'B')
WING_COUNT = {'A': 2, 'B': 4}
CHORD_SHAPES = ('rectangular', 'elliptic', 'tabulated')
PROFILE_KINDS = ('sinusoid', 'crank_rocker')
MOUNT_KINDS = ('rigid', 'spring', 'rod')
PITCH_KEYS = ('A01', 'A02', 'A03', 'A11', 'A12', 'A13', 'A21', 'A22', 'A23',
              'B11', 'B12', 'B13', 'B21', 'B22', 'B23')
SECTIONS = ('robot', 'bench', 'aerodynamics')


@dataclass(frozen=True)
class ChordConfig:
    """Chord distribution c(r) along the span.

    Attributes:
        shape: ``rectangular`` (c = S/R), ``elliptic`` (c = 4S/(πR)·√(1 − (r/R)²), the
            largest chord at the root) or ``tabulated`` (piecewise linear through the table).
        r_over_R: spanwise stations r/R of the table, increasing from 0 to 1 (tabulated only).
        chord_over_mean: chord at those stations relative to the mean chord; the table is
            rescaled so that the wing area is exactly S (tabulated only).
    """

    shape: str = 'rectangular'
    r_over_R: tuple[float, ...] = ()
    chord_over_mean: tuple[float, ...] = ()


@dataclass(frozen=True)
class ProfileConfig:
    """Shape of the flapping angle over one cycle.

    Attributes:
        kind: ``sinusoid`` or ``crank_rocker`` (the four-bar linkage of both robots).
        crank, coupler, rocker, ground: link lengths of the crank-rocker, any unit (only
            their ratios matter: the output is rescaled to the configured stroke Φ).
    """

    kind: str = 'sinusoid'
    crank: float = 1.0
    coupler: float = 4.0
    rocker: float = 2.5
    ground: float = 4.0


@dataclass(frozen=True)
class RobotConfig:
    """The flapping robot.

    Attributes:
        model: ``A`` (two wings) or ``B`` (four wings, clap-and-peel).
        wing_count: number of wings N (2 for model A, 4 for model B).
        wing_length: wing length R (m), root to tip.
        wing_area: area S of one wing (m²).
        chord: chord distribution c(r).
        flapping_amplitude_deg: φ₀ (deg). Model A: φ = φ₀·cos(2πft), stroke Φ = 2φ₀.
            Model B: φ = (φ₀/2)(1 + cos 2πft) measured from the clap plane, stroke Φ = φ₀.
        flapping_profile: sinusoid or crank-rocker shape of φ(t).
        mass: robot mass m (kg).
        section_thickness: thickness a of the wing section (m), in m11 = ¼πρa².
        wing_areal_density: σ (kg/m²), mass per unit area of the flat-plate wing model
            (:mod:`bifr_model.wing_inertia`); 0 means massless wings (no inertial reaction).
    """

    model: str
    wing_count: int
    wing_length: float
    wing_area: float
    chord: ChordConfig
    flapping_amplitude_deg: float
    flapping_profile: ProfileConfig
    mass: float
    section_thickness: float
    wing_areal_density: float = 0.0

    @property
    def flapping_amplitude(self) -> float:
        """φ₀ in rad."""
        return math.radians(self.flapping_amplitude_deg)

    @property
    def stroke_amplitude(self) -> float:
        """Stroke Φ of one wing (rad): 2φ₀ for model A, φ₀ for model B."""
        return (2.0 if self.model == 'A' else 1.0) * self.flapping_amplitude

    @property
    def mid_stroke_angle(self) -> float:
        """φ half-way between the stroke ends (rad): 0 (A) or φ₀/2 (B, from the clap plane)."""
        return 0.0 if self.model == 'A' else 0.5 * self.flapping_amplitude


@dataclass(frozen=True)
class BenchConfig:
    """The test stand and the operating point.

    Attributes:
        rod_length: pendulum rod length l (m), hinge to robot.
        rod_mass: rod mass m_r (kg), uniform rod.
        hinge_damping: viscous damping c of the hinge (N·m·s/rad).
        gravity: g (m/s²).
        air_density: ρ (kg/m³).
        flapping_frequency: f (Hz) the motor runs at after spin-up.
        spin_up_time: time (s) over which the frequency ramps from 0 to f.
        mount: how the robot sits at the rod's end (:mod:`bifr_model.mount`): ``rigid``
            (today's rigid pendulum), ``spring`` (a spring–damper of stiffness
            ``mount_stiffness`` between rod end and robot) or ``rod`` (the rod's first
            bending mode from ``rod_youngs_modulus`` and ``rod_diameter``).
        mount_stiffness: k (N/m) of the ``spring`` mount.
        mount_damping_ratio: ζ_m, damping ratio the mount's damper alone gives the
            compliant mode (``spring`` and ``rod``).
        rod_youngs_modulus: E (Pa) of the rod (``rod`` mount).
        rod_diameter: d (m) of the round rod (``rod`` mount); its density is
            m_r/(πd²l/4), so that the rod mass has one source.
        stroke_plane_angle_deg: β (deg), angle of the thrust axis (the stroke plane's
            normal) from the swing's tangent, positive towards the hinge; 0: thrust along
            the tangent (the paper's photos).
    """

    rod_length: float
    rod_mass: float
    hinge_damping: float
    gravity: float
    air_density: float
    flapping_frequency: float
    spin_up_time: float
    mount: str = 'rigid'
    mount_stiffness: float = 0.0
    mount_damping_ratio: float = 0.0
    rod_youngs_modulus: float = 0.0
    rod_diameter: float = 0.0
    stroke_plane_angle_deg: float = 0.0

    @property
    def stroke_plane_angle(self) -> float:
        """β in rad."""
        return math.radians(self.stroke_plane_angle_deg)


# The named model options of the aerodynamics section (docs/model.md, "Beyond the paper"):
# key -> allowed values, the paper's model first (the default).
MODEL_OPTIONS: dict[str, tuple[str, ...]] = {
    'added_mass': ('paper', 'potential_flow'),
    'added_mass_reference': ('leading_edge', 'mid_chord'),
    'inflow': ('none', 'momentum', 'dynamic'),
    'rotational_force': ('kutta_joukowski', 'plate_normal'),
}


@dataclass(frozen=True)
class AerodynamicsConfig:
    """Coefficients of the quasi-steady blade-element model.

    Attributes:
        pitch: the pitch coefficients A01…A23, B11…B23 of
            η(r,t) = Σ a_i(r)cos(2πift) + b_i(r)sin(2πift), a_i = A_i1 r + A_i2 r² + A_i3 r³
            (A_ij in rad/m^j, r in m).
        translational_coefficient: C_t.
        rotational_coefficient: C_R.
        fling_coefficient: C_F (four-wing model).
        interaction: whether the clap-and-peel terms are on (model B only).
        interaction_angle_deg: φ_int (deg), opening angle from the clap plane below which a
            wing interacts with its partner.
        peel_chord_fraction: κ, fraction of the chord in contact with the partner wing at the
            clap (c_eff = c·(1 − κ(1 − φ/φ_int)) inside the interaction zone).
        fling_transition_deg: δ (deg), opening angle over which the fling circulation is
            blended in and out at both ends of the zone (0: the paper's sharp switch).
        blade_elements: number of spanwise blade elements.
        added_mass: ``paper`` (the paper's form: component derivatives in the rotating
            section frame) or ``potential_flow`` (Kirchhoff: −d(P·e)/dt of the section's
            added-mass momentum P, with the ω×P terms and ṁ22 of a varying c_eff).
        added_mass_reference: point of the section whose velocity the added-mass momentum
            uses: ``leading_edge`` (the paper) or ``mid_chord`` (the flat plate's centre,
            where m11 and m22 are the added masses of a translating plate).
        inflow: ``none`` (the paper: still air), ``momentum`` (the mean induced velocity of
            an actuator disc of the swept area, T̄ = 2ρA_d v_i(v_i + Δv̄), added to Δv) or
            ``dynamic`` (the same disc with its apparent mass m_d: m_d v̇_i = T(t) −
            2ρA_d v_i|v_i + Δv|, periodic over the cycle).
        rotational_force: direction of the force of the rotational and fling circulation:
            ``kutta_joukowski`` (the paper: ρv×Γ, perpendicular to v, its thrust ρΓ·rφ̇
            whatever Δv is) or ``plate_normal`` (Sane & Dickinson 2002: magnitude ρΓ|v|,
            normal to the plate).
    """

    pitch: Mapping[str, float]
    translational_coefficient: float
    rotational_coefficient: float
    fling_coefficient: float = 0.0
    interaction: bool = False
    interaction_angle_deg: float = 0.0
    peel_chord_fraction: float = 0.0
    fling_transition_deg: float = 0.0
    blade_elements: int = 50
    added_mass: str = 'paper'
    added_mass_reference: str = 'leading_edge'
    inflow: str = 'none'
    rotational_force: str = 'kutta_joukowski'

    @property
    def is_paper_model(self) -> bool:
        """Whether every model option is the paper's (:data:`MODEL_OPTIONS`, first value)."""
        return all(getattr(self, key) == values[0] for key, values in MODEL_OPTIONS.items())

    @property
    def interaction_angle(self) -> float:
        """φ_int in rad."""
        return math.radians(self.interaction_angle_deg)

    @property
    def fling_transition(self) -> float:
        """δ in rad."""
        return math.radians(self.fling_transition_deg)


@dataclass(frozen=True)
class BenchModelConfig:
    """One robot on one bench with its model coefficients."""

    robot: RobotConfig
    bench: BenchConfig
    aerodynamics: AerodynamicsConfig

    def replace(self, **sections: Any) -> BenchModelConfig:
        """Return a copy with whole sections replaced, validated again."""
        new = dataclasses.replace(self, **sections)
        return config_from_dict(config_to_dict(new))

    def with_mount(self, mount: str | None) -> BenchModelConfig:
        """Return a copy whose ``bench.mount`` is ``mount`` (how the robot sits on the rod's
        end: one of MOUNT_KINDS), validated again; None or ``''``: this one unchanged (the
        file's own ``bench.mount``).

        The one override of the mount that the physics, the simulator node and the
        estimator node share: Δv's sensor and T̄ depend on it, so all must agree.
        """
        if not mount:
            return self
        return self.replace(bench=dataclasses.replace(self.bench, mount=mount))


# --------------------------------------------------------------------------- validation

@dataclass(frozen=True)
class _Range:
    low: float
    high: float
    low_open: bool = False
    high_open: bool = False
    unit: str = ''

    def contains(self, value: float) -> bool:
        above = value > self.low if self.low_open else value >= self.low
        below = value < self.high if self.high_open else value <= self.high
        return above and below

    def __str__(self) -> str:
        left = '(' if self.low_open else '['
        right = ')' if self.high_open else ']'
        unit = f' {self.unit}' if self.unit else ''
        return f'{left}{self.low:g}, {self.high:g}{right}{unit}'


#: The flapping frequencies f a configuration and the bench physics allow.
FLAPPING_FREQUENCY_RANGE = _Range(0.0, 200.0, low_open=True, unit='Hz')


def _float(section: str, data: Mapping[str, Any], key: str, allowed: _Range,
           default: float | None = None) -> float:
    if key not in data:
        if default is not None:
            return default
        raise ConfigError(f'{section}.{key} is missing (allowed range {allowed})')
    raw = data[key]
    try:
        # PyYAML reads exponent notation without a dot (9e-3) as a string: accept it.
        if isinstance(raw, bool) or not isinstance(raw, (int, float, str)):
            raise TypeError
        value = float(raw)
    except (TypeError, ValueError, OverflowError):
        raise ConfigError(f'{section}.{key} = {raw!r} is not a number '
                          f'(allowed range {allowed})') from None
    if not math.isfinite(value) or not allowed.contains(value):
        raise ConfigError(f'{section}.{key} = {value!r} is outside the allowed range {allowed}')
    return value


def _choice(section: str, data: Mapping[str, Any], key: str, allowed: Sequence[Any],
            default: Any = None) -> Any:
    if key not in data:
        if default is not None:
            return default
        raise ConfigError(f'{section}.{key} is missing (allowed: {", ".join(map(str, allowed))})')
    value = data[key]
    if value not in allowed or isinstance(value, bool) != isinstance(allowed[0], bool):
        raise ConfigError(f'{section}.{key} = {value!r} is not allowed '
                          f'(allowed: {", ".join(map(str, allowed))})')
    return value


def _mapping(section: str, value: Any, keys: Sequence[str]) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise ConfigError(f'{section} = {value!r} is not a mapping (expected keys: '
                          f'{", ".join(keys)})')
    unknown = [k for k in value if k not in keys]
    if unknown:
        raise ConfigError(f'{section}.{unknown[0]} is not a known key '
                          f'(allowed keys: {", ".join(keys)})')
    return value


def _chord(data: Any, section: str) -> ChordConfig:
    data = _mapping(section, data, ('shape', 'r_over_R', 'chord_over_mean'))
    shape = _choice(section, data, 'shape', CHORD_SHAPES)
    if shape != 'tabulated':
        if 'r_over_R' in data or 'chord_over_mean' in data:
            raise ConfigError(f'{section}.shape = {shape!r} takes no table '
                              f'(r_over_R and chord_over_mean are for shape tabulated)')
        return ChordConfig(shape)
    table = []
    for key in ('r_over_R', 'chord_over_mean'):
        values = data.get(key)
        if (not isinstance(values, Sequence) or isinstance(values, str) or len(values) < 2
                or any(isinstance(v, bool) or not isinstance(v, (int, float))
                       or not math.isfinite(v) for v in values)):
            raise ConfigError(f'{section}.{key} = {values!r} must be a list of at least two '
                              f'finite numbers')
        table.append(tuple(float(v) for v in values))
    stations, chords = table
    if len(stations) != len(chords):
        raise ConfigError(f'{section}.chord_over_mean has {len(chords)} values but '
                          f'{section}.r_over_R has {len(stations)} (allowed: equal lengths)')
    if stations[0] != 0.0 or stations[-1] != 1.0 or any(
            b <= a for a, b in zip(stations, stations[1:], strict=False)):
        raise ConfigError(f'{section}.r_over_R = {list(stations)!r} must increase strictly '
                          f'from 0 to 1')
    if min(chords) < 0.0 or max(chords) <= 0.0:
        raise ConfigError(f'{section}.chord_over_mean = {list(chords)!r} must be >= 0 and '
                          f'not all zero')
    return ChordConfig(shape, stations, chords)


def _profile(data: Any, section: str) -> ProfileConfig:
    data = _mapping(section, data, ('kind', 'crank', 'coupler', 'rocker', 'ground'))
    kind = _choice(section, data, 'kind', PROFILE_KINDS)
    if kind == 'sinusoid':
        extra = [k for k in data if k != 'kind']
        if extra:
            raise ConfigError(f'{section}.{extra[0]} is not used by kind sinusoid '
                              f'(link lengths are for kind crank_rocker)')
        return ProfileConfig(kind)
    link = _Range(0.0, 1e3, low_open=True)
    lengths = {k: _float(section, data, k, link) for k in ('crank', 'coupler', 'rocker', 'ground')}
    crank = lengths['crank']
    others = sorted(v for k, v in lengths.items() if k != 'crank')
    if crank >= others[0]:
        raise ConfigError(f'{section}.crank = {crank!r} must be the shortest link of a '
                          f'crank-rocker (allowed: < {others[0]:g})')
    if crank + others[-1] > others[0] + others[1]:
        raise ConfigError(f'{section}: crank + longest link = {crank + others[-1]:g} exceeds '
                          f'the sum of the other two ({others[0] + others[1]:g}); '
                          f'the linkage is not a crank-rocker (Grashof condition)')
    return ProfileConfig(kind, **lengths)


def _robot(data: Any) -> RobotConfig:
    keys = ('model', 'wing_count', 'wing_length', 'wing_area', 'chord',
            'flapping_amplitude_deg', 'flapping_profile', 'mass', 'section_thickness',
            'wing_areal_density')
    data = _mapping('robot', data, keys)
    model = _choice('robot', data, 'model', MODELS)
    count = data.get('wing_count')
    if count != WING_COUNT[model] or isinstance(count, bool):
        raise ConfigError(f'robot.wing_count = {count!r} is not allowed for model {model} '
                          f'(allowed: {WING_COUNT[model]})')
    length = _float('robot', data, 'wing_length', _Range(0.0, 2.0, low_open=True, unit='m'))
    area = _float('robot', data, 'wing_area',
                  _Range(0.0, length * length, low_open=True, unit='m² (mean chord <= R)'))
    if 'chord' not in data:
        raise ConfigError('robot.chord is missing (allowed shapes: ' + ', '.join(CHORD_SHAPES)
                          + ')')
    chord = _chord(data['chord'], 'robot.chord')
    amplitude = _float('robot', data, 'flapping_amplitude_deg',
                       _Range(0.0, 90.0, low_open=True, unit='deg'))
    if 'flapping_profile' not in data:
        raise ConfigError('robot.flapping_profile is missing (allowed kinds: '
                          + ', '.join(PROFILE_KINDS) + ')')
    profile = _profile(data['flapping_profile'], 'robot.flapping_profile')
    mass = _float('robot', data, 'mass', _Range(0.0, 10.0, low_open=True, unit='kg'))
    thickness = _float('robot', data, 'section_thickness',
                       _Range(0.0, area / length, unit='m (at most the mean chord)'))
    density = _float('robot', data, 'wing_areal_density', _Range(0.0, 10.0, unit='kg/m²'),
                     default=0.0)
    if density * area * count >= mass:
        raise ConfigError(f'robot.wing_areal_density = {density!r} gives wings of '
                          f'{density * area * count:g} kg, not less than robot.mass = {mass!r} '
                          f'(allowed: wings lighter than the robot)')
    return RobotConfig(model, count, length, area, chord, amplitude, profile, mass, thickness,
                       density)


def _bench(data: Any) -> BenchConfig:
    keys = ('rod_length', 'rod_mass', 'hinge_damping', 'gravity', 'air_density',
            'flapping_frequency', 'spin_up_time', 'mount', 'mount_stiffness',
            'mount_damping_ratio', 'rod_youngs_modulus', 'rod_diameter', 'stroke_plane_angle_deg')
    data = _mapping('bench', data, keys)
    mount = _choice('bench', data, 'mount', MOUNT_KINDS, default='rigid')
    stiffness = _float('bench', data, 'mount_stiffness', _Range(0.0, 1e9, unit='N/m'),
                       default=0.0)
    modulus = _float('bench', data, 'rod_youngs_modulus', _Range(0.0, 1e12, unit='Pa'),
                     default=0.0)
    diameter = _float('bench', data, 'rod_diameter', _Range(0.0, 0.1, unit='m'), default=0.0)
    if mount == 'spring' and stiffness <= 0.0:
        raise ConfigError(f'bench.mount_stiffness = {stiffness!r} must be > 0 N/m for '
                          f'bench.mount = spring (allowed range (0, 1e+09] N/m)')
    if mount == 'rod' and (modulus <= 0.0 or diameter <= 0.0):
        raise ConfigError(f'bench.rod_youngs_modulus = {modulus!r} and bench.rod_diameter = '
                          f'{diameter!r} must both be > 0 for bench.mount = rod')
    if mount == 'rod' and not _Range(0.0, 10.0, low_open=True).contains(
            float(data.get('rod_mass', 0.0))):
        raise ConfigError('bench.rod_mass must be > 0 kg for bench.mount = rod (its bending '
                          "mode needs the rod's mass)")
    return BenchConfig(
        rod_length=_float('bench', data, 'rod_length', _Range(0.0, 10.0, low_open=True, unit='m')),
        rod_mass=_float('bench', data, 'rod_mass', _Range(0.0, 10.0, unit='kg')),
        hinge_damping=_float('bench', data, 'hinge_damping',
                             _Range(0.0, 100.0, unit='N·m·s/rad')),
        gravity=_float('bench', data, 'gravity', _Range(0.0, 100.0, unit='m/s²')),
        air_density=_float('bench', data, 'air_density',
                           _Range(0.0, 10.0, low_open=True, unit='kg/m³')),
        flapping_frequency=_float('bench', data, 'flapping_frequency',
                                  FLAPPING_FREQUENCY_RANGE),
        spin_up_time=_float('bench', data, 'spin_up_time', _Range(0.0, 600.0, unit='s')),
        mount=mount,
        mount_stiffness=stiffness,
        mount_damping_ratio=_float('bench', data, 'mount_damping_ratio',
                                   _Range(0.0, 1.0, high_open=True), default=0.0),
        rod_youngs_modulus=modulus,
        rod_diameter=diameter,
        stroke_plane_angle_deg=_float('bench', data, 'stroke_plane_angle_deg',
                                      _Range(-90.0, 90.0, low_open=True, high_open=True,
                                             unit='deg'), default=0.0))


def _aerodynamics(data: Any, model: str) -> AerodynamicsConfig:
    keys = ('pitch', 'translational_coefficient', 'rotational_coefficient',
            'fling_coefficient', 'interaction', 'interaction_angle_deg',
            'peel_chord_fraction', 'fling_transition_deg', 'blade_elements',
            *MODEL_OPTIONS)
    data = _mapping('aerodynamics', data, keys)
    if 'pitch' not in data:
        raise ConfigError('aerodynamics.pitch is missing (required keys: '
                          + ', '.join(PITCH_KEYS) + ')')
    pitch_data = _mapping('aerodynamics.pitch', data['pitch'], PITCH_KEYS)
    finite = _Range(-1e12, 1e12, unit='rad/m^j')
    pitch = {k: _float('aerodynamics.pitch', pitch_data, k, finite) for k in PITCH_KEYS}
    interaction = _choice('aerodynamics', data, 'interaction', (False, True), default=False)
    if interaction and model != 'B':
        raise ConfigError(f'aerodynamics.interaction = True is not allowed for model {model} '
                          f'(allowed: True only for model B, the four-wing robot)')
    elements = data.get('blade_elements', 50)
    if isinstance(elements, bool) or not isinstance(elements, int) or not 2 <= elements <= 10000:
        raise ConfigError(f'aerodynamics.blade_elements = {elements!r} is outside the allowed '
                          f'range: integers in [2, 10000]')
    interaction_angle = _float('aerodynamics', data, 'interaction_angle_deg',
                               _Range(0.0, 90.0, unit='deg'), default=0.0)
    transition = _float('aerodynamics', data, 'fling_transition_deg',
                        _Range(0.0, 0.5 * interaction_angle,
                               unit='deg (at most half of interaction_angle_deg)'), default=0.0)
    return AerodynamicsConfig(
        pitch=pitch,
        translational_coefficient=_float('aerodynamics', data, 'translational_coefficient',
                                         _Range(0.0, 10.0)),
        rotational_coefficient=_float('aerodynamics', data, 'rotational_coefficient',
                                      _Range(0.0, 20.0)),
        fling_coefficient=_float('aerodynamics', data, 'fling_coefficient',
                                 _Range(0.0, 20.0), default=0.0),
        interaction=interaction,
        interaction_angle_deg=interaction_angle,
        peel_chord_fraction=_float('aerodynamics', data, 'peel_chord_fraction',
                                   _Range(0.0, 1.0), default=0.0),
        fling_transition_deg=transition,
        blade_elements=elements,
        **{key: _choice('aerodynamics', data, key, values, default=values[0])
           for key, values in MODEL_OPTIONS.items()})


def config_from_dict(data: Mapping[str, Any]) -> BenchModelConfig:
    """Validate a parsed YAML document (other top-level sections are ignored).

    Raises:
        ConfigError: naming the first offending field, its value and the allowed range.
    """
    if not isinstance(data, Mapping):
        raise ConfigError(f'the configuration must be a mapping with sections '
                          f'{", ".join(SECTIONS)}, not {type(data).__name__}')
    for name in SECTIONS:
        if name not in data:
            raise ConfigError(f'section {name!r} is missing (required: {", ".join(SECTIONS)})')
    robot = _robot(data['robot'])
    return BenchModelConfig(robot, _bench(data['bench']),
                            _aerodynamics(data['aerodynamics'], robot.model))


def config_to_dict(config: BenchModelConfig) -> dict[str, Any]:
    """The three sections as plain YAML-ready data (inverse of :func:`config_from_dict`)."""
    robot = dataclasses.asdict(config.robot)
    chord = config.robot.chord
    robot['chord'] = ({'shape': chord.shape} if chord.shape != 'tabulated' else
                      {'shape': chord.shape, 'r_over_R': list(chord.r_over_R),
                       'chord_over_mean': list(chord.chord_over_mean)})
    profile = config.robot.flapping_profile
    robot['flapping_profile'] = ({'kind': 'sinusoid'} if profile.kind == 'sinusoid'
                                 else dataclasses.asdict(profile))
    aero = dataclasses.asdict(config.aerodynamics)
    aero['pitch'] = {k: float(config.aerodynamics.pitch[k]) for k in PITCH_KEYS}
    return {'robot': robot, 'bench': dataclasses.asdict(config.bench), 'aerodynamics': aero}


def yaml_problem(error: yaml.YAMLError) -> str:
    """A YAML error in one line: what is wrong and where (line, column)."""
    problem = getattr(error, 'problem', None) or str(error).splitlines()[0]
    mark = getattr(error, 'problem_mark', None)
    where = f' at line {mark.line + 1}, column {mark.column + 1}' if mark is not None else ''
    return f'{problem}{where}'


#: The top-level key that makes a file an overlay of a shipped default (its value: the model).
OVERLAY_KEY = 'model'


def _merged(base: Any, overlay: Any) -> Any:
    """``overlay`` over ``base``: mappings merged key by key, anything else replaced."""
    if not isinstance(base, Mapping) or not isinstance(overlay, Mapping):
        return copy.deepcopy(overlay)
    merged = dict(base)
    for key, value in overlay.items():
        merged[key] = _merged(base[key], value) if key in base else copy.deepcopy(value)
    return merged


def _resolved(data: Any, path: str | Path) -> Any:
    """The document of a file: an overlay (``model: A``) merged over its model's default."""
    if not isinstance(data, Mapping) or OVERLAY_KEY not in data:
        return data
    model = data[OVERLAY_KEY]
    if not isinstance(model, str) or model not in MODELS:
        raise ConfigError(f'{path}: {OVERLAY_KEY} = {model!r} is not allowed (allowed: '
                          f'{", ".join(MODELS)}: the shipped default the file is merged over)')
    robot = data.get('robot')
    if isinstance(robot, Mapping) and robot.get('model', model) != model:
        raise ConfigError(f'{path}: robot.model = {robot["model"]!r} contradicts '
                          f'{OVERLAY_KEY} = {model!r} (allowed: {model!r} or no robot.model)')
    base = _safe_load(default_config_path(model).read_text(encoding='utf-8'))
    return _merged(base, {k: v for k, v in data.items() if k != OVERLAY_KEY})


# libyaml's safe loader where PyYAML was built with it: the same documents, 10x faster (a
# configuration file took 9 ms to parse in Python, a large share of a bag's replay).
_SAFE_LOADER = getattr(yaml, 'CSafeLoader', yaml.SafeLoader)


def _safe_load(text: str) -> Any:
    return yaml.load(text, Loader=_SAFE_LOADER)


def _read_yaml(path: str | Path) -> Any:
    try:
        text = Path(path).read_text(encoding='utf-8')
    except OSError as exc:
        raise ConfigError(f'{str(path)!r}: cannot read the configuration '
                          f'({exc.strerror})') from None
    try:
        data = _safe_load(text)
    except yaml.YAMLError as exc:
        raise ConfigError(f'{str(path)!r} is not valid YAML: {yaml_problem(exc)}') from None
    return _resolved(data, path)


def read_document(path: str | Path) -> Any:
    """The whole document of a configuration file as plain data, an overlay resolved (the
    default of its ``model`` with the file's sections merged over it).

    Raises:
        ConfigError: the file is unreadable, not YAML, or an overlay of no known model.
    """
    return _read_yaml(path)


def load_config(path: str | Path) -> BenchModelConfig:
    """Load and validate the ``robot``, ``bench`` and ``aerodynamics`` sections of a file.

    Other top-level sections are ignored (see :func:`read_section`).

    Raises:
        ConfigError: the file is unreadable, not YAML, or a value is invalid.
    """
    data = _read_yaml(path)
    try:
        return config_from_dict(data)
    except ConfigError as exc:
        raise ConfigError(f'{path}: {exc}') from None


def read_section(path: str | Path, name: str) -> dict[str, Any]:
    """Return one top-level section of a configuration file as a raw dict ({} if absent)."""
    data = _read_yaml(path)
    if not isinstance(data, Mapping):
        raise ConfigError(f'{path}: the configuration must be a mapping of sections')
    section = data.get(name, {})
    if not isinstance(section, Mapping):
        raise ConfigError(f'{path}: section {name!r} = {section!r} is not a mapping')
    return dict(section)


def extra_sections(path: str | Path) -> dict[str, Any]:
    """Every top-level section of a file other than robot, bench and aerodynamics (raw)."""
    data = _read_yaml(path)
    if not isinstance(data, Mapping):
        raise ConfigError(f'{path}: the configuration must be a mapping of sections')
    return {name: section for name, section in data.items() if name not in SECTIONS}


def save_config(config: BenchModelConfig, path: str | Path,
                extra_sections: Mapping[str, Any] | None = None, header: str = '') -> None:
    """Write a configuration as YAML (comments of the original file are not kept).

    Args:
        config: the configuration.
        path: destination file.
        extra_sections: further top-level sections written after the three of the model
            (e.g. ``sensors`` copied from the input file with :func:`read_section`).
        header: comment lines written at the top of the file (without ``#``).
    """
    data = config_to_dict(config)
    for name, section in (extra_sections or {}).items():
        if name in SECTIONS:
            raise ConfigError(f'extra section {name!r} would overwrite a model section')
        data[name] = section
    lines = ''.join(f'# {line}\n' for line in header.splitlines())
    Path(path).write_text(lines + yaml.safe_dump(data, sort_keys=False), encoding='utf-8')


def default_config(model: str) -> BenchModelConfig:
    """The shipped default configuration of model ``'A'`` or ``'B'``.

    The values are plausible for robots of this class; the file marks every value the paper
    does not give as an assumption.
    """
    if model not in MODELS:
        raise ConfigError(f'model = {model!r} is not allowed (allowed: A, B)')
    return config_from_dict(_safe_load(default_config_path(model).read_text('utf-8')))


def default_config_path(model: str) -> Path:
    """Path of the shipped YAML of model ``'A'`` or ``'B'``."""
    if model not in MODELS:
        raise ConfigError(f'model = {model!r} is not allowed (allowed: A, B)')
    return Path(str(resources.files('bifr_model') / 'config' / f'model_{model.lower()}.yaml'))


__all__ = ['AerodynamicsConfig', 'BenchConfig', 'BenchModelConfig', 'ChordConfig',
           'PITCH_KEYS', 'ProfileConfig', 'RobotConfig', 'config_from_dict', 'config_to_dict',
           'default_config', 'default_config_path', 'extra_sections', 'load_config',
           'read_document', 'read_section', 'MOUNT_KINDS', 'OVERLAY_KEY',
           'save_config']
