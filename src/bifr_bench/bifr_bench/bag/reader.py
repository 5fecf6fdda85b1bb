"""Reading bags offline: raw records, or messages deserialized into rclpy classes.

``read_messages`` is the offline path of the analysis code: it yields the same rclpy message
objects a node's subscription receives, so one conversion function serves live and offline.
"""

from __future__ import annotations

import struct
from collections import Counter
from collections.abc import Callable, Iterable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any, NamedTuple

from rclpy._rclpy_pybind11 import RMWError
from rclpy.serialization import deserialize_message
from rosbags.interfaces import Connection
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


# What a damaged storage file raises in rosbags' reader or in a deserializer.
DAMAGE = (ReaderError, OverflowError, struct.error, EOFError, IndexError, KeyError, ValueError,
          RMWError)


def _hint(path: Path) -> str:
    if path.is_dir() and any(path.glob('*.mcap')):
        return (f' (the storage file is truncated or damaged; `bifr bag recover {path}` '
                f'saves what is intact)')
    return ''


def checked_messages(path: Path | str, reader: Reader, connections: Sequence[Connection],
                     decode: Callable[[Connection, bytes], Any] | None = None
                     ) -> Iterator[tuple[Connection, int, Any]]:
    """``reader.messages(connections)``, decoded by ``decode`` if given, with damage reported.

    A damaged storage file fails in many ways deep in the reader or the deserializer
    (OverflowError, checksum mismatch, CDR errors) or loses messages silently; here each
    becomes one BagError naming the bag, and the count of every topic is checked against
    the bag's own.

    Raises:
        BagError: the file is damaged, or holds fewer messages than its index says.
    """
    path = Path(path)
    counts: Counter[int] = Counter()
    stream = reader.messages(connections=connections)
    while True:
        try:
            item = next(stream, None)
            if item is None:
                break
            connection, timestamp, data = item
            value = decode(connection, data) if decode is not None else data
        except DAMAGE as error:
            detail = (str(error).splitlines() or [''])[0]
            raise BagError(f'{path} is damaged after {sum(counts.values())} messages '
                           f'({type(error).__name__}: {detail}){_hint(path)}') from error
        counts[connection.id] += 1
        yield connection, timestamp, value
    for connection in connections:
        if counts[connection.id] < connection.msgcount:
            raise BagError(f'{path} is damaged: {connection.topic} has '
                           f'{counts[connection.id]} readable messages of '
                           f'{connection.msgcount}{_hint(path)}')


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
        if not any(path.glob('*.mcap')) and not any(path.glob('*.db3')):
            raise BagError(f'{path} is not a bag: it has no metadata.yaml and no .mcap or .db3 '
                           f'file')
        raise BagError(f'{path} has no metadata.yaml: the recording did not finish; '
                       f'`bifr bag recover {path}` rebuilds a complete bag from it')
    if path.is_file() and path.suffix not in ('.mcap', '.db3'):
        raise BagError(f'{path} is no bag: give a bag directory or its .mcap or .db3 file')
    try:
        reader = Reader(path)
        reader.open()
    except (ReaderError, *DAMAGE) as error:
        raise BagError(f'cannot read {path}: {error}{_hint(path)}') from error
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
        def decode(connection: Connection, data: bytes) -> Any:
            return deserialize_message(data, classes[connection.msgtype])

        for connection, timestamp, message in checked_messages(bag_path, reader, connections,
                                                               decode):
            yield BagMessage(connection.topic, timestamp, message)
