"""The README's tables say what the code declares."""

from pathlib import Path

import pytest

from bifr_bench.nodes import bench_sim, estimator, load_cell, mocap, model, pendulum, stroboscope
from bifr_bench.ros.estimator_io import INPUT_TOPICS, OUTPUT_TOPICS
from bifr_bench.ros.sensor_node import COMMON_PARAMETERS

README = (Path(__file__).resolve().parents[3] / 'README.md').read_text()

NODES = {
    'bench_sim': bench_sim.PARAMETERS,
    'load_cell': COMMON_PARAMETERS + load_cell.PARAMETERS,
    'pendulum': COMMON_PARAMETERS + pendulum.PARAMETERS,
    'mocap': COMMON_PARAMETERS + mocap.PARAMETERS,
    'stroboscope': COMMON_PARAMETERS + stroboscope.PARAMETERS,
    'estimator': estimator.PARAMETERS + estimator.METHOD_PARAMETERS,
    'model': model.PARAMETERS,
}


@pytest.mark.parametrize('node', sorted(NODES))
def test_every_parameter_is_in_the_readme_with_its_default(node: str) -> None:
    section = README.split(f'### `{node}`', 1)[1].split('\n### ', 1)[0]
    for parameter in NODES[node]:
        default = repr(parameter.default) if isinstance(parameter.default, str) \
            else str(parameter.default)
        assert f'| `{parameter.name}` | `{default}` | {parameter.allowed()} |' in section, \
            f'{node}.{parameter.name}: run python tools/parameter_tables.py'


def test_every_topic_is_in_the_readme() -> None:
    for topic in [*INPUT_TOPICS, *OUTPUT_TOPICS, 'bench/state', 'model/prediction']:
        assert f'| `/{topic}` |' in README, topic
