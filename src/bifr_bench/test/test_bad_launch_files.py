"""Malformed launch files and bad launch arguments: one line naming the file (and the line),
no traceback, nothing started; a bench node that refuses its parameters ends the launch.

The malformed files run through ``bifr launch --print`` in this process (the real parser;
nothing is started). The last test starts the oscillatory test's graph with a frequency its
nodes refuse: every node of the bench has ``on_exit="shutdown"``, so the launch ends by
itself instead of running on with the others idle.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from test_bad_bag_paths import assert_one_line, bifr

from bifr_bench.testing import ManagedProcess, executable

ROOT = Path(__file__).resolve().parents[3]
LAUNCH_DIR = ROOT / 'src' / 'bifr_bench' / 'launch'

# (why, file content or None for a missing file, what the line must say)
CASES: list[tuple[str, str | None, str]] = [
    ('missing-file', None, 'cannot read'),
    ('empty-file', '', 'not well-formed XML'),
    ('not-xml', 'this is no launch file\n', 'not well-formed XML'),
    ('binary', '\x00\x01\x02\xff', 'not well-formed XML'),
    ('unclosed-tag', '<launch>\n<node pkg="bifr_bench" exec="model"\n</launch>\n', ':3:'),
    ('wrong-root', '<launchfile/>\n', 'root tag is <launchfile>'),
    ('unknown-tag', '<launch>\n<timer period="1"/>\n</launch>\n', ':2:'),
    ('unknown-attribute', '<launch>\n<node pkg="bifr_bench" exec="model" respawn="true"/>\n'
     '</launch>\n', ':2:'),
    ('node-without-exec', '<launch>\n<node pkg="bifr_bench"/>\n</launch>\n', 'exec'),
    ('unknown-on-exit', '<launch>\n<node pkg="bifr_bench" exec="model" on_exit="restart"/>\n'
     '</launch>\n', 'on_exit'),
    ('undefined-variable', '<launch>\n<executable cmd="echo $(var nothing)"/>\n</launch>\n',
     "'nothing'"),
    ('unknown-substitution', '<launch>\n<executable cmd="echo $(eval 1)"/>\n</launch>\n',
     'eval'),
    ('bad-if', '<launch>\n<executable cmd="ls" if="perhaps"/>\n</launch>\n', 'perhaps'),
    ('missing-include', '<launch>\n<include file="nowhere.launch.xml"/>\n</launch>\n',
     'nowhere.launch.xml'),
    ('missing-package', '<launch>\n<node pkg="no_such_package" exec="x"/>\n</launch>\n',
     'no_such_package'),
    ('required-argument', '<launch>\n<arg name="model"/>\n</launch>\n', "'model'"),
]


@pytest.mark.parametrize('why, content, says', CASES, ids=[c[0] for c in CASES])
def test_malformed_launch_file_is_refused_in_one_line(why: str, content: str | None,
                                                      says: str, tmp_path: Path) -> None:
    path = tmp_path / f'{why}.launch.xml'
    if content is not None:
        path.write_bytes(content.encode('latin-1'))
    status, err = bifr('launch', '--print', str(path))
    assert status == 1, err
    assert_one_line(err, str(path), says)


@pytest.mark.parametrize('arguments, says', [
    (['robot_modle:=A'], 'robot_modle'),
    (['robot_model:'], 'name:=value'),
])
def test_bad_launch_argument_is_refused_in_one_line(arguments: list[str], says: str) -> None:
    status, err = bifr('launch', '--print', 'bifr_bench', 'oscillatory_test.launch.xml',
                       *arguments)
    assert status in (1, 2), err
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) in (1, 2) and 'Traceback' not in err and says in err, err


def test_every_bench_node_ends_the_launch_when_it_ends() -> None:
    for path in LAUNCH_DIR.glob('*.launch.xml'):
        for node in re.findall(r'<node [^>]*>', path.read_text()):
            if 'pkg="bifr_bench"' in node:
                assert 'on_exit="shutdown"' in node, f'{path.name}: {node}'


@pytest.mark.slow
def test_a_refused_parameter_ends_the_whole_launch(log_dir: Path) -> None:
    graph = [executable('bifr_bench', 'bifr'), 'launch', 'bifr_bench',
             'oscillatory_test.launch.xml', 'frequency:=0']
    with ManagedProcess(graph, log_dir / 'launch.log') as launch:
        status = launch.wait(timeout=60)
    output = launch.output()
    assert status == 1, output
    assert "[bench_sim-1] error: parameter 'frequency' = 0 is out of range" in output, output
    assert 'a process with on_exit="shutdown" ended; shutting down' in output, output
    assert 'Traceback' not in output, output


@pytest.mark.slow
@pytest.mark.parametrize('delay', [0.0, 0.2, 0.7, 1.4])
def test_ctrl_c_while_the_launch_starts_prints_no_traceback(delay: float,
                                                            log_dir: Path) -> None:
    # In its first second and a half a node is still importing rclpy and numpy, before its
    # main installs the SIGINT handler (bifr_bench.entry).
    import signal
    import time

    graph = [executable('bifr_bench', 'bifr'), 'launch', 'bifr_bench',
             'oscillatory_test.launch.xml']
    with ManagedProcess(graph, log_dir / f'launch_{delay}.log') as launch:
        launch.wait_for_output(r'\[model-1\]: process started', timeout=30)
        time.sleep(delay)  # the moment of the Ctrl-C is the case itself
        launch.signal(signal.SIGINT)
        status = launch.wait(timeout=60)
    output = launch.output()
    assert status == 0, output
    assert 'Traceback' not in output and 'KeyboardInterrupt' not in output, output
