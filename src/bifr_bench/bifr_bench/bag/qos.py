"""QoS profiles between rclpy and bags: conversion, and the profile to use, like rosbag2.

A bag records the QoS profiles the publishers of a topic offered (rosbag2's
``offered_qos_profiles``). DDS discovery does not carry a publisher's history or depth, so
those are recorded as ``unknown`` / 0, as rosbag2 does.
"""

from __future__ import annotations

from collections.abc import Sequence

from rclpy.duration import Duration
from rclpy.qos import (
    DurabilityPolicy,
    HistoryPolicy,
    LivelinessPolicy,
    QoSProfile,
    ReliabilityPolicy,
)
from rosbags.interfaces import (
    Qos,
    QosDurability,
    QosHistory,
    QosLiveliness,
    QosReliability,
    QosTime,
)

# Deep enough that a subscriber of a 1 kHz topic rides out a second of stall without loss.
DEFAULT_DEPTH = 1000

_INFINITE_NS = 2**63 - 1


def to_bag_qos(profile: QoSProfile) -> Qos:
    """Convert an rclpy profile (e.g. a publisher's, from the graph) to a rosbags ``Qos``."""
    return Qos(
        history=QosHistory(int(profile.history)),
        depth=profile.depth,
        reliability=QosReliability(int(profile.reliability)),
        durability=QosDurability(int(profile.durability)),
        deadline=_to_time(profile.deadline),
        lifespan=_to_time(profile.lifespan),
        liveliness=QosLiveliness(int(profile.liveliness)),
        liveliness_lease_duration=_to_time(profile.liveliness_lease_duration),
        avoid_ros_namespace_conventions=profile.avoid_ros_namespace_conventions,
    )


def _to_time(duration: Duration) -> QosTime:
    sec, nsec = divmod(duration.nanoseconds, 10**9)
    return QosTime(sec, nsec)


def _to_duration(time: QosTime) -> Duration:
    return Duration(nanoseconds=min(time.sec * 10**9 + time.nsec, _INFINITE_NS))


def bench_qos() -> QoSProfile:
    """The QoS of the bench's streams: reliable, volatile, keep last ``DEFAULT_DEPTH``."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=DEFAULT_DEPTH,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)


def subscription_qos(offered: Sequence[QoSProfile], depth: int = DEFAULT_DEPTH
                     ) -> QoSProfile:
    """The profile that matches every publisher and loses the least (rosbag2's adaptation).

    Reliable when every publisher is reliable, else best effort; transient local when every
    publisher is, else volatile; keep last, ``depth`` deep.
    """
    reliable = bool(offered) and all(p.reliability == ReliabilityPolicy.RELIABLE
                                     for p in offered)
    latched = bool(offered) and all(p.durability == DurabilityPolicy.TRANSIENT_LOCAL
                                    for p in offered)
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST, depth=depth,
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)


def playback_qos(recorded: Sequence[Qos]) -> QoSProfile:
    """The profile to republish a recorded topic with.

    The recorded profile when every publisher offered the same one (as rosbag2 play does),
    else a reliable, volatile one. Unknown history or a zero depth become keep last,
    ``DEFAULT_DEPTH``.
    """
    if not recorded or any(q != recorded[0] for q in recorded):
        return bench_qos()
    qos = recorded[0]
    known_history = qos.history in (QosHistory.KEEP_LAST, QosHistory.KEEP_ALL)
    profile = QoSProfile(
        history=HistoryPolicy(qos.history.value) if known_history else HistoryPolicy.KEEP_LAST,
        depth=qos.depth if known_history and qos.depth > 0 else DEFAULT_DEPTH,
        reliability=_known(ReliabilityPolicy, qos.reliability.value, ReliabilityPolicy.RELIABLE),
        durability=_known(DurabilityPolicy, qos.durability.value, DurabilityPolicy.VOLATILE),
        liveliness=_known(LivelinessPolicy, qos.liveliness.value,
                          LivelinessPolicy.SYSTEM_DEFAULT),
        avoid_ros_namespace_conventions=qos.avoid_ros_namespace_conventions)
    profile.deadline = _to_duration(qos.deadline)
    profile.lifespan = _to_duration(qos.lifespan)
    profile.liveliness_lease_duration = _to_duration(qos.liveliness_lease_duration)
    return profile


def _known(policy: type, value: int, fallback: object) -> object:
    """``policy(value)`` unless the value is unknown / best available to rclpy."""
    try:
        member = policy(value)
    except ValueError:
        return fallback
    return fallback if member.name in ('UNKNOWN', 'BEST_AVAILABLE') else member
