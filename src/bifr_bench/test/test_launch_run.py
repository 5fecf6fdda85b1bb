"""bifr launch runs a launch file: processes, prefixed output, reported exits, clean shutdown."""

from __future__ import annotations

import re
import signal
from pathlib import Path

import psutil
import pytest
from std_msgs.msg import String

from bifr_bench.bag.reader import read_messages
from bifr_bench.launching.errors import LaunchError
from bifr_bench.launching.executables import find_launch_file
from bifr_bench.testing import GraphProbe, ManagedProcess, executable

BIFR = executable('bifr_bench', 'bifr')
FIXTURES = Path(__file__).resolve().parent / 'launch_files'


def children(process: ManagedProcess, count: int, timeout: float = 20) -> list[psutil.Process]:
    """The launcher's child processes, once there are ``count`` of them."""
    process.wait_for_output(r'(process started with pid \[\d+\][\s\S]*){%d}' % count, timeout)
    found = psutil.Process(process.pid).children(recursive=True)
    assert len(found) >= count, found
    return found


def assert_all_gone(processes: list[psutil.Process]) -> None:
    alive = [p for p in processes if p.is_running() and p.status() != psutil.STATUS_ZOMBIE]
    for process in alive:  # not to leave them on the domain the next test reserves
        process.kill()
    assert not alive, f'left behind: {alive}'


def test_launch_prefixes_output_and_ctrl_c_leaves_no_process(log_dir: Path) -> None:
    with ManagedProcess([BIFR, 'launch', str(FIXTURES / 'probes.launch.xml'), 'model:=B'],
                        log_dir / 'launch.log') as launch:
        started = children(launch, 3)
        launch.wait_for_output(r'^\[ticker-1\] ticker up$', timeout=20)
        launch.wait_for_output(r'^\[talker-1\] hello from B$', timeout=20)
        launch.wait_for_output(r'^\[listener-1\] subscribed to chatter$', timeout=20)
        with GraphProbe() as probe:  # the ROS arguments took effect: name, namespace, remap
            probe.spin_until(lambda: ('listener', '/bench') in
                             probe.node.get_node_names_and_namespaces(), timeout=20,
                             what='node /bench/listener')
            probe.spin_until(lambda: probe.node.get_subscriptions_info_by_topic('/bench/talk'),
                             timeout=20, what='a subscription of /bench/talk')
        pids = {int(p) for p in re.findall(r'process started with pid \[(\d+)\]', launch.output())}
        assert pids == {p.pid for p in started if p.ppid() == launch.pid}
        launch.signal(signal.SIGINT)
        assert launch.wait(timeout=30) == 0, launch.output()
    output = launch.output()
    assert 'user interrupted with ctrl-c (SIGINT)' in output
    for name in ('listener-1', 'ticker-1', 'talker-1'):
        assert re.search(rf'\[{name}\]: process has (died|finished cleanly)', output), output
    assert_all_gone(started)


def test_dead_node_is_reported_and_sigint_escalates(log_dir: Path) -> None:
    with ManagedProcess([BIFR, 'launch', str(FIXTURES / 'dying.launch.xml'),
                         '--sigterm-timeout', '1'], log_dir / 'launch.log') as launch:
        launch.wait_for_output(r'\[ERROR\] \[crasher-1\]: process has died \[pid \d+, '
                               r"exit code 3, cmd 'python3 -u -c", timeout=20)
        launch.wait_for_output(r'^\[crasher-1\] failing$', timeout=30)
        launch.wait_for_output(r"\[ERROR\] \[broken-1\]: process has died \[pid \d+, exit code 1, "
                               r"cmd '.*/msg_probe receive no_such_pkg/msg/Nothing", timeout=20)
        launch.wait_for_output(r'^\[stubborn-1\] ignoring SIGINT$', timeout=20)
        launch.wait_for_output(r'^\[survivor-1\] subscribed to /unused$', timeout=20)
        started = psutil.Process(launch.pid).children(recursive=True)
        launch.signal(signal.SIGTERM)
        assert launch.wait(timeout=30) == 1, launch.output()  # a process died on its own
    output = launch.output()
    assert 'received SIGTERM; shutting down' in output
    assert re.search(r"\[stubborn-1\]: process\[stubborn-1\] failed to terminate '1' seconds "
                     r"after receiving 'SIGINT', escalating to 'SIGTERM'", output), output
    assert re.search(r'\[stubborn-1\]: process has died \[pid \d+, exit code -15 \(SIGTERM\)',
                     output), output
    assert_all_gone(started)


def test_on_exit_shutdown_and_output_to_the_log(log_dir: Path, tmp_path: Path,
                                                monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv('ROS_LOG_DIR', str(tmp_path))
    with ManagedProcess([BIFR, 'launch', str(FIXTURES / 'shutdown.launch.xml')],
                        log_dir / 'launch.log') as launch:
        assert launch.wait(timeout=30) == 0, launch.output()
    output = launch.output()
    assert '[short-1] done' in output and '[quiet-1] to the log only' not in output
    assert 'a process with on_exit="shutdown" ended; shutting down' in output
    (log,) = tmp_path.glob('bifr_launch_*/launch.log')
    assert '[quiet-1] to the log only' in log.read_text()


def test_package_and_file_name_resolve_in_the_share_directory() -> None:
    assert find_launch_file('bifr_bench', 'package.xml').name == 'package.xml'
    with pytest.raises(LaunchError, match="no launch file 'nothing.launch.xml'"):
        find_launch_file('bifr_bench', 'nothing.launch.xml')
    with pytest.raises(LaunchError, match="package 'no_such_package' not found"):
        find_launch_file('no_such_package', 'x.launch.xml')


def test_a_launch_file_records_a_bag_that_ctrl_c_completes(log_dir: Path, tmp_path: Path) -> None:
    bag = tmp_path / 'chatter'
    with ManagedProcess([BIFR, 'launch', str(FIXTURES / 'record.launch.xml'), 'record:=true',
                         f'bag:={bag}'], log_dir / 'launch.log') as launch:
        launch.wait_for_output(r"\[recorder-1\] .*Subscribed to topic '/chatter'", timeout=30)
        with GraphProbe() as probe:  # a few messages reach the bag
            chatter = probe.subscribe('/chatter', String)
            probe.spin_until(lambda: len(chatter.messages) >= 5, timeout=20, what='5 messages')
        launch.signal(signal.SIGINT)
        assert launch.wait(timeout=30) == 0, launch.output()
    assert re.search(r'\[recorder-1\] Recorded \d+ messages on 1 topics', launch.output())
    messages = [m for _, _, m in read_messages(bag)]
    assert len(messages) >= 5 and all(m.data == 'hi' for m in messages)
