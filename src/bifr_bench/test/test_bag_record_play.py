"""bifr bag record / play / info, and the offline reader: what goes in comes out."""

from __future__ import annotations

import json
import signal
from pathlib import Path

import pytest
import yaml
from ament_index_python.packages import get_package_share_directory
from geometry_msgs.msg import WrenchStamped
from rclpy.serialization import serialize_message
from rosgraph_msgs.msg import Clock

from bifr_bench.bag import BagError
from bifr_bench.bag.qos import to_bag_qos
from bifr_bench.bag.reader import read_messages
from bifr_bench.bag.typestore import bench_typestore
from bifr_bench.bag.writer import BagWriter
from bifr_bench.testing import GraphProbe, ManagedProcess, executable, reliable_qos
from bifr_msgs.msg import Marker, MarkerFrame

BIFR = executable('bifr_bench', 'bifr')
WRENCH, MARKERS = '/load_cell/wrench', '/mocap/markers'


def _wrench(index: int) -> WrenchStamped:
    message = WrenchStamped()
    message.header.stamp.sec, message.header.stamp.nanosec = index // 1000, index % 1000 * 10**6
    message.header.frame_id = 'load_cell'
    message.wrench.force.z = 0.001 * index
    message.wrench.torque.x = -0.5 * index
    return message


def _markers(index: int) -> MarkerFrame:
    frame = MarkerFrame()
    frame.header.frame_id = 'tracker'
    frame.header.stamp.sec = index
    for marker_id in range(1, 7):
        marker = Marker(id=marker_id, visible=marker_id != index % 7)
        marker.position.x, marker.position.z = 0.01 * marker_id, 0.1 * index
        frame.markers.append(marker)
    return frame


def publish(probe: GraphProbe, wrenches: int, frames: int) -> dict[str, list[object]]:
    """Publish distinct messages on two topics once a subscriber (the recorder) matched."""
    sent: dict[str, list[object]] = {WRENCH: [_wrench(i) for i in range(wrenches)],
                                     MARKERS: [_markers(i) for i in range(frames)]}
    publishers = {WRENCH: probe.node.create_publisher(WrenchStamped, WRENCH, reliable_qos()),
                  MARKERS: probe.node.create_publisher(MarkerFrame, MARKERS, reliable_qos())}
    probe.spin_until(lambda: all(p.get_subscription_count() for p in publishers.values()),
                     timeout=20, what='the recorder subscribing')
    for topic, messages in sent.items():
        for index, message in enumerate(messages):
            publishers[topic].publish(message)
            if index % 20 == 19:
                probe.spin_for(0.02)  # about 1 kHz: a burst would wait for DDS repairs
    for publisher in publishers.values():
        assert publisher.wait_for_all_acked()
    return sent


def recorded(bag: Path) -> dict[str, list[object]]:
    result: dict[str, list[object]] = {}
    for topic, _, message in read_messages(bag):
        result.setdefault(topic, []).append(message)
    return result


def record(bag: Path, log: Path, *options: str) -> ManagedProcess:
    return ManagedProcess([BIFR, 'bag', 'record', '-o', str(bag), *options, WRENCH, MARKERS], log)


def test_record_play_record_gives_the_same_messages(tmp_path: Path, log_dir: Path) -> None:
    first, second = tmp_path / 'first', tmp_path / 'second'
    with GraphProbe() as probe:
        with record(first, log_dir / 'record1.log') as recorder:
            recorder.wait_for_output('Recording to', timeout=20)
            sent = publish(probe, wrenches=300, frames=60)
            assert recorder.stop() == 0, recorder.output()
    assert recorded(first) == sent

    with record(second, log_dir / 'record2.log', '-s', 'sqlite3') as recorder:
        recorder.wait_for_output('Recording to', timeout=20)
        with ManagedProcess([BIFR, 'bag', 'play', str(first), '--wait-for-subscribers', '2'],
                            log_dir / 'play.log') as player:
            assert player.wait(timeout=60) == 0, player.output()
            assert 'Published 360 messages' in player.output()
        assert recorder.stop() == 0, recorder.output()
    assert recorded(second) == sent
    # rosbag2's names of the first storage file: BAG_0.db3, BAG_0.mcap
    assert (second / 'second_0.db3').exists() and (first / 'first_0.mcap').exists()


def test_metadata_is_rosbag2_version_9_with_qos_and_type_hashes(tmp_path: Path,
                                                                  log_dir: Path) -> None:
    bag = tmp_path / 'bag'
    with GraphProbe() as probe:
        with record(bag, log_dir / 'record.log', '-s', 'sqlite3') as recorder:
            recorder.wait_for_output('Recording to', timeout=20)
            publish(probe, wrenches=25, frames=5)
            assert recorder.stop() == 0, recorder.output()
    info = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert info['version'] == 9 and info['storage_identifier'] == 'sqlite3'
    assert info['relative_file_paths'] == ['bag_0.db3'] and info['message_count'] == 30
    topics = {t['topic_metadata']['name']: t for t in info['topics_with_message_count']}
    wrench = topics[WRENCH]['topic_metadata']
    assert wrench['type'] == 'geometry_msgs/msg/WrenchStamped'
    assert wrench['type_description_hash'] == _installed_hash('geometry_msgs', 'WrenchStamped')
    assert topics[MARKERS]['topic_metadata']['type_description_hash'] == \
        _installed_hash('bifr_msgs', 'MarkerFrame')
    (qos,) = wrench['offered_qos_profiles']  # one publisher: the probe's reliable, volatile
    assert qos['reliability'] == 'reliable' and qos['durability'] == 'volatile'
    assert qos['deadline'] == {'sec': 9223372036, 'nsec': 854775807}  # infinite, as rosbag2

    with ManagedProcess([BIFR, 'bag', 'info', str(bag)], log_dir / 'info.log') as info_run:
        assert info_run.wait(timeout=30) == 0, info_run.output()
        text = info_run.output()
    assert 'Storage id:        sqlite3' in text and 'Messages:          30' in text
    assert f'Topic: {WRENCH} | Type: geometry_msgs/msg/WrenchStamped | Count: 25' in text
    assert 'Type: bifr_msgs/msg/MarkerFrame       | Count: 5' in text


