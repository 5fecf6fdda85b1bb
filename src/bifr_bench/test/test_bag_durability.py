"""A recording survives SIGTERM as a valid bag, and SIGKILL as a recoverable one."""

from __future__ import annotations

import re
import signal
import subprocess
import time
from collections.abc import Iterator
from contextlib import ExitStack, contextmanager
from pathlib import Path

from geometry_msgs.msg import WrenchStamped

from bifr_bench.bag.reader import read_messages
from bifr_bench.bag.recover import recover
from bifr_bench.testing import GraphProbe, ManagedProcess, executable, reliable_qos
from bifr_msgs.msg import StroboscopeFrequency

BIFR = executable('bifr_bench', 'bifr')
TOPICS = ('/load_cell/wrench', '/stroboscope/frequency')


def _publish(probe: GraphProbe, count: int, subscribers: int) -> dict[str, list[object]]:
    wrench = probe.node.create_publisher(WrenchStamped, TOPICS[0], reliable_qos())
    strobe = probe.node.create_publisher(StroboscopeFrequency, TOPICS[1], reliable_qos())
    probe.spin_until(lambda: min(wrench.get_subscription_count(),
                                 strobe.get_subscription_count()) >= subscribers,
                     timeout=20, what='the recorders subscribing')
    sent: dict[str, list[object]] = {TOPICS[0]: [], TOPICS[1]: []}
    for index in range(count):
        message = WrenchStamped()
        message.header.stamp.sec = index
        message.wrench.force.z = 0.25 * index
        wrench.publish(message)
        sent[TOPICS[0]].append(message)
        if index % 20 == 19:
            probe.spin_for(0.02)  # about 1 kHz: a burst would wait for DDS repairs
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


STORAGES = ('mcap', 'sqlite3')


@contextmanager
def _recorders(tmp_path: Path, log_dir: Path, *options: str) -> Iterator[list[ManagedProcess]]:
    """One recorder per storage, of the same topics, started and ready; all stopped after."""
    with ExitStack() as stack:
        recorders = [stack.enter_context(ManagedProcess(
            [BIFR, 'bag', 'record', '-s', storage, '-o', str(tmp_path / storage), *options,
             *TOPICS], log_dir / f'record_{storage}.log')) for storage in STORAGES]
        for recorder in recorders:
            recorder.wait_for_output('Recording to', timeout=20)
        yield recorders


def test_sigterm_ends_the_recording_with_a_complete_bag(tmp_path: Path, log_dir: Path) -> None:
    with GraphProbe() as probe, _recorders(tmp_path, log_dir) as recorders:
        sent = _publish(probe, 400, subscribers=len(recorders))
        for recorder in recorders:
            recorder.signal(signal.SIGTERM)
        for recorder in recorders:
            assert recorder.wait(timeout=20) == 0, recorder.output()
            assert 'Recorded 440 messages on 2 topics' in recorder.output()
    for storage in STORAGES:
        assert (tmp_path / storage / 'metadata.yaml').exists()
        assert _by_topic(tmp_path / storage) == sent


def test_sigterm_ends_the_recording_at_the_signal_while_publishers_go_on(
        tmp_path: Path, log_dir: Path) -> None:
    """The bag ends at the signal, not when the publishers fall quiet, and loses nothing.

    A publisher goes on at about 500 Hz through the signal; every message carries its index
    and the wall time it was published. The recording must hold the run from its first
    message without a hole, end by the signal (give or take a loaded machine's scheduling)
    and the recorder exit cleanly — it used to go on taking data until its 5 s drain limit.
    """
    with GraphProbe() as probe, _recorders(tmp_path, log_dir) as recorders:
        wrench = probe.node.create_publisher(WrenchStamped, TOPICS[0], reliable_qos())
        probe.spin_until(lambda: wrench.get_subscription_count() >= len(recorders),
                         timeout=20, what='the recorders subscribing')
        published = 0

        def publish() -> None:
            nonlocal published
            message = WrenchStamped()
            now = time.time_ns()
            message.header.stamp.sec, message.header.stamp.nanosec = divmod(now, 10**9)
            message.wrench.force.z = float(published)
            wrench.publish(message)
            published += 1

        timer = probe.node.create_timer(0.002, publish)
        probe.spin_until(lambda: published >= 1000, timeout=60, what='1000 messages')
        signalled = time.time_ns()
        for recorder in recorders:
            recorder.signal(signal.SIGTERM)
        probe.spin_until(lambda: all(r.poll() is not None for r in recorders), timeout=30,
                         what='the recorders ending')
        timer.cancel()
        for recorder in recorders:
            assert recorder.wait(timeout=5) == 0, recorder.output()
    for storage in STORAGES:
        messages = _by_topic(tmp_path / storage)[TOPICS[0]]
        indices = [int(m.wrench.force.z) for m in messages]  # type: ignore[attr-defined]
        assert indices == list(range(len(indices))), storage
        last = messages[-1].header.stamp  # type: ignore[attr-defined]
        last_ns = last.sec * 10**9 + last.nanosec
        assert -3.0 < (last_ns - signalled) / 1e9 < 2.0, (storage, last_ns - signalled)


def test_sigkill_leaves_every_flushed_message_recoverable(tmp_path: Path,
                                                          log_dir: Path) -> None:
    with GraphProbe() as probe, _recorders(tmp_path, log_dir, '--flush-interval',
                                           '0.2') as recorders:
        sent = _publish(probe, 400, subscribers=len(recorders))
        # Wait for the flush that puts the last message on disk, then kill.
        deadline = time.monotonic() + 20
        for storage in STORAGES:
            while sum(recover(tmp_path / storage, dry_run=True).counts.values()) < 440:
                assert time.monotonic() < deadline, f'{storage}: no flush within 20 s'
                time.sleep(0.05)
        for recorder in recorders:
            recorder.signal(signal.SIGKILL)
            assert recorder.wait(timeout=10) == -signal.SIGKILL
    for storage in STORAGES:
        bag = tmp_path / storage
        assert not (bag / 'metadata.yaml').exists()
        result = subprocess.run([BIFR, 'bag', 'recover', str(bag)], capture_output=True,
                                text=True, timeout=60)
        assert result.returncode == 0, result.stderr
        assert re.search(rf'Recovered 440 messages into .*{storage}_recovered', result.stdout)
        recovered = tmp_path / f'{storage}_recovered'
        assert _by_topic(recovered) == sent
        assert next(recovered.glob('*.mcap' if storage == 'mcap' else '*.db3'))
        assert not (bag / 'metadata.yaml').exists(), 'recover must leave the broken bag alone'
    again = subprocess.run([BIFR, 'bag', 'recover', str(tmp_path / 'mcap_recovered')],
                           capture_output=True, text=True, timeout=60)
    assert again.returncode == 1 and 'nothing to recover' in again.stderr
