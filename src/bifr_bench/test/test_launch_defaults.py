"""The shipped launch files start the nodes as their own defaults would, and name only
parameters the nodes declare.

A launch file passes every parameter of its nodes (so that a user reads them there), and so
states each default a second time. This keeps the two the same: with its arguments' defaults,
a file may choose the test (``setup``) and the instruments (``source``); every other value it
passes is the node's declared default, so ``bifr launch`` and ``ros2 run`` start the same
bench. A parameter a node does not declare would be ignored by rclpy without a word (a typo
in a file): each one passed must be declared.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
import yaml
from ament_index_python.packages import get_package_share_directory

from bifr_bench.config import resolve_config_path
from bifr_bench.launching.description import LaunchPlan
from bifr_bench.launching.parser import load
from bifr_bench.nodes.catalog import node_parameters

LAUNCH = Path(get_package_share_directory('bifr_bench')) / 'launch'
# The launch files a user starts, with the arguments that have no default.
FILES = {
    'fixed_test.launch.xml': {},
    'oscillatory_test.launch.xml': {},
    'lab_fixed_test.launch.xml': {},
    'lab_oscillatory_test.launch.xml': {},
    'replay.launch.xml': {'bag': 'bags/oscillatory_A', 'setup': 'oscillatory'},
}
# What a file is for: the test it runs and the instruments it reads.
CHOSEN_BY_THE_FILE = frozenset({'setup', 'source'})


def _node_parameters(argv: tuple[str, ...]) -> dict[str, Any]:
    """The ``-p name:=value`` pairs of a command line, each value read as YAML (as ROS does)."""
    pairs = [argv[i + 1].split(':=', 1) for i, word in enumerate(argv) if word == '-p']
    return {name: yaml.safe_load(value) for name, value in pairs}


def _findings(plan: LaunchPlan) -> tuple[list[str], list[str]]:
    """The parameters the plan's bench nodes are passed that they do not declare, and those
    passed with another value than the node's default (``CHOSEN_BY_THE_FILE`` aside)."""
    undeclared: list[str] = []
    different: list[str] = []
    for process in plan.processes:
        declared = node_parameters(Path(process.argv[0]).name)
        if not declared:  # not a bench node (the recorder, the player)
            continue
        defaults = {p.name: p.default for p in declared}
        passed = _node_parameters(process.argv)
        undeclared += [f'{process.name}.{key}' for key in passed if key not in defaults]
        for key, value in passed.items():
            if key not in defaults or key in CHOSEN_BY_THE_FILE:
                continue
            if key == 'config_file':  # the installed file of robot_model, as the node's ''
                robot_model = passed.get('robot_model', defaults['robot_model'])
                same = (resolve_config_path(robot_model, value)
                        == resolve_config_path(robot_model, defaults[key]))
            else:
                same = value == defaults[key] and type(value) is type(defaults[key])
            if not same:
                different.append(f'{process.name}.{key}: {value!r} (node: {defaults[key]!r})')
    return undeclared, different


def test_every_shipped_launch_file_is_checked() -> None:
    shipped = {path.name for path in LAUNCH.glob('*.launch.xml')}
    # bench.launch.xml is the graph the test files include (checked through them).
    assert shipped - {'bench.launch.xml'} == set(FILES)


@pytest.mark.parametrize('file', sorted(FILES))
def test_a_launch_file_passes_declared_parameters_with_the_nodes_defaults(file: str) -> None:
    plan = load(LAUNCH / file, FILES[file])
    assert any(node_parameters(Path(p.argv[0]).name) for p in plan.processes), file
    undeclared, different = _findings(plan)
    assert not undeclared, f'{file} passes parameters its nodes do not declare: {undeclared}'
    assert not different, f"{file} passes values other than the nodes' defaults: {different}"


def test_a_changed_default_and_a_mistyped_name_are_found(tmp_path: Path) -> None:
    # A copy of the fixed test with one argument's default changed, including a copy of the
    # graph with one parameter's name mistyped, gives both findings.
    bench = (LAUNCH / 'bench.launch.xml').read_text()
    mistyped = bench.replace('<param name="seed"', '<param name="sead"', 1)
    assert mistyped != bench
    (tmp_path / 'bench.launch.xml').write_text(mistyped)
    test = (LAUNCH / 'fixed_test.launch.xml').read_text()
    changed = (test.replace('name="frequency" default="6.0"', 'name="frequency" default="7.0"')
               .replace('$(find-pkg-share bifr_bench)/launch/bench.launch.xml',
                        str(tmp_path / 'bench.launch.xml')))
    assert changed.count('7.0') == test.count('7.0') + 1 and str(tmp_path) in changed
    (tmp_path / 'fixed_test.launch.xml').write_text(changed)
    undeclared, different = _findings(load(tmp_path / 'fixed_test.launch.xml', {}))
    assert undeclared == ['load_cell.sead']
    assert different == ['bench_sim.frequency: 7.0 (node: 6.0)']
