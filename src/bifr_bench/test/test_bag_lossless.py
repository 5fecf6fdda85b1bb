"""A 60 s recording at the bench's sensor rates loses nothing."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from bifr_bench.testing import ManagedProcess, executable

BIFR = executable('bifr_bench', 'bifr')
# topic, type, values, rate (Hz), count: 60 s of each at the bench's rates.
STREAMS = [
    ('/load_cell/wrench', 'geometry_msgs/msg/WrenchStamped',
     '{header: {frame_id: load_cell}, wrench: {force: {z: 0.012}}}', 1000, 60000),
    ('/mocap/markers', 'bifr_msgs/msg/MarkerFrame',
     '{markers: [{id: 1}, {id: 2}, {id: 3}, {id: 4}, {id: 5}, {id: 6}]}', 200, 12000),
    ('/stroboscope/frequency', 'bifr_msgs/msg/StroboscopeFrequency',
     '{frequency: 20.0, resolution: 0.1}', 2, 120),
]


@pytest.mark.slow
def test_one_minute_at_one_kilohertz_loses_nothing(tmp_path: Path, log_dir: Path) -> None:
    bag = tmp_path / 'minute'
    with ManagedProcess([BIFR, 'bag', 'record', '-o', str(bag), *(s[0] for s in STREAMS)],
                        log_dir / 'record.log') as recorder:
        recorder.wait_for_output('Recording to', timeout=20)
        publishers = [ManagedProcess([BIFR, 'topic', 'pub', topic, type_name, values,
                                      '--rate', str(rate), '--times', str(count), '-w', '1'],
                                     log_dir / f'pub{index}.log').start()
                      for index, (topic, type_name, values, rate, count) in enumerate(STREAMS)]
        try:
            for publisher, (topic, _, _, _, count) in zip(publishers, STREAMS, strict=True):
                publisher.wait_for_output(f'published {count} on {topic}', timeout=180)
        finally:
            for publisher in publishers:
                publisher.stop()
        assert recorder.stop() == 0, recorder.output()
    info = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    counts = {t['topic_metadata']['name']: t['message_count']
              for t in info['topics_with_message_count']}
    assert counts == {topic: count for topic, _, _, _, count in STREAMS}
    assert 59e9 <= info['duration']['nanoseconds'] < 90e9  # the 1 kHz held on average
