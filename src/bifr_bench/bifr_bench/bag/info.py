"""A bag's summary, in the layout of ``ros2 bag info``."""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import yaml

from bifr_bench.bag.reader import open_bag

# rosbag2's storage identifiers of the storage files' suffixes.
STORAGE_OF_SUFFIX = {'.mcap': 'mcap', '.db3': 'sqlite3'}


@dataclass(frozen=True)
class TopicSummary:
    """One topic of a bag."""

    name: str
    type: str
    count: int
    serialization_format: str


@dataclass(frozen=True)
class BagSummary:
    """What ``bifr bag info`` shows."""

    path: Path
    files: tuple[str, ...]
    size: int
    storage: str
    ros_distro: str
    start: int
    end: int
    message_count: int
    topics: tuple[TopicSummary, ...]

    @property
    def duration(self) -> int:
        """ns from the first to the last message."""
        return max(0, self.end - self.start)


def summarize(path: Path | str) -> BagSummary:
    """Read a bag's summary (its metadata; no message is read).

    Raises:
        BagError: the bag cannot be read.
    """
    path = Path(path)
    with open_bag(path) as reader:
        if path.is_file():
            # A storage file, as `ros2 bag info x.mcap` accepts: its own summary, no
            # metadata.yaml (rosbags reads .mcap and .db3 files alone).
            info = {'relative_file_paths': [path.name],
                    'storage_identifier': STORAGE_OF_SUFFIX.get(path.suffix, path.suffix)}
            size = path.stat().st_size
        else:
            info = yaml.safe_load((path / 'metadata.yaml').read_text())[
                'rosbag2_bagfile_information']
            size = sum(p.stat().st_size for p in path.iterdir() if p.is_file())
        topics = tuple(
            TopicSummary(name, topic.msgtype or '', topic.msgcount,
                         getattr(topic.connections[0].ext, 'serialization_format', 'cdr')
                         if topic.connections else 'cdr')
            for name, topic in sorted(reader.topics.items()))
        files = tuple(Path(p).name for p in info['relative_file_paths'])
        return BagSummary(
            path=path, files=files, size=size,
            storage=str(info['storage_identifier']), ros_distro=str(reader.ros_distro or ''),
            start=reader.start_time if reader.message_count else 0,
            end=max(reader.end_time - 1, reader.start_time) if reader.message_count else 0,
            message_count=reader.message_count, topics=topics)


def _size(size: int) -> str:
    value = float(size)
    for unit in ('B', 'KiB', 'MiB', 'GiB'):
        if value < 1024 or unit == 'GiB':
            return f'{value:.1f} {unit}' if unit != 'B' else f'{size} B'
        value /= 1024
    raise AssertionError


def _stamp(ns: int) -> str:
    sec, nsec = divmod(ns, 10**9)
    return f'{time.strftime("%b %e %Y %H:%M:%S", time.localtime(sec))}.{nsec:09d} ' \
           f'({sec}.{nsec:09d})'


def format_summary(summary: BagSummary) -> str:
    """The text ``bifr bag info`` prints."""
    indent = ' ' * 19
    lines = [
        f'Files:             {", ".join(summary.files)}',
        f'Bag size:          {_size(summary.size)}',
        f'Storage id:        {summary.storage}',
        f'ROS Distro:        {summary.ros_distro}',
        f'Duration:          {summary.duration // 10**9}.{summary.duration % 10**9:09d}s',
        f'Start:             {_stamp(summary.start)}',
        f'End:               {_stamp(summary.end)}',
        f'Messages:          {summary.message_count}',
    ]
    width_name = max((len(t.name) for t in summary.topics), default=0)
    width_type = max((len(t.type) for t in summary.topics), default=0)
    for index, topic in enumerate(summary.topics):
        head = 'Topic information: ' if index == 0 else indent
        lines.append(f'{head}Topic: {topic.name:<{width_name}} | Type: {topic.type:<{width_type}}'
                     f' | Count: {topic.count} | Serialization Format: '
                     f'{topic.serialization_format}')
    if not summary.topics:
        lines.append('Topic information: ')
    return '\n'.join(lines)
