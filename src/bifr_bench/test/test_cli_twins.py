"""bifr's verbs behave like their ros2 twins: output formats, command-line splitting, flags.

Each expectation below is taken from the upstream code of ROS 2 Jazzy, read for this test:

* rosidl_runtime_py 0.13 ``rosidl_runtime_py/convert.py`` (``message_to_yaml``,
  ``message_to_csv``, ``_convert_value``, ``__abbreviate_array_info``), which
  ``ros2 topic echo`` calls. rosidl_runtime_py has no wheel, so its rules are written out
  here as the literal text they produce for these messages: ``bytes`` become
  ``''.join(chr(c) ...)`` (``level: "\\x03"``); CSV values are ``str(v)`` (``b'\\x03'``), an
  array's elements joined by ``,`` (an empty array leaves an empty column); ``--no-arr``
  puts ``<sequence type: T, length: N>`` / ``<array type: T[N]>``; ``--no-str`` puts
  ``<string length: <N>>``; a cut array ends in ``'...'``.
* ros2cli 0.32 ``ros2topic/verb/echo.py``: a ``--field`` that selects no message prints
  ``print(submsg, end='\\n---\\n')``.
* ros2cli 0.32 ``ros2topic/verb/pub.py``: ``-w`` defaults to ``int(times != 0)``.
* launch 3.4 ``launch/actions/execute_process.py`` ``_parse_cmdline``: literal text is split
  with shlex before substitution; a substitution's value stays one argument.
* launch 3.4 ``LaunchDescription.get_launch_arguments`` via ros2launch's
  ``print_arguments_of_launch_description``: each argument once, included files' too.
"""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pytest
import yaml
from ament_index_python.packages import get_package_share_directory
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import PoseWithCovariance, WrenchStamped
from mcap.reader import make_reader
from rclpy.serialization import serialize_message
from std_msgs.msg import ByteMultiArray, Float64MultiArray, String

from bifr_bench.bag.reader import read_messages
from bifr_bench.bag.typestore import bench_typestore
from bifr_bench.bag.writer import BagWriter
from bifr_bench.cli.formatting import to_csv, to_yaml
from bifr_bench.cli.topic import wait_count
from bifr_bench.launching.parser import load
from bifr_bench.launching.substitutions import Scope, SubstitutionError, split_command
from bifr_bench.testing import ManagedProcess, executable

BIFR = executable('bifr_bench', 'bifr')
LAUNCH = Path(__file__).resolve().parents[1] / 'launch'


def diagnostics() -> DiagnosticArray:
    return DiagnosticArray(status=[DiagnosticStatus(
        level=b'\x03', name='load_cell', message='stale',
        values=[KeyValue(key='rate', value='0')])])


def test_byte_fields_print_as_rosidl_runtime_py_prints_them() -> None:
    assert to_yaml(diagnostics()) == (
        'header:\n'
        '  stamp:\n'
        '    sec: 0\n'
        '    nanosec: 0\n'
        "  frame_id: ''\n"
        'status:\n'
        '- level: "\\x03"\n'          # a `byte` is a string of chr(3), not a list
        '  name: load_cell\n'
        '  message: stale\n'
        "  hardware_id: ''\n"
        '  values:\n'
        '  - key: rate\n'
        "    value: '0'\n")
    assert to_csv(diagnostics()) == "0,0,,b'\\x03',load_cell,stale,,rate,0"
    byte_array = ByteMultiArray(data=[b'\x01', b'A'])
    assert to_yaml(byte_array).endswith('data:\n- "\\x01"\n- A\n')
    assert to_csv(byte_array) == ",0,b'\\x01',b'A'"


def test_csv_keeps_empty_arrays_as_empty_columns() -> None:
    # layout.dim (empty), layout.data_offset, data: three columns whether or not empty
    assert to_csv(Float64MultiArray(data=[1.0, 2.5])) == ',0,1.0,2.5'
    assert to_csv(Float64MultiArray()) == ',0,'
    assert to_csv(Float64MultiArray(data=[1.0, 2.0, 3.0]), truncate_length=2) == \
        ',0,1.0,2.0,...'


def test_no_arr_and_no_str_placeholders_name_the_type() -> None:
    assert 'status: <sequence type: diagnostic_msgs/msg/DiagnosticStatus, length: 1>\n' in \
        to_yaml(diagnostics(), no_arr=True).replace("'", '')
    assert to_csv(diagnostics(), no_arr=True) == \
        '0,0,,<sequence type: diagnostic_msgs/msg/DiagnosticStatus, length: 1>'
    assert to_yaml(PoseWithCovariance(), no_arr=True).endswith(
        "covariance: '<array type: double[36]>'\n")
    assert to_yaml(String(data='abc'), no_str=True) == "data: '<string length: <3>>'\n"
    assert to_csv(String(data='abc'), no_str=True) == '<string length: <3>>'


