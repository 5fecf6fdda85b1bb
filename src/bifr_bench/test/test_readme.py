"""The README's tables say what the code declares."""

import importlib.util
from pathlib import Path

import pytest

from bifr_bench.nodes.catalog import all_node_parameters
from bifr_bench.ros.estimator_io import INPUT_TOPICS, OUTPUT_TOPICS
from bifr_bench.topics import SERVICES, TOPICS, absolute

ROOT = Path(__file__).resolve().parents[3]
README = (ROOT / 'README.md').read_text()


def _tables_tool():
    """tools/parameter_tables.py, which prints the README's tables: one list of the nodes."""
    spec = importlib.util.spec_from_file_location('parameter_tables',
                                                  ROOT / 'tools' / 'parameter_tables.py')
    module = importlib.util.module_from_spec(spec)
    assert spec.loader is not None
    spec.loader.exec_module(module)
    return module


TABLES = _tables_tool()
NODES = dict(all_node_parameters())


@pytest.mark.parametrize('node', sorted(NODES))
def test_every_parameter_is_in_the_readme_with_its_default(node: str) -> None:
    section = README.split(f'### `{node}`', 1)[1].split('\n### ', 1)[0]
    for parameter in NODES[node]:
        assert TABLES.cells(parameter) in section, \
            f'{node}.{parameter.name}: run python tools/parameter_tables.py'


def test_every_topic_is_in_the_readme() -> None:
    assert set(INPUT_TOPICS) | set(OUTPUT_TOPICS) <= set(TOPICS)
    for topic in TOPICS:
        assert f'| `{absolute(topic)}` |' in README, topic


def test_every_service_is_in_the_docs() -> None:
    docs = README + ''.join(p.read_text() for p in sorted((ROOT / 'docs').glob('*.md')))
    for service in SERVICES:
        assert f'`{absolute(service)}`' in docs or f'`{service}`' in docs, service
