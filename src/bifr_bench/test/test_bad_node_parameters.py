"""Bad input to every node parameter: one line naming the parameter and what is allowed,
exit status 2, no traceback.

The table is generated from the parameters' own declarations (bifr_bench.nodes.catalog), and
the catalog is checked against what each node really declares when it starts, so a new
parameter — or a new node — cannot skip it. Each case runs the node's real start-up in this
process: ``run_node`` (the node's ``main``) with the case's ``--ros-args``, real rclpy and a
real config file; only a node that would start anyway is told to end at once (and fails the
case). A few cases start the installed executables as processes, proving the exit-2 path of
a real process.
"""

from __future__ import annotations

import functools
import importlib
import importlib.metadata
import math
import os
import subprocess
from collections.abc import Callable, Iterator
from contextlib import AbstractContextManager
from dataclasses import dataclass
from pathlib import Path
from typing import Any
from unittest import mock

import pytest
import yaml
from rclpy.node import Node

from bifr_bench.nodes.catalog import all_node_parameters
from bifr_bench.ros.node_main import ROS_PARAMETERS, run_node
from bifr_bench.ros.parameters import Parameter
from bifr_bench.testing import executable

NODES = all_node_parameters()

CATALOG = dict(NODES)
# Parameters that name a file; their bad values are cases of the file tables (other tests).
FILE_PARAMETERS = {'config_file', 'csv_file', 'model_parameters'}


@dataclass(frozen=True)
class Case:
    """One bad value: the rule for ``--ros-args``, the parameter the message must name."""

    node: str
    parameter: str
    rules: tuple[str, ...]
    why: str

    @property
    def id(self) -> str:
        return f'{self.node}-{self.parameter}-{self.why}'


def _yaml(value: Any) -> str:
    """A value as the right-hand side of ``-p name:=VALUE`` (YAML, as rcl reads it)."""
    if isinstance(value, float) and math.isnan(value):
        return '.nan'
    if isinstance(value, float) and math.isinf(value):
        return '.inf' if value > 0 else '-.inf'
    if isinstance(value, str):
        return repr(value) if value == '' else value
    if isinstance(value, list):
        return '[' + ','.join(_yaml(v) for v in value) + ']'
    return yaml.safe_dump(value).splitlines()[0] if isinstance(value, bool) else repr(value)


def _numbers_outside(p: Parameter, kind: type) -> list[tuple[str, Any]]:
    """Values of a number (or of one element of an array) that must be refused."""
    cases: list[tuple[str, Any]] = [('string', 'abc'), ('bool', True)]
    if kind is float:
        cases += [('nan', math.nan), ('inf', math.inf), ('-inf', -math.inf)]
        if p.maximum is None or p.maximum < 1e308:
            cases.append(('huge', 1e308))
        if p.minimum is None or p.minimum > -1e308:
            cases.append(('-huge', -1e308))
        if p.minimum is not None and (p.minimum > 0 or p.exclusive_minimum):
            # A value that must be positive has a smallest meaningful one.
            cases.append(('tiny', 1e-300))
    else:
        cases += [('fraction', 1.5), ('nan', math.nan), ('beyond-int64', 10**20)]
    if p.minimum is not None:
        cases.append(('below', kind(p.minimum - max(1.0, abs(p.minimum)))))
        if p.exclusive_minimum:
            cases.append(('at-exclusive-minimum', kind(p.minimum)))
    if p.maximum is not None:
        cases.append(('above', kind(p.maximum + max(1.0, abs(p.maximum)))))
    return cases