def test_truncation_and_fixed_arrays() -> None:
    text = to_yaml(Float64MultiArray(data=[1.0, 2.0, 3.0]), truncate_length=2)
    assert text.endswith("data:\n- 1.0\n- 2.0\n- '...'\n")
    assert to_yaml(String(data='abcdef'), truncate_length=3) == 'data: abc...\n'
    # a fixed-size array is a numpy array: its elements print as Python floats
    assert to_yaml(PoseWithCovariance(), truncate_length=2).endswith(
        "covariance:\n- 0.0\n- 0.0\n- '...'\n")


def test_a_selected_field_that_is_no_message_prints_as_python_prints_it() -> None:
    data = Float64MultiArray(data=[1.0, 2.5]).data
    assert to_yaml(data) == "array('d', [1.0, 2.5])\n"
    assert to_csv(data) == "array('d', [1.0, 2.5])"
    assert to_yaml(-2.25) == '-2.25\n'
    assert to_yaml('lc') == 'lc\n'


@pytest.mark.parametrize('times, wait, expected', [
    (1, None, 1), (3, None, 1), (0, None, 0), (1, 0, 0), (0, 2, 2)])
def test_topic_pub_waits_for_a_subscriber_when_it_counts(times: int, wait: int | None,
                                                         expected: int) -> None:
    assert wait_count(times, wait) == expected


def test_command_lines_are_split_before_substitution() -> None:
    scope = Scope({'bag': 'runs/my bag', 'empty': '', 'd': '/opt/x'}, Path('/x/a.launch.xml'))
    assert split_command('bifr bag record -a -o $(var bag)', scope) == \
        ['bifr', 'bag', 'record', '-a', '-o', 'runs/my bag']
    assert split_command("$(var d)/bin/run 'two words' --out=$(var bag)/o x", scope) == \
        ['/opt/x/bin/run', 'two words', '--out=runs/my bag/o', 'x']
    assert split_command('$(var d) $(var bag)', scope) == ['/opt/x', 'runs/my bag']
    assert split_command('echo $(var empty) end', scope) == ['echo', '', 'end']
    with pytest.raises(SubstitutionError, match='quote cannot span a substitution'):
        split_command("python3 -c 'print(\"$(var bag)\")'", scope)


def test_show_args_lists_required_arguments_and_each_once() -> None:
    for name in ('bench.launch.xml', 'replay.launch.xml'):
        plan = load(LAUNCH / name, listing=True)
        names = [a.name for a in plan.arguments]
        assert names and len(names) == len(set(names)), names
        assert plan.processes == []
    replay = {a.name: a for a in load(LAUNCH / 'replay.launch.xml', listing=True).arguments}
    assert replay['bag'].default is None  # required
    shown = subprocess.run([BIFR, 'launch', str(LAUNCH / 'replay.launch.xml'), '--show-args'],
                           capture_output=True, text=True, timeout=60)
    assert shown.returncode == 0, shown.stderr
    assert "'bag':" in shown.stdout and '(required)' in shown.stdout


@pytest.mark.parametrize('argv, flag', [
    (['topic', 'pub', '/x', 'std_msgs/msg/String', '-r', 'nan'], '-r/--rate'),
    (['echo', '/x', '--timeout', 'nan'], '--timeout'),
    (['bag', 'play', 'b', '--wait-timeout', 'nan'], '--wait-timeout'),
    (['bag', 'play', 'b', '-r', 'inf'], '-r/--rate'),
])
def test_non_finite_numbers_are_refused_in_one_line(argv: list[str], flag: str) -> None:
    result = subprocess.run([BIFR, *argv], capture_output=True, text=True, timeout=60)
    assert result.returncode == 2 and result.stdout == ''
    assert result.stderr.count('\n') == 1, result.stderr
    assert f'argument {flag}:' in result.stderr and 'is not a finite number' in result.stderr


SAMPLE = Path(__file__).resolve().parents[3] / 'bags' / 'fixed_A'


