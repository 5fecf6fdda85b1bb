"""The bench's per-robot configuration files: overlays of bifr_model's defaults."""

from pathlib import Path

import pytest
import yaml
from bifr_model.config import (
    OVERLAY_KEY,
    config_to_dict,
    default_config,
    load_config,
    read_document,
    read_section,
)
from bifr_model.errors import ConfigError

from bifr_bench.config import bench_config_path, node_section
from bifr_bench.errors import StartupError

CONFIG_DIR = Path(__file__).resolve().parents[1] / 'config'


@pytest.mark.parametrize('model', ['A', 'B'])
def test_bench_file_is_an_overlay_of_bifr_models_default(model: str) -> None:
    # The file names its model and holds only what the bench adds: every robot, bench and
    # aerodynamics value is bifr_model's, once (a key added there is here at once).
    path = CONFIG_DIR / f'model_{model}.yaml'
    content = yaml.safe_load(path.read_text())
    assert content[OVERLAY_KEY] == model
    assert set(content) == {OVERLAY_KEY, 'uncertainty', 'simulation', 'sensors'}
    assert config_to_dict(load_config(path)) == config_to_dict(default_config(model))
    assert set(read_section(path, 'sensors')) == {'load_cell', 'pendulum', 'mocap',
                                                  'stroboscope'}
    assert bench_config_path(model).read_text() == path.read_text()   # the installed one


def test_an_overlay_replaces_only_the_keys_it_names(tmp_path: Path) -> None:
    path = tmp_path / 'light.yaml'
    path.write_text('model: B\nrobot: {mass: 0.004}\nbench: {mount: rigid}\n'
                    'aerodynamics: {pitch: {A11: 0.5}}\nsensors: {mocap: {rate: 100.0}}\n')
    config, default = load_config(path), default_config('B')
    assert config.robot.mass == 0.004 and config.bench.mount == 'rigid'
    assert config.aerodynamics.pitch['A11'] == 0.5
    assert config.aerodynamics.pitch['B11'] == default.aerodynamics.pitch['B11']
    assert config.robot.wing_length == default.robot.wing_length
    assert config.bench.rod_length == default.bench.rod_length
    assert node_section(path, 'sensors', 'mocap') == {'rate': 100.0}
    assert OVERLAY_KEY not in read_document(path)


@pytest.mark.parametrize('text, says', [
    ('model: C\n', "model = 'C' is not allowed"),
    ('model: [A]\n', "model = ['A'] is not allowed"),
    ('model: A\nrobot: {model: B}\n', "robot.model = 'B' contradicts model = 'A'"),
    ('model: A\nrobot: {mass: -0.005}\n', 'robot.mass = -0.005 is outside')])
def test_a_bad_overlay_is_named(text: str, says: str, tmp_path: Path) -> None:
    path = tmp_path / 'bad.yaml'
    path.write_text(text)
    with pytest.raises(ConfigError, match=says.replace('[', r'\[').replace(']', r'\]')):
        load_config(path)
    if 'mass' not in text:   # (read_section validates no values)
        with pytest.raises(StartupError, match='config_file'):
            node_section(path, 'sensors')