def bad_values(p: Parameter) -> list[tuple[str, Any]]:
    """Every bad value of one parameter, from its declaration."""
    default = p.default
    if isinstance(default, bool):
        return [('string', 'abc'), ('int', 1), ('float', 0.5), ('list', [True])]
    if isinstance(default, str):
        cases: list[tuple[str, Any]] = [('int', 5), ('float', 1.5), ('bool', True),
                                        ('list', ['a', 'b'])]
        if default != '':
            cases.append(('empty-string', ''))
        if p.choices is not None:
            cases.append(('not-a-choice', 'Z' + p.choices[0]))
        return cases
    if isinstance(default, list):
        kind = type(default[0])
        n = p.length if p.length is not None else len(default)
        cases = [('scalar', kind(default[0])), ('empty-list', [])]
        if p.length is not None:
            cases += [('too-short', default[:-1] or [default[0]] * 0),
                      ('too-long', default + default[:1])]
        for why, element in _numbers_outside(p, kind):
            if isinstance(element, (bool, str)):
                cases.append((f'element-{why}', [element] * n))
            else:
                cases.append((f'element-{why}', [element] + list(default[1:n])))
        return [(why, value) for why, value in cases if value != [] or why == 'empty-list']
    return _numbers_outside(p, type(default))


def _cases() -> Iterator[Case]:
    for node, parameters in NODES:
        # A mistyped name (rclpy would ignore it).
        first = parameters[-1]
        yield Case(node, f'{first.name}x', ('-p', f'{first.name}x:={_yaml(first.default)}'),
                   'unknown-name')
        for p in parameters:
            # -p name:= with no value (rcl's own parse error).
            yield Case(node, p.name, ('-p', f'{p.name}:='), 'no-value')
            if p.name in FILE_PARAMETERS:
                continue
            for why, value in bad_values(p):
                yield Case(node, p.name, ('-p', f'{p.name}:={_yaml(value)}'), why)


# Values each inside its range that the node refuses together with the others.
RELATIONS = [
    Case('bench_sim', 'state_rate', ('-p', 'state_rate:=50.0'), 'fewer-than-10-steps-per-cycle'),
    Case('bench_sim', 'state_rate', ('-p', 'state_rate:=20.0', '-p', 'steps_per_sample:=2'),
         'fewer-than-10-steps-per-cycle-with-substeps'),
    Case('mocap', 'rod_marker_distances', ('-p', 'rod_marker_distances:=[0.3,0.1]'),
         'markers-out-of-order'),
    Case('mocap', 'wing_marker_distances', ('-p', 'wing_marker_distances:=[0.05,0.05]'),
         'markers-at-one-place'),
]
CASES = list(_cases()) + RELATIONS


def node_class(name: str) -> type[Node]:
    """The node class of ``bifr_bench.nodes.<name>``."""
    module = importlib.import_module(f'bifr_bench.nodes.{name}')
    classes = [v for v in vars(module).values() if isinstance(v, type)
               and issubclass(v, Node) and v.__module__ == module.__name__]
    assert len(classes) == 1, name
    return classes[0]


def _started(cls: type[Node], seen: dict[str, Any]) -> Callable[[], Node]:
    """Make the node; if it starts (the value was accepted), end its spin at once."""
    @functools.wraps(cls, assigned=('__module__', '__name__'), updated=())
    def make() -> Node:
        node = cls()
        seen['node'] = node
        seen['declared'] = set(node._parameters)
        node.done = True
        return node
    return make


def alone() -> AbstractContextManager[Any]:
    """Start-ups in this process join no peer (ROS_AUTOMATIC_DISCOVERY_RANGE=OFF: Fast DDS
    then accepts no participant but its own).

    Each case creates a DDS participant and deletes it milliseconds later, about 2100 times
    in a run (split over the workers). Deleting a participant first waits, without a
    timeout, for any discovery callback in flight (Fast DDS 2.14's
    ``set_listener(nullptr)``). That wait spins holding the GIL, and beside a busy core it
    can starve the callback of the mutex it needs to end (eProsima/Fast-DDS#6513): the
    process stops for good. It happened once in a full run with a CPU hog, and again in two
    processes making and dropping 20000 participants each on one domain beside a hog. With
    discovery off, two such processes beside a hog and a peer on their domain ran 20000
    each. A refusal needs no peer, and with none no callback can be in flight.
    """
    return mock.patch.dict(os.environ, {'ROS_AUTOMATIC_DISCOVERY_RANGE': 'OFF'})


def start_in_process(name: str, rules: tuple[str, ...]) -> tuple[int, dict[str, Any]]:
    """Run node ``name``'s start-up here with ``--ros-args`` ``rules``: (status, what the
    node held if it started)."""
    seen: dict[str, Any] = {}
    with alone():
        status = run_node(_started(node_class(name), seen), ['--ros-args', *rules])
    return status, seen


