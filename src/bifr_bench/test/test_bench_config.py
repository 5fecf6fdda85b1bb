"""The bench's per-robot configuration files."""

from pathlib import Path

import pytest
import yaml
from bifr_model.config import config_to_dict, default_config, load_config

CONFIG_DIR = Path(__file__).resolve().parents[1] / 'config'


@pytest.mark.parametrize('model', ['A', 'B'])
def test_bench_file_holds_bifr_models_default_robot(model: str) -> None:
    # One file per robot holds robot, bench, aerodynamics and sensors; its model sections
    # are bifr_model's defaults (tools/sync_configs.py copies them).
    path = CONFIG_DIR / f'model_{model}.yaml'
    assert config_to_dict(load_config(path)) == config_to_dict(default_config(model))
    content = yaml.safe_load(path.read_text())
    assert set(content['sensors']) == {'load_cell', 'pendulum', 'mocap', 'stroboscope'}
    assert 'simulation' in content
