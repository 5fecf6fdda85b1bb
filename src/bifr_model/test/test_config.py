"""Configuration: shipped defaults, YAML round trip, strict validation with clear errors."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import pytest
import yaml
from bifr_model.config import (
    PITCH_KEYS,
    config_from_dict,
    config_to_dict,
    default_config,
    default_config_path,
    extra_sections,
    load_config,
    read_section,
    save_config,
)
from bifr_model.errors import ConfigError


@pytest.mark.parametrize('model, wings', [('A', 2), ('B', 4)])
def test_defaults_load_and_match_their_model(model: str, wings: int) -> None:
    config = default_config(model)
    assert config.robot.model == model
    assert config.robot.wing_count == wings
    assert config.aerodynamics.interaction == (model == 'B')
    assert config.bench.flapping_frequency == 6.0
    text = default_config_path(model).read_text('utf-8')
    assert text.count('ASSUMPTION') >= 10


def test_stroke_convention() -> None:
    a, b = default_config('A').robot, default_config('B').robot
    assert a.stroke_amplitude == pytest.approx(2.0 * math.radians(a.flapping_amplitude_deg))
    assert b.stroke_amplitude == pytest.approx(math.radians(b.flapping_amplitude_deg))
    assert b.mid_stroke_angle == pytest.approx(0.5 * b.flapping_amplitude)


@pytest.mark.parametrize('model', ['A', 'B'])
def test_save_load_round_trip_keeps_every_value(model: str, tmp_path: Path) -> None:
    config = default_config(model)
    path = tmp_path / 'robot.yaml'
    save_config(config, path, extra_sections={'sensors': {'load_cell': {'rate': 1000}}},
                header='a test file')
    again = load_config(path)
    assert again == config
    assert read_section(path, 'sensors') == {'load_cell': {'rate': 1000}}
    assert extra_sections(path) == {'sensors': {'load_cell': {'rate': 1000}}}
    assert path.read_text().startswith('# a test file\n')


def test_other_top_level_sections_are_ignored(tmp_path: Path) -> None:
    data = config_to_dict(default_config('A'))
    data['sensors'] = {'anything': [1, 2, 3], 'unknown_key': 'x'}
    path = tmp_path / 'robot.yaml'
    path.write_text(yaml.safe_dump(data))
    assert load_config(path) == default_config('A')
    assert read_section(path, 'missing') == {}


def _with(model: str, section: str, key: str, value: object) -> dict:
    data = copy.deepcopy(config_to_dict(default_config(model)))
    target = data
    for part in section.split('.'):
        target = target[part]
    if value is _DELETE:
        del target[key]
    else:
        target[key] = value
    return data


_DELETE = object()

BAD = [
    ('A', 'robot', 'wing_length', -0.1, 'robot.wing_length = -0.1'),
    ('A', 'robot', 'wing_length', 'long', "robot.wing_length = 'long' is not a number"),
    ('A', 'robot', 'wing_length', float('nan'), 'robot.wing_length = nan'),
    ('A', 'robot', 'wing_length', True, 'robot.wing_length = True is not a number'),
    ('A', 'robot', 'wing_length', 10**400, 'robot.wing_length = 1000000'),
    ('A', 'robot', 'wing_length', '1e9', 'robot.wing_length = 1000000000.0 is outside'),
    ('A', 'robot', 'wing_length', _DELETE, 'robot.wing_length is missing'),
    ('A', 'robot', 'wing_area', 1.0, 'robot.wing_area = 1.0 is outside the allowed range'),
    ('A', 'robot', 'wing_count', 4, 'robot.wing_count = 4 is not allowed for model A'),
    ('A', 'robot', 'model', 'C', "robot.model = 'C' is not allowed"),
    ('A', 'robot', 'wingspan', 0.3, 'robot.wingspan is not a known key'),
    ('A', 'robot', 'flapping_amplitude_deg', 120.0, 'robot.flapping_amplitude_deg = 120.0'),
    ('A', 'robot', 'mass', 0.0, 'robot.mass = 0.0 is outside the allowed range (0, 10] kg'),
    ('A', 'robot', 'section_thickness', 0.5, 'robot.section_thickness = 0.5'),
    ('A', 'robot.chord', 'shape', 'square', "robot.chord.shape = 'square' is not allowed"),
    ('A', 'robot.chord', 'r_over_R', [0.0, 1.0], 'takes no table'),
    ('A', 'robot.flapping_profile', 'crank', 5.0, 'robot.flapping_profile.crank = 5.0'),
    ('A', 'robot.flapping_profile', 'ground', 9.0, 'Grashof'),
    ('A', 'robot.flapping_profile', 'kind', 'cam', "robot.flapping_profile.kind = 'cam'"),
    ('A', 'bench', 'rod_length', 0.0, 'bench.rod_length = 0.0 is outside the allowed range'),
    ('A', 'bench', 'air_density', -1.2, 'bench.air_density = -1.2'),
    ('A', 'bench', 'flapping_frequency', 1e6, 'bench.flapping_frequency = 1000000.0'),
    ('A', 'bench', 'hinge_damping', [1], 'bench.hinge_damping = [1] is not a number'),
    ('A', 'bench', 'temperature', 20, 'bench.temperature is not a known key'),
    ('A', 'aerodynamics', 'translational_coefficient', -1, 'translational_coefficient = -1.0'),
    ('A', 'aerodynamics', 'interaction', True, 'aerodynamics.interaction = True is not allowed'),
    ('A', 'aerodynamics', 'interaction', 'yes', "aerodynamics.interaction = 'yes'"),
    ('A', 'aerodynamics', 'blade_elements', 1.5, 'aerodynamics.blade_elements = 1.5'),
    ('A', 'aerodynamics', 'blade_elements', 1, 'aerodynamics.blade_elements = 1'),
    ('A', 'aerodynamics.pitch', 'A04', 0.0, 'aerodynamics.pitch.A04 is not a known key'),
    ('A', 'aerodynamics.pitch', 'B23', float('inf'), 'aerodynamics.pitch.B23 = inf'),
    ('A', 'aerodynamics.pitch', 'A11', None, 'aerodynamics.pitch.A11 = None is not a number'),
    ('B', 'aerodynamics', 'peel_chord_fraction', 1.5, 'aerodynamics.peel_chord_fraction = 1.5'),
    ('B', 'aerodynamics', 'interaction_angle_deg', -5, 'interaction_angle_deg = -5.0'),
    ('B', 'robot.chord', 'r_over_R', [0.0, 0.5, 0.4, 0.8, 0.9, 1.0], 'must increase strictly'),
    ('B', 'robot.chord', 'chord_over_mean', [1.0, 2.0], 'has 6'),
    ('B', 'robot.chord', 'chord_over_mean', [1, 1, 1, 'x', 1, 1], 'finite numbers'),
]


@pytest.mark.parametrize('model, section, key, value, message', BAD)
def test_bad_value_gives_documented_error(model: str, section: str, key: str, value: object,
                                          message: str) -> None:
    with pytest.raises(ConfigError) as info:
        config_from_dict(_with(model, section, key, value))
    assert message in str(info.value)


def test_exponent_notation_without_a_dot_is_a_number(tmp_path: Path) -> None:
    path = tmp_path / 'robot.yaml'
    text = default_config_path('A').read_text().replace('wing_area: 0.0090', 'wing_area: 9e-3')
    path.write_text(text)
    assert yaml.safe_load(text)['robot']['wing_area'] == '9e-3'     # PyYAML's reading
    assert load_config(path).robot.wing_area == 9e-3


def test_error_names_allowed_range() -> None:
    with pytest.raises(ConfigError, match=r'allowed range \(0, 10\] m'):
        config_from_dict(_with('A', 'bench', 'rod_length', 20.0))


def test_file_errors_name_the_file(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match='cannot read'):
        load_config(tmp_path / 'missing.yaml')
    bad = tmp_path / 'bad.yaml'
    bad.write_text('robot: [unclosed')
    with pytest.raises(ConfigError, match='not valid YAML'):
        load_config(bad)
    bad.write_text('robot: {}\n')
    with pytest.raises(ConfigError, match="section 'bench' is missing"):
        load_config(bad)
    bad.write_text('- 1\n- 2\n')
    with pytest.raises(ConfigError, match='must be a mapping'):
        load_config(bad)
    with pytest.raises(ConfigError, match="model = 'Z'"):
        default_config('Z')


def test_replace_validates_again() -> None:
    config = default_config('A')
    import dataclasses
    with pytest.raises(ConfigError, match='robot.mass'):
        config.replace(robot=dataclasses.replace(config.robot, mass=-1.0))


def test_the_mount_override_is_one_function() -> None:
    # The one override bench_sim, the estimator and Bench share: none or '' keeps the file's.
    config = default_config('A')
    assert config.bench.mount == 'spring'
    assert config.with_mount(None) is config and config.with_mount('') is config
    rigid = config.with_mount('rigid')
    assert rigid.bench.mount == 'rigid' and rigid.robot == config.robot
    assert rigid.bench.mount_stiffness == config.bench.mount_stiffness
    with pytest.raises(ConfigError, match='bench.mount'):
        config.with_mount('hinge')


def test_pitch_keys_are_the_papers_fifteen() -> None:
    assert len(PITCH_KEYS) == 15 and len(set(PITCH_KEYS)) == 15
    assert set(default_config('A').aerodynamics.pitch) == set(PITCH_KEYS)
