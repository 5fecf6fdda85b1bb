"""The launch-file subset: what it evaluates to, and the clear errors outside it."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from ament_index_python.packages import get_package_share_directory

from bifr_bench.launching.errors import LaunchError
from bifr_bench.launching.parser import load
from bifr_bench.launching.substitutions import Scope, SubstitutionError, evaluate
from bifr_bench.testing import executable

FIXTURES = Path(__file__).resolve().parent / 'launch_files'
PROBE = executable('bifr_bench', 'msg_probe')


def write(directory: Path, name: str, body: str) -> Path:
    path = directory / name
    path.write_text(f'<launch>\n{body}\n</launch>\n')
    return path


def test_fixture_evaluates_to_nodes_with_ros_arguments() -> None:
    plan = load(FIXTURES / 'probes.launch.xml', {'model': 'B'})
    assert [p.name for p in plan.processes] == ['listener', 'ticker', 'talker']
    listener = plan.processes[0]
    assert listener.argv == (
        PROBE, 'receive', 'std_msgs/msg/String', 'chatter', '--count', '1000000',
        '--ros-args', '-r', '__node:=listener', '-r', '__ns:=/bench', '-p', 'robot_model:=B',
        '--params-file', str(FIXTURES / 'params.yaml'), '-r', 'chatter:=talk')
    assert listener.output == 'screen'
    talker = plan.processes[2]
    assert talker.argv[-1] == 'print("hello from B"); import time; time.sleep(600)'
    assert [a.name for a in plan.arguments] == ['topic', 'model', 'with_talker']
    assert plan.arguments[1].choices == ('A', 'B')


def test_if_unless_let_env_include_and_groups(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.setenv('BIFR_TEST_NS', 'rig')
    write(tmp_path, 'inner.launch.xml', """
  <arg name="frequency" default="10.0"/>
  <node pkg="bifr_bench" exec="msg_probe" name="inner" namespace="sensors"
        args="receive std_msgs/msg/String t">
    <param name="frequency" value="$(var frequency)"/>
    <env name="INNER" value="$(var frequency)"/>
  </node>""")
    path = write(tmp_path, 'outer.launch.xml', """
  <arg name="source" default="sim"/>
  <let name="is_sim" value="true"/>
  <executable cmd="echo sim" name="sim_only" if="$(var is_sim)"/>
  <executable cmd="echo csv" name="csv_only" unless="$(var is_sim)"/>
  <group>
    <push-ros-namespace namespace="$(env BIFR_TEST_NS)"/>
    <let name="scoped_away" value="1"/>
    <include file="$(dirname)/inner.launch.xml">
      <arg name="frequency" value="25.5"/>
    </include>
  </group>
  <group scoped="false"><let name="leaks" value="yes"/></group>
  <executable cmd="echo $(var leaks) $(var source) $(find-pkg-share bifr_bench)" name="last"/>
  <node pkg="bifr_bench" exec="msg_probe" name="absolute" namespace="/top">
    <param name="empty" value=""/>
  </node>""")
    plan = load(path, {'source': 'csv'})
    names = [p.name for p in plan.processes]
    assert names == ['sim_only', 'inner', 'last', 'absolute']
    inner = plan.processes[1]
    assert '__ns:=/rig/sensors' in inner.argv and 'frequency:=25.5' in inner.argv
    assert inner.env == (('INNER', '25.5'),)
    assert plan.processes[2].argv == ('echo', 'yes', 'csv',
                                      get_package_share_directory('bifr_bench'))
    # an empty value is an empty string, as in ros2 launch (rcl rejects `-p empty:=`)
    assert plan.processes[3].argv[-4:] == ('-r', '__ns:=/top', '-p', "empty:=''")
    with pytest.raises(LaunchError, match="launch variable 'scoped_away' is not set"):
        write(tmp_path, 'scope.launch.xml', """
  <group><let name="scoped_away" value="1"/></group>
  <executable cmd="echo $(var scoped_away)"/>""")
        load(tmp_path / 'scope.launch.xml')


@pytest.mark.parametrize('body, message', [
    ('<timer period="1"><executable cmd="ls"/></timer>', r':2: unsupported tag <timer> '),
    ('<node pkg="bifr_bench" exec="msg_probe" respawn="true"/>',
     r':2: attribute\(s\) respawn of <node> not supported'),
    ('<node pkg="bifr_bench" exec="msg_probe"><parameter name="a" value="1"/></node>',
     r'unsupported tag <parameter> in <node>'),
    ('<executable cmd="echo $(eval 1 + 1)"/>', r"'\$\(eval \.\.\.\)' is not supported"),
    ('<executable cmd="echo $(command ls)"/>', r"'\$\(command \.\.\.\)' is not supported"),
    ('<include file="other.launch.py"/>', r'does not exist'),
    ('<arg name="model"/>', r"argument 'model' has no default and was not given"),
    ('<arg name="m" default="C"><choice value="A"/><choice value="B"/></arg>',
     r"argument 'm' is 'C'; choose from A, B"),
    ('<executable cmd="ls" if="maybe"/>', r'if="maybe" is not a boolean'),
    ('<node pkg="no_such_package" exec="x"/>', r"package 'no_such_package' not found"),
    ('<node pkg="bifr_bench" exec="no_such_exec"/>', r"has no executable 'no_such_exec'"),
    ('<node pkg="bifr_bench" exec="msg_probe" output="file"/>', r'output="file": choose'),
    ('<node pkg="bifr_bench" exec="msg_probe"><param name="a"><param name="b" value="1"/>'
     '</param></node>', r'nested <param> groups are not supported'),
    ('<executable cmd="echo $(env BIFR_SURELY_UNSET_VARIABLE)"/>',
     r"environment variable 'BIFR_SURELY_UNSET_VARIABLE' is not set"),
])
def test_unsupported_or_wrong_content_is_a_clear_error(tmp_path: Path, body: str,
                                                       message: str) -> None:
    path = write(tmp_path, 'bad.launch.xml', body)
    with pytest.raises(LaunchError, match=message) as caught:
        load(path)
    assert str(path) in str(caught.value)


def test_file_level_errors(tmp_path: Path) -> None:
    python = tmp_path / 'x.launch.py'
    python.write_text('')
    with pytest.raises(LaunchError, match='Python launch files are not supported'):
        load(python)
    broken = tmp_path / 'broken.launch.xml'
    broken.write_text('<launch>\n<node pkg="a"\n</launch>')
    with pytest.raises(LaunchError, match=':3: not well-formed XML'):
        load(broken)
    other_root = tmp_path / 'root.launch.xml'
    other_root.write_text('<launchfile/>')
    with pytest.raises(LaunchError, match='root tag is <launchfile>'):
        load(other_root)
    with pytest.raises(LaunchError, match=r'argument\(s\) modle given but not declared'):
        load(FIXTURES / 'probes.launch.xml', {'modle': 'A'})


def test_substitutions_nest_and_quote() -> None:
    scope = Scope({'pkg': 'bifr_bench', 'name': 'a b'}, Path('/x/y/z.launch.xml'))
    share = get_package_share_directory('bifr_bench')
    assert evaluate('$(find-pkg-share $(var pkg))/launch', scope) == f'{share}/launch'
    assert evaluate("[$(var 'name')]", scope) == '[a b]'
    assert evaluate('$(dirname)/other.xml', scope) == '/x/y/other.xml'
    assert evaluate("$(env BIFR_SURELY_UNSET_VARIABLE 'fallback value')", scope) == \
        'fallback value'
    assert evaluate('$(env HOME)', scope) == os.environ['HOME']
    with pytest.raises(SubstitutionError, match='unterminated'):
        evaluate('$(var pkg', scope)
