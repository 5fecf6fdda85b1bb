"""Bad configuration files: one line naming the key and what is allowed, exit status 2.

The cases come from one source each: the model sections (robot, bench, aerodynamics) from
bifr_model's config dataclasses — every field missing (when it has no default), of the wrong
type, and a mistyped key beside it — and the nodes' sections (simulation, sensors.<node>)
from the nodes' parameter declarations (bifr_bench.nodes.catalog). A field or parameter added
later is covered without touching this file. The model cases run bifr_model's loader; the
node cases start the node in this process with the file as its config_file.
"""

from __future__ import annotations

import copy
import dataclasses
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
import yaml
from bifr_model.config import (
    AerodynamicsConfig,
    BenchConfig,
    RobotConfig,
    load_config,
    read_document,
)
from bifr_model.errors import ConfigError
from test_bad_node_parameters import assert_one_line_error, bad_values, start_in_process

from bifr_bench.config import bench_config_path
from bifr_bench.nodes.catalog import all_node_parameters
from bifr_bench.ros.sensor_node import SENSOR_NAMES

NODES = all_node_parameters()

SECTIONS = {'robot': RobotConfig, 'bench': BenchConfig, 'aerodynamics': AerodynamicsConfig}
# The whole document (the installed overlay merged over bifr_model's default): each case
# writes it as a whole file with one thing wrong.
BASE: dict[str, Any] = read_document(bench_config_path('A'))


def _wrong_type(value: Any) -> Any:
    # PyYAML reads 1.4e10 (no dot or sign in the exponent) as a string; the loader accepts
    # such a number, so its wrong type is a word as for any number.
    if isinstance(value, str):
        try:
            float(value)
        except ValueError:
            return 12345
    return 'abc'


def model_cases() -> Iterator[tuple[str, str, dict[str, Any]]]:
    """(id, the key the message must name, the document)."""
    for section, cls in SECTIONS.items():
        for field in dataclasses.fields(cls):
            key = f'{section}.{field.name}'
            if field.name in BASE[section]:
                if field.default is dataclasses.MISSING and \
                        field.default_factory is dataclasses.MISSING:
                    data = copy.deepcopy(BASE)
                    del data[section][field.name]
                    yield f'{key}-missing', key, data
                data = copy.deepcopy(BASE)
                data[section][field.name] = _wrong_type(data[section][field.name])
                yield f'{key}-wrong-type', key, data
        data = copy.deepcopy(BASE)
        data[section]['mistyped_key'] = 1.0
        yield f'{section}-unknown-key', f'{section}.mistyped_key', data
        data = copy.deepcopy(BASE)
        del data[section]
        yield f'{section}-missing-section', section, data
        data = copy.deepcopy(BASE)
        data[section] = [1, 2]
        yield f'{section}-not-a-mapping', section, data


MODEL_CASES = list(model_cases())


@pytest.mark.parametrize('key, data', [c[1:] for c in MODEL_CASES],
                         ids=[c[0] for c in MODEL_CASES])
def test_bad_model_section_names_the_key(key: str, data: dict[str, Any],
                                         tmp_path: Path) -> None:
    path = tmp_path / 'config.yaml'
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError) as error:
        load_config(path)
    message = str(error.value)
    assert key in message and '\n' not in message, message
    assert 'allowed' in message or 'required' in message or 'expected' in message, message


def node_cases() -> Iterator[tuple[str, str, str, dict[str, Any]]]:
    """(id, node, the key the message must name, the document)."""
    for node, parameters in NODES:
        if node == 'bench_sim':
            path = ('simulation',)
        elif node in SENSOR_NAMES:
            path = ('sensors', node)
        else:
            continue  # no section of its own
        names = {p.name for p in parameters}
        prefix = '.'.join(path)

        def document(values: dict[str, Any], path: tuple[str, ...] = path) -> dict[str, Any]:
            data = copy.deepcopy(BASE)
            section = data
            for key in path:
                section = section.setdefault(key, {})
            section.update(values)
            return data

        yield f'{prefix}-unknown-key', node, f'{prefix}.mistyped_key', document(
            {'mistyped_key': 1.0})
        for p in parameters:
            # The parameters that pick the file itself are not read from it.
            if p.name in {'config_file', 'robot_model', 'csv_file', 'source'} - names or \
                    p.name in {'config_file', 'robot_model'}:
                continue
            for why, value in bad_values(p)[:6]:
                yield f'{prefix}.{p.name}-{why}', node, p.name, document({p.name: value})
    yield 'sensors-unknown-sensor', 'mocap', 'sensors.mocapp', {
        **copy.deepcopy(BASE), 'sensors': {**BASE['sensors'], 'mocapp': {}}}


NODE_CASES = list(node_cases())


@pytest.mark.parametrize('node, key, data', [c[1:] for c in NODE_CASES],
                         ids=[c[0] for c in NODE_CASES])
def test_bad_node_section_is_refused_in_one_line(node: str, key: str, data: dict[str, Any],
                                                 tmp_path: Path,
                                                 capfd: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / 'config.yaml'
    path.write_text(yaml.safe_dump(data))
    status, _ = start_in_process(node, ('-p', f'config_file:={path}'))
    output = capfd.readouterr().err
    assert status == 2, output
    assert_one_line_error(output, key)


FILE_CASES = {
    'missing-file': None,
    'directory': 'DIR',
    'not-yaml': 'robot: [unclosed\n',
    'not-a-mapping': '- 1\n- 2\n',
    'empty': '',
    # Overlays (model: M, merged over bifr_model's default of M).
    'overlay-of-no-model': 'model: C\nsensors: {}\n',
    'overlay-contradicting-its-robot': 'model: A\nrobot: {model: B}\n',
}


@pytest.mark.parametrize('node', [name for name, _ in NODES])
@pytest.mark.parametrize('why', sorted(FILE_CASES))
def test_unusable_config_file_is_refused_in_one_line(node: str, why: str, tmp_path: Path,
                                                     capfd: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / 'config.yaml'
    content = FILE_CASES[why]
    if content == 'DIR':
        path.mkdir()
    elif content is not None:
        path.write_text(content)
    status, _ = start_in_process(node, ('-p', f'config_file:={path}'))
    output = capfd.readouterr().err
    assert status == 2, output
    assert_one_line_error(output, 'config_file', says_allowed=False)


@pytest.mark.parametrize('why', sorted(FILE_CASES))
def test_unusable_model_parameters_file_is_refused_in_one_line(
        why: str, tmp_path: Path, capfd: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / 'fitted.yaml'
    content = FILE_CASES[why]
    if content == 'DIR':
        path.mkdir()
    elif content is not None:
        path.write_text(content)
    status, _ = start_in_process('model', ('-p', f'model_parameters:={path}'))
    output = capfd.readouterr().err
    assert status == 2, output
    assert_one_line_error(output, str(path), says_allowed=False)
