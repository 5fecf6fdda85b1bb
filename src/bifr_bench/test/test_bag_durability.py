"""A recording survives SIGTERM as a valid bag, and SIGKILL as a recoverable one."""

from __future__ import annotations

import re
import signal
import subprocess
import time
from pathlib import Path

import pytest
from bifr_msgs.msg import StroboscopeFrequency
from geometry_msgs.msg import WrenchStamped

from bifr_bench.bag import read_messages
from bifr_bench.bag.recover import recover
from bifr_bench.testing import GraphProbe, ManagedProcess, executable, reliable_qos

BIFR = executable('bifr_bench', 'bifr')
TOPICS = ('/load_cell/wrench', '/stroboscope/frequency')


def _publish(probe: GraphProbe, count: int) -> dict[str, list[object]]:
    wrench = probe.node.create_publisher(WrenchStamped, TOPICS[0], reliable_qos())
    strobe = probe.node.create_publisher(StroboscopeFrequency, TOPICS[1], reliable_qos())
    probe.spin_until(lambda: wrench.get_subscription_count() and strobe.get_subscription_count(),
                     timeout=20, what='the recorder subscribing')
    sent: dict[str, list[object]] = {TOPICS[0]: [], TOPICS[1]: []}
    for index in range(count):
        message = WrenchStamped()
        message.header.stamp.sec = index
        message.wrench.force.z = 0.25 * index
        wrench.publish(message)
        sent[TOPICS[0]].append(message)
        if index % 10 == 0:
            reading = StroboscopeFrequency(frequency=20.0 + index, resolution=0.1)
            strobe.publish(reading)
            sent[TOPICS[1]].append(reading)
    assert wrench.wait_for_all_acked() and strobe.wait_for_all_acked()
    return sent


def _by_topic(bag: Path) -> dict[str, list[object]]:
    result: dict[str, list[object]] = {topic: [] for topic in TOPICS}
    for topic, _, message in read_messages(bag):
        result[topic].append(message)
    return result


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_sigterm_ends_the_recording_with_a_complete_bag(storage: str, tmp_path: Path,
                                                         log_dir: Path) -> None:
    bag = tmp_path / 'bag'
    with GraphProbe() as probe:
        with ManagedProcess([BIFR, 'bag', 'record', '-s', storage, '-o', str(bag), *TOPICS],
                            log_dir / 'record.log') as recorder:
            recorder.wait_for_output('Recording to', timeout=20)
            sent = _publish(probe, 400)
            recorder.signal(signal.SIGTERM)
            assert recorder.wait(timeout=20) == 0, recorder.output()
            assert 'Recorded 440 messages on 2 topics' in recorder.output()
    assert (bag / 'metadata.yaml').exists()
    assert _by_topic(bag) == sent


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_sigkill_leaves_every_flushed_message_recoverable(storage: str, tmp_path: Path,
                                                          log_dir: Path) -> None:
    bag = tmp_path / 'bag'
    with GraphProbe() as probe:
        with ManagedProcess([BIFR, 'bag', 'record', '-s', storage, '-o', str(bag),
                             '--flush-interval', '0.2', *TOPICS],
                            log_dir / 'record.log') as recorder:
            recorder.wait_for_output('Recording to', timeout=20)
            sent = _publish(probe, 400)
            # Wait for the flush that puts the last message on disk, then kill.
            deadline = time.monotonic() + 20
            while sum(recover(bag, dry_run=True).counts.values()) < 440:
                assert time.monotonic() < deadline, 'the recorder did not flush within 20 s'
                time.sleep(0.05)
            recorder.signal(signal.SIGKILL)
            assert recorder.wait(timeout=10) == -signal.SIGKILL
    assert not (bag / 'metadata.yaml').exists()
    result = subprocess.run([BIFR, 'bag', 'recover', str(bag)], capture_output=True, text=True,
                            timeout=60)
    assert result.returncode == 0, result.stderr
    assert re.search(r'Recovered 440 messages into .*bag_recovered', result.stdout)
    recovered = tmp_path / 'bag_recovered'
    assert _by_topic(recovered) == sent
    assert not (bag / 'metadata.yaml').exists(), 'recover must leave the broken bag as it is'
    again = subprocess.run([BIFR, 'bag', 'recover', str(recovered)], capture_output=True,
                           text=True, timeout=60)
    assert again.returncode == 1 and 'nothing to recover' in again.stderr
