"""The polled intake (bifr_bench/ros/intake.py) on real DDS: a topic that received, then
falls silent while its publisher lives, is subscribed anew on a participant of its own,
ever more seldom; a topic never heard is left alone; what is published after a revival is
taken. The silence is real (a live publisher that stops publishing): the test drives the
takes and measures the running time between them by the intake's own rule."""

from __future__ import annotations

import time

import pytest
from rclpy.publisher import Publisher
from std_msgs.msg import Int32

from bifr_bench.ros.intake import PolledIntake
from bifr_bench.ros.qos import reliable_qos
from bifr_bench.testing import GraphProbe

TOPIC = 'numbers'
REVIVE_AFTER = 0.5   # s
STEP = 0.1           # s, the longest step between takes that counts as silence (intake.py)


def _silence_until(intake: PolledIntake, revivals: int, timeout: float = 60.0) -> float:
    """Take (nothing arrives) until ``revivals`` revivals; the silence it took, s."""
    silence, last, deadline = 0.0, time.monotonic(), time.monotonic() + timeout
    while intake.revived[TOPIC] < revivals:
        assert not intake.take(TOPIC, 100), 'a silent topic gave a message'
        now = time.monotonic()
        silence += min(now - last, STEP)
        last = now
        assert now < deadline, f'no revival {revivals} within {timeout} s'
        time.sleep(0.01)
    return silence


def _published_and_taken(publisher: Publisher, intake: PolledIntake, value: int) -> None:
    """Publish ``value`` until the intake takes it (its reader may still be matching)."""
    deadline = time.monotonic() + 60.0
    while time.monotonic() < deadline:
        publisher.publish(Int32(data=value))
        for _ in range(20):
            if intake.take(TOPIC, 100):
                return
            time.sleep(0.01)
    pytest.fail(f'{value} was never taken')


def test_a_silent_topic_with_a_publisher_is_subscribed_anew_ever_more_seldom() -> None:
    with GraphProbe('publisher') as probe, GraphProbe('owner') as owner:
        publisher = probe.node.create_publisher(Int32, TOPIC, reliable_qos())
        intake = PolledIntake(owner.node, 'intake')
        intake.subscribe(TOPIC, Int32, reliable_qos(), revive_after=REVIVE_AFTER)
        try:
            # Never heard: however long the silence, no revival (a stream not yet begun).
            for _ in range(int(2 * REVIVE_AFTER / 0.01)):
                assert not intake.take(TOPIC, 100)
                time.sleep(0.01)
            assert intake.revived[TOPIC] == 0
            _published_and_taken(publisher, intake, 1)
            # Silent while the publisher lives: revived after REVIVE_AFTER of takes, then
            # after twice that, each time on a new participant that takes what comes next.
            assert REVIVE_AFTER - 0.05 <= _silence_until(intake, 1) <= REVIVE_AFTER + 2 * STEP
            participant = intake.node
            assert participant.context is not owner.node.context
            second = _silence_until(intake, 2)
            assert 2 * REVIVE_AFTER - 0.05 <= second <= 2 * REVIVE_AFTER + 2 * STEP
            assert intake.node is not participant
            _published_and_taken(publisher, intake, 2)
            # Heard again: the patience is back to REVIVE_AFTER.
            assert REVIVE_AFTER - 0.05 <= _silence_until(intake, 3) <= REVIVE_AFTER + 2 * STEP
        finally:
            intake.destroy()