def assert_one_line_error(output: str, *names: str, says_allowed: bool = True) -> None:
    """One line, ``error: ...``, naming ``names`` and (``says_allowed``) what is allowed."""
    lines = [line for line in output.splitlines() if line.strip()]
    assert len(lines) == 1, output
    assert lines[0].startswith('error: ') and 'Traceback' not in output, output
    for name in names:
        assert repr(name) in lines[0] or f'{name} ' in lines[0], (name, output)
    if says_allowed:
        assert any(word in lines[0] for word in ('allowed', 'must', 'expected')), output


@pytest.mark.parametrize('case', CASES, ids=[c.id for c in CASES])
def test_bad_parameter_is_refused_in_one_line(case: Case,
                                              capfd: pytest.CaptureFixture[str]) -> None:
    status, seen = start_in_process(case.node, case.rules)
    output = capfd.readouterr().err
    assert status == 2, f'{case.rules}: exit status {status}\n{output}'
    assert_one_line_error(output, case.parameter)


def test_the_table_is_large_and_covers_every_declared_parameter() -> None:
    covered = {(c.node, c.parameter) for c in CASES}
    assert all((node, p.name) in covered for node, ps in NODES for p in ps)
    assert len(CASES) > 400


def test_every_node_is_in_the_catalog() -> None:
    scripts = {e.name for e in importlib.metadata.entry_points(group='console_scripts')
               if e.value.startswith('bifr_bench.entry:')}
    module_names = {p.stem for p in Path(importlib.import_module('bifr_bench.nodes')
                                         .__file__).parent.glob('*.py')}
    nodes = {n for n in scripts if n in module_names and n != 'catalog'}
    assert nodes == set(CATALOG)


@pytest.mark.parametrize('name', sorted(CATALOG))
def test_catalog_holds_what_the_node_declares(name: str,
                                              capfd: pytest.CaptureFixture[str]) -> None:
    # With defaults the node starts; what it declared is exactly the catalog's list.
    status, seen = start_in_process(name, ())
    assert status == 0, capfd.readouterr().err
    assert seen['declared'] - ROS_PARAMETERS == {p.name for p in CATALOG[name]}


# A few real processes: the installed executable exits 2 with one line.
PROCESS_CASES = [
    ('mocap', ['-p', 'tracker_offset:=[1.0,2.0]'], 'tracker_offset'),
    ('bench_sim', ['-p', 'time_scale:=1e-300'], 'time_scale'),
    ('load_cell', ['-p', 'rate:=.nan'], 'rate'),
    ('estimator', ['-p', 'setup:='], 'setup'),
    ('model', ['-p', 'max_harmonic:=abc'], 'max_harmonic'),
]


def test_real_processes_exit_2_with_one_line() -> None:
    processes = [(parameter, subprocess.Popen(
        [executable('bifr_bench', name), '--ros-args', *rules], stdout=subprocess.PIPE,
        stderr=subprocess.PIPE, text=True)) for name, rules, parameter in PROCESS_CASES]
    for parameter, process in processes:
        _, err = process.communicate(timeout=60)
        assert process.returncode == 2, err
        assert_one_line_error(err, parameter)


@pytest.mark.parametrize('duration, samples', [(0.255, 255), (0.0125, 13), (0.3, 300)])
def test_bench_sim_ends_after_a_duration_that_is_no_multiple_of_its_batch(
        duration: float, samples: int) -> None:
    # 10 samples per batch at 1 kHz: 0.255 s used to wait forever for a 26th full batch.
    from bifr_bench.nodes.bench_sim import BenchSimNode

    seen: dict[str, Any] = {}

    def make() -> Node:
        seen['node'] = BenchSimNode()
        return seen['node']

    with alone():
        status = run_node(make, ['--ros-args', '-p', f'duration:={duration}', '-p',
                                 'time_scale:=20.0', '-p', 'start_delay:=0.0'])
    assert status == 0
    assert seen['node'].run.samples_done == samples