def _installed_hash(package: str, name: str) -> str:
    """The RIHS01 hash rosidl generated for an installed message (its .json description)."""
    path = Path(get_package_share_directory(package)) / 'msg' / f'{name}.json'
    return json.loads(path.read_text())['type_hashes'][0]['hash_string']


def _write_bag(bag: Path, wrenches: int, frames: int, period_ns: int) -> list[int]:
    """A bag written in-process: messages ``period_ns`` apart, markers among the wrenches."""
    writer = BagWriter(bag, 'mcap', bench_typestore())
    qos = [to_bag_qos(reliable_qos())]
    wrench = writer.add_topic(WRENCH, 'geometry_msgs/msg/WrenchStamped', qos)
    frame = writer.add_topic(MARKERS, 'bifr_msgs/msg/MarkerFrame', qos)
    start, stamps = 1_700_000_000 * 10**9, []
    for index in range(wrenches):
        stamps.append(start + index * period_ns)
        writer.write(wrench, stamps[-1], serialize_message(_wrench(index)))
        if index < frames:
            writer.write(frame, stamps[-1] + 1, serialize_message(_markers(index)))
    writer.close()
    return stamps


def test_play_loops_at_rate_publishes_clock_and_selects_topics(tmp_path: Path,
                                                               log_dir: Path) -> None:
    bag = tmp_path / 'bag'
    stamps = _write_bag(bag, wrenches=50, frames=5, period_ns=10**7)  # 0.49 s of bag time
    with GraphProbe() as probe:
        wrenches = probe.subscribe(WRENCH, WrenchStamped)
        markers = probe.subscribe(MARKERS, MarkerFrame)
        clock = probe.subscribe('/clock', Clock)
        with ManagedProcess([BIFR, 'bag', 'play', str(bag), '--loop', '--rate', '0.5',
                             '--topics', WRENCH, '--clock', '200',
                             '--wait-for-subscribers', '1'], log_dir / 'play.log') as player:
            probe.spin_until(lambda: len(wrenches.messages) >= 150, timeout=60,
                             what='three loops')
            player.signal(signal.SIGINT)
            assert player.wait(timeout=20) == 0, player.output()
    assert markers.messages == []
    assert wrenches.messages[:50] == [_wrench(i) for i in range(50)]
    assert wrenches.messages[50:100] == [_wrench(i) for i in range(50)]
    assert wrenches.messages[100:150] == [_wrench(i) for i in range(50)]
    # At rate 0.5 a loop of 0.49 s takes 0.98 s (0.49 s at rate 1). Only receive times show
    # the pacing; two whole loops make a delivery burst at either end a small part of it.
    loops = wrenches.receive_times[50:150]
    assert 1.6 < loops[-1] - loops[0] < 3.0, loops[-1] - loops[0]
    assert clock.messages, 'no /clock message'
    ticks = [c.clock.sec * 10**9 + c.clock.nanosec for c in clock.messages]
    assert all(stamps[0] <= t <= stamps[-1] for t in ticks)


def test_record_never_overwrites_and_reports_unwritable_paths(tmp_path: Path,
                                                              log_dir: Path) -> None:
    existing = tmp_path / 'existing'
    existing.mkdir()
    (existing / 'keep.txt').write_text('precious')
    with ManagedProcess([BIFR, 'bag', 'record', '-a', '-o', str(existing)],
                        log_dir / 'exists.log') as recorder:
        assert recorder.wait(timeout=30) == 1
        assert 'exists already; bifr never overwrites a bag' in recorder.output()
    assert (existing / 'keep.txt').read_text() == 'precious'
    blocker = tmp_path / 'a_file'
    blocker.write_text('')
    with ManagedProcess([BIFR, 'bag', 'record', '-a', '-o', str(blocker / 'bag')],
                        log_dir / 'unwritable.log') as recorder:
        assert recorder.wait(timeout=30) == 1
        assert f'cannot write {blocker}' in recorder.output(), recorder.output()


def test_reader_errors_are_clear(tmp_path: Path) -> None:
    with pytest.raises(BagError, match='does not exist'):
        list(read_messages(tmp_path / 'nothing'))
    # A killed recording: its storage file without metadata.yaml.
    (tmp_path / 'unfinished').mkdir()
    (tmp_path / 'unfinished' / 'unfinished_0.mcap').write_bytes(b'\x89MCAP0\r\n')
    with pytest.raises(BagError, match='bifr bag recover'):
        list(read_messages(tmp_path / 'unfinished'))
    # A directory that never was a bag gets no such hint.
    (tmp_path / 'photos').mkdir()
    with pytest.raises(BagError, match='is not a bag: it has no metadata.yaml and no .mcap'):
        list(read_messages(tmp_path / 'photos'))