def test_bag_info_takes_a_storage_file_as_ros2_bag_info_does() -> None:
    (storage,) = SAMPLE.glob('*.mcap')
    of_dir = subprocess.run([BIFR, 'bag', 'info', str(SAMPLE)], capture_output=True,
                            text=True, timeout=60)
    of_file = subprocess.run([BIFR, 'bag', 'info', str(storage)], capture_output=True,
                             text=True, timeout=60)
    assert of_dir.returncode == 0 and of_file.returncode == 0, of_file.stderr
    # the same topics, counts and times; the file alone has no metadata.yaml beside it
    keep = ('Files:', 'Storage id:', 'Duration:', 'Start:', 'End:', 'Messages:', 'Topic')
    assert [line for line in of_file.stdout.splitlines() if line.lstrip().startswith(keep)] == \
        [line for line in of_dir.stdout.splitlines() if line.lstrip().startswith(keep)]
    wrong = subprocess.run([BIFR, 'bag', 'info', str(SAMPLE / 'metadata.yaml')],
                           capture_output=True, text=True, timeout=60)
    assert wrong.returncode == 1 and 'is no bag' in wrong.stderr
    assert 'Traceback' not in wrong.stderr


def test_bifr_is_on_path_after_sourcing_env_sh(tmp_path: Path) -> None:
    root = Path(__file__).resolve().parents[3]
    shell = subprocess.run(
        ['bash', '-c', f'source {root}/tools/env.sh && cd {tmp_path} && command -v bifr && '
                       'bifr bag info --help'],
        capture_output=True, text=True, timeout=120, env={'PATH': '/usr/bin:/bin',
                                                         'HOME': str(tmp_path)})
    assert shell.returncode == 0, shell.stderr
    assert shell.stdout.splitlines()[0] == str(root / 'tools' / 'bin' / 'bifr')
    assert 'usage: bifr bag info' in shell.stdout


def test_bag_play_remaps_topics(log_dir: Path) -> None:
    """`bag play --remap OLD:=NEW` (rosbag2's -m) publishes a bag topic under another name."""
    probe = executable('bifr_bench', 'msg_probe')
    with ManagedProcess([probe, 'receive', 'bifr_msgs/msg/StroboscopeFrequency', '/twin/freq',
                         '--count', '2'], log_dir / 'probe.log') as receiver:
        receiver.wait_for_output('subscribed to', timeout=30)
        with ManagedProcess([BIFR, 'bag', 'play', str(SAMPLE), '-r', '4',
                             '--topics', '/stroboscope/frequency',
                             '-m', '/stroboscope/frequency:=/twin/freq',
                             '--wait-for-subscribers', '1'], log_dir / 'play.log') as player:
            assert receiver.wait(timeout=60) == 0
            assert player.stop() == 0
    received = [line for line in receiver.output().splitlines() if line.startswith('{')]
    assert len(received) == 2 and '"frequency"' in received[0], receiver.output()


@pytest.mark.parametrize('storage, suffix', [('mcap', '.mcap'), ('sqlite3', '.db3')])
def test_storage_files_are_named_and_described_as_rosbag2_writes_them(
        tmp_path: Path, storage: str, suffix: str) -> None:
    """rosbag2 (Jazzy) names the first storage file ``BAG_0.mcap`` and rosbag2_storage_mcap
    puts ``topic_type_hash`` (RIHS01) in each channel's metadata; read back with Foxglove's
    own mcap reader."""
    bag = tmp_path / 'run'
    writer = BagWriter(bag, storage, bench_typestore())
    wrench = writer.add_topic('/load_cell/wrench', 'geometry_msgs/msg/WrenchStamped', [])
    writer.write(wrench, 1_000, serialize_message(WrenchStamped()))
    writer.close()
    assert sorted(p.name for p in bag.iterdir()) == ['metadata.yaml', f'run_0{suffix}']
    info = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert info['relative_file_paths'] == [f'run_0{suffix}']
    assert [m.message for m in read_messages(bag)] == [WrenchStamped()]
    if storage != 'mcap':
        return
    with open(bag / 'run_0.mcap', 'rb') as stream:
        channels = make_reader(stream).get_summary().channels
    (channel,) = channels.values()
    expected = json.loads((Path(get_package_share_directory('geometry_msgs')) / 'msg' /
                           'WrenchStamped.json').read_text())['type_hashes'][0]['hash_string']
    assert channel.metadata['topic_type_hash'] == expected
    assert 'offered_qos_profiles' in channel.metadata


@pytest.mark.parametrize('name', ['fixed_test.launch.xml', 'oscillatory_test.launch.xml'])
def test_view_true_starts_the_live_view_with_a_test(name: str) -> None:
    without = [p.name for p in load(LAUNCH / name).processes]
    plan = load(LAUNCH / name, {'view': 'true', 'view_port': '9000'})
    (view,) = [p for p in plan.processes if p.name == 'view']
    assert 'view' not in without and view.argv[-3:] == ('view', '--port', '9000')
    assert Path(view.argv[0]).name == 'bifr'
