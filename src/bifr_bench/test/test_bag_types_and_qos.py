"""The bag type store (bifr_msgs from the installed .msg files) and the QoS adaptation."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from ament_index_python.packages import get_package_share_directory
from rclpy.duration import Duration
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from bifr_bench.bag.errors import UnknownTypeError
from bifr_bench.bag.qos import bench_qos, playback_qos, subscription_qos, to_bag_qos
from bifr_bench.bag.typestore import bench_typestore, ensure_type

BIFR_MSGS = Path(get_package_share_directory('bifr_msgs')) / 'msg'


def test_every_bifr_message_is_registered_with_the_rosidl_type_hash() -> None:
    store = bench_typestore()
    names = sorted(path.stem for path in BIFR_MSGS.glob('*.msg'))
    assert len(names) >= 8
    for name in names:
        expected = json.loads((BIFR_MSGS / f'{name}.json').read_text())
        assert store.hash_rihs01(f'bifr_msgs/msg/{name}') == \
            expected['type_hashes'][0]['hash_string'], name


def test_types_load_on_demand_and_unknown_ones_are_named() -> None:
    store = bench_typestore()
    ensure_type(store, 'diagnostic_msgs/msg/DiagnosticArray')
    assert 'diagnostic_msgs/msg/DiagnosticStatus' in store.fielddefs
    with pytest.raises(UnknownTypeError, match='no_such_pkg/msg/Thing.msg is installed'):
        ensure_type(store, 'no_such_pkg/msg/Thing')


def test_subscription_qos_matches_every_publisher() -> None:
    best_effort = QoSProfile(depth=5, reliability=ReliabilityPolicy.BEST_EFFORT)
    latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    assert subscription_qos([bench_qos()]).reliability == ReliabilityPolicy.RELIABLE
    assert subscription_qos([bench_qos(), best_effort]).reliability == \
        ReliabilityPolicy.BEST_EFFORT
    assert subscription_qos([latched]).durability == DurabilityPolicy.TRANSIENT_LOCAL
    assert subscription_qos([latched, bench_qos()]).durability == DurabilityPolicy.VOLATILE
    assert subscription_qos([best_effort]).depth == 1000


def test_recorded_qos_plays_back_as_offered() -> None:
    offered = QoSProfile(depth=0, history=HistoryPolicy.UNKNOWN,
                         reliability=ReliabilityPolicy.BEST_EFFORT,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
    offered.deadline = Duration(seconds=2)
    recorded = to_bag_qos(offered)
    assert (recorded.deadline.sec, recorded.deadline.nsec) == (2, 0)
    played = playback_qos([recorded])
    assert played.history == HistoryPolicy.KEEP_LAST and played.depth == 1000
    assert played.reliability == ReliabilityPolicy.BEST_EFFORT
    assert played.durability == DurabilityPolicy.TRANSIENT_LOCAL
    assert played.deadline == Duration(seconds=2)
    mixed = playback_qos([recorded, to_bag_qos(bench_qos())])
    assert mixed.reliability == ReliabilityPolicy.RELIABLE and mixed.depth == 1000
