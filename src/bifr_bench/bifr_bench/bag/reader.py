"""Reading bags offline: raw records, or messages deserialized into rclpy classes.

``read_messages`` is the offline path of the analysis code: it yields the same rclpy message
objects a node's subscription receives, so one conversion function serves live and offline.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any, NamedTuple

from rclpy.serialization import deserialize_message
from rosbags.rosbag2 import Reader, ReaderError

from bifr_bench.bag.errors import BagError
from bifr_bench.ros.messages import MessageTypeError, get_message_class


class BagMessage(NamedTuple):
    """One message of a bag.

    Attributes:
        topic: the topic it was recorded on.
        timestamp: its receive time in the recording, ns since the epoch.
        message: the message, an instance of the rclpy class of its type.
    """

    topic: str
    timestamp: int
    message: Any


@contextmanager
def open_bag(path: Path | str) -> Iterator[Reader]:
    """Open a rosbag2 bag (mcap or sqlite3) with rosbags' reader.

    Raises:
        BagError: no bag there, or an unreadable one (with a hint to recover it).
    """
    path = Path(path)
    if not path.exists():
        raise BagError(f'{path} does not exist')
    if path.is_dir() and not (path / 'metadata.yaml').exists():
        raise BagError(f'{path} has no metadata.yaml: the recording did not finish; '
                       f'`bifr bag recover {path}` rebuilds a complete bag from it')
    if path.is_file() and path.suffix not in ('.mcap', '.db3'):
        raise BagError(f'{path} is no bag: give a bag directory or its .mcap or .db3 file')
    try:
        reader = Reader(path)
        reader.open()
    except ReaderError as error:
        raise BagError(f'cannot read {path}: {error}') from error
    try:
        yield reader
    finally:
        reader.close()


def read_messages(bag_path: Path | str, topics: Iterable[str] | None = None,
                  skip_missing: bool = False) -> Iterator[BagMessage]:
    """Yield a bag's messages in timestamp order, deserialized into rclpy message classes.

    Args:
        bag_path: the bag directory.
        topics: only these topics; None: every topic.
        skip_missing: topics of ``topics`` that the bag lacks are skipped, not an error.

    Raises:
        BagError: the bag cannot be read, a topic is not in it, or a type is not installed.
    """
    wanted = None if topics is None else set(topics)
    with open_bag(bag_path) as reader:
        in_bag = {c.topic for c in reader.connections}
        if wanted is not None and skip_missing:
            wanted &= in_bag
        if wanted is not None and not wanted <= in_bag:
            raise BagError(f'{bag_path} has no topic {", ".join(sorted(wanted - in_bag))} '
                           f'(it has: {", ".join(sorted(in_bag))})')
        connections = [c for c in reader.connections if wanted is None or c.topic in wanted]
        if not connections:
            return  # (rosbags reads every topic when given none)
        classes: dict[str, type] = {}
        for connection in connections:
            try:
                classes[connection.msgtype] = get_message_class(connection.msgtype)
            except MessageTypeError as error:
                raise BagError(f'cannot read {connection.topic}: {error}') from error
        for connection, timestamp, data in reader.messages(connections=connections):
            yield BagMessage(connection.topic, timestamp,
                             deserialize_message(data, classes[connection.msgtype]))
