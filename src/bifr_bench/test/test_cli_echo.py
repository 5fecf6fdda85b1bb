"""bifr echo and bifr topic: live values, CSV, field selection, clear errors."""

from __future__ import annotations

import re
import subprocess
import time
from pathlib import Path

import yaml

from bifr_bench.testing import ManagedProcess, executable

BIFR = executable('bifr_bench', 'bifr')
WRENCH = ('/load_cell/wrench', 'geometry_msgs/msg/WrenchStamped',
          '{header: {frame_id: lc}, wrench: {force: {x: 1.5, z: -2.25}, torque: {y: 0.125}}}')
FRAME = ('/mocap/markers', 'bifr_msgs/msg/MarkerFrame',
         '{markers: [{id: 1, position: {x: 0.5}, visible: true}, {id: 2, visible: false}]}')


def bifr(*args: str, timeout: float = 60) -> subprocess.CompletedProcess[str]:
    return subprocess.run([BIFR, *args], capture_output=True, text=True, timeout=timeout)


def publisher(topic: tuple[str, str, str], log: Path, rate: str = '20') -> ManagedProcess:
    return ManagedProcess([BIFR, 'topic', 'pub', *topic, '--rate', rate], log)


def test_echo_once_csv_and_fields_on_live_topics(log_dir: Path) -> None:
    with publisher(WRENCH, log_dir / 'wrench.log'), publisher(FRAME, log_dir / 'frame.log'):
        once = bifr('echo', WRENCH[0], '--once')
        assert once.returncode == 0, once.stderr
        text, separator = once.stdout.rsplit('---', 1)
        assert separator == '\n'
        assert yaml.safe_load(text) == {
            'header': {'stamp': {'sec': 0, 'nanosec': 0}, 'frame_id': 'lc'},
            'wrench': {'force': {'x': 1.5, 'y': 0.0, 'z': -2.25},
                       'torque': {'x': 0.0, 'y': 0.125, 'z': 0.0}}}
        assert text.startswith('header:\n  stamp:\n    sec: 0\n')  # field order, block style

        csv = bifr('echo', WRENCH[0], WRENCH[1], '--once', '--csv')
        assert csv.returncode == 0, csv.stderr
        assert csv.stdout == '0,0,lc,1.5,0.0,-2.25,0.0,0.125,0.0\n'

        field = bifr('echo', WRENCH[0], '--once', '--field', 'wrench.force.z')
        assert field.stdout == '-2.25\n---\n', field.stderr

        # an array field prints as Python prints it, as ros2topic's echo.py does
        # (`print(submsg, end='\n---\n')` for a value that is no message)
        markers = bifr('echo', FRAME[0], '--once', '--field', 'markers')
        assert markers.returncode == 0, markers.stderr
        assert markers.stdout.startswith('[bifr_msgs.msg.Marker(id=1, '), markers.stdout
        assert markers.stdout.endswith('visible=False)]\n---\n'), markers.stdout

        wrong = bifr('echo', WRENCH[0], '--once', '--field', 'wrench.forces.x')
        assert wrong.returncode == 1 and wrong.stdout == ''
        assert "invalid field 'wrench.forces.x': wrench has no field 'forces' " \
               '(fields: force, torque)' in wrong.stderr
        scalar = bifr('echo', WRENCH[0], '--once', '--field', 'header.frame_id.x')
        assert scalar.returncode == 1 and 'not a message' in scalar.stderr


def test_unknown_topic_and_type_are_clear_errors() -> None:
    missing = bifr('echo', '/no_such_topic', '--spin-time', '1')
    assert missing.returncode == 1
    assert 'could not determine the type of /no_such_topic: no publisher of /no_such_topic ' \
        'appeared within 1 s' in missing.stderr
    bad_type = bifr('echo', '/x', 'geometry_msgs/msg/NoSuchType')
    assert bad_type.returncode == 1 and 'is not installed' in bad_type.stderr




def test_pub_once_reaches_a_running_subscriber_and_echo_timeout_ends_it(
        log_dir: Path) -> None:
    """`topic pub -1` waits for one subscription (ros2's -w default with -1/-t), so each of
    three messages reaches a subscriber that is already running; `echo --timeout` then ends
    the echo with exit 0, as in ros2."""
    probe = executable('bifr_bench', 'msg_probe')
    topic, kind = '/twin/once', 'std_msgs/msg/String'
    with ManagedProcess([probe, 'receive', kind, topic, '--count', '3'],
                        log_dir / 'probe.log') as receiver:
        receiver.wait_for_output('subscribed to', timeout=30)
        for n in range(3):
            sent = bifr('topic', 'pub', '-1', topic, kind, f'{{data: m{n}}}')
            assert sent.returncode == 0 and f'published 1 on {topic}' in sent.stdout, sent
        assert receiver.wait(timeout=30) == 0
        assert [line for line in receiver.output().splitlines() if line.startswith('{')] == \
            [f'{{"data": "m{n}"}}' for n in range(3)]
    # It waits its 2 s (never less), then ends by itself: within bifr()'s 60 s, not by its
    # kill (no upper bound by the clock: the process's start-up on a loaded machine).
    start = time.monotonic()
    quiet = bifr('echo', topic, kind, '--timeout', '2')
    assert quiet.returncode == 0 and quiet.stdout == '', quiet
    assert time.monotonic() - start > 1.9


def _until(command: tuple[str, ...], expected: str, timeout: float = 30) -> str:
    """Run a listing command again until its output holds ``expected`` (discovery)."""
    deadline = time.monotonic() + timeout
    while True:
        result = bifr(*command)
        if expected in result.stdout:
            assert result.returncode == 0, result.stderr
            return result.stdout
        assert time.monotonic() < deadline, f'{expected!r} not seen: {result}'



def test_topic_list_info_and_hz(log_dir: Path) -> None:
    with publisher(WRENCH, log_dir / 'wrench.log', rate='50'):
        listing = _until(('topic', 'list', '-t'), WRENCH[0])
        assert f'{WRENCH[0]} [{WRENCH[1]}]' in listing.splitlines()
        info = _until(('topic', 'info', WRENCH[0]), 'Publisher count: 1')
        assert info.splitlines()[:2] == [f'Type: {WRENCH[1]}', 'Publisher count: 1']
        # -v: ros2topic/verb/info.py's blank lines and rclpy's TopicEndpointInfo text
        verbose = _until(('topic', 'info', '-v', WRENCH[0]), 'Publisher count: 1')
        assert verbose.startswith(f'Type: {WRENCH[1]}\n\nPublisher count: 1\n\n'
                                  'Node name: bifr_topic_pub\n'), verbose
        assert 'Endpoint type: PUBLISHER' in verbose and 'Reliability: RELIABLE' in verbose
        counted = _until(('topic', 'list', '-c'), '\n')
        assert int(counted) >= 1
        listed = _until(('topic', 'list', '-v'), WRENCH[0])
        assert f' * {WRENCH[0]} [{WRENCH[1]}] 1 publisher' in listed.splitlines()
        with ManagedProcess([BIFR, 'topic', 'hz', WRENCH[0]], log_dir / 'hz.log') as hz:
            rates = []
            while len(rates) < 3:
                hz.wait_for_output(r'(average rate: [\d.]+\n.*\n){%d}' % (len(rates) + 1),
                                   timeout=30)
                rates = [float(r) for r in re.findall(r'average rate: ([\d.]+)', hz.output())]
            assert 40 < rates[-1] < 60, hz.output()
            assert re.search(r'min: [\d.]+s max: [\d.]+s std dev: [\d.]+s window: \d+',
                             hz.output())
            assert hz.stop() == 0
