"""Reading bags without ROS: raw records, or messages decoded by rosbags.

The pure analysis code (:mod:`bifr_bench.analysis`, the results of
:mod:`bifr_bench.experiments.results`) reads bags here: rosbags' reader and its generated
CDR deserializers, with the bench's type store (:mod:`bifr_bench.bag.typestore`), so that
no rclpy is needed. Its messages are rosbags' dataclasses with the field names of the rclpy
classes; :func:`bifr_bench.bag.reader.read_messages` gives the rclpy classes themselves
(what a live subscription receives), for a comparison with what was published.
"""

from __future__ import annotations

import struct
from collections import Counter
from collections.abc import Callable, Iterable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any, NamedTuple

from rosbags.interfaces import Connection
from rosbags.rosbag2 import Reader, ReaderError

from bifr_bench.bag.errors import BagError


class BagMessage(NamedTuple):
    """One message of a bag.

    Attributes:
        topic: the topic it was recorded on.
        timestamp: its receive time in the recording, ns since the epoch.
        message: the message: rosbags' dataclass of its type (:func:`decoded_messages`) or
            the rclpy class (:func:`bifr_bench.bag.reader.read_messages`), with the same
            field names.
    """

    topic: str
    timestamp: int
    message: Any


# What a damaged storage file raises in rosbags' reader or in its deserializers (rclpy's
# add RMWError: bifr_bench.bag.reader.DAMAGE).
DAMAGE: tuple[type[Exception], ...] = (ReaderError, OverflowError, struct.error, EOFError,
                                       IndexError, KeyError, ValueError)


def _hint(path: Path) -> str:
    if path.is_dir() and any(path.glob('*.mcap')):
        return (f' (the storage file is truncated or damaged; `bifr bag recover {path}` '
                f'saves what is intact)')
    return ''


def checked_messages(path: Path | str, reader: Reader, connections: Sequence[Connection],
                     decode: Callable[[Connection, bytes], Any] | None = None,
                     damage: tuple[type[Exception], ...] = DAMAGE,
                     messages: Iterator[tuple[Connection, int, Any]] | None = None
                     ) -> Iterator[tuple[Connection, int, Any]]:
    """``reader.messages(connections)``, decoded by ``decode`` if given, with damage reported.

    A damaged storage file fails in many ways deep in the reader or the deserializer
    (OverflowError, checksum mismatch, CDR errors) or loses messages silently; here each
    becomes one BagError naming the bag, and the count of every topic is checked against
    the bag's own. ``damage``: the exceptions that mean a damaged file (the decoder's own
    added). ``messages``: what to read instead of ``reader.messages(connections)`` (the
    same records, :func:`bifr_bench.bag.chunks.raw_messages`).

    Raises:
        BagError: the file is damaged, or holds fewer messages than its index says.
    """
    path = Path(path)
    counts: Counter[int] = Counter()
    stream = messages if messages is not None else reader.messages(connections=connections)
    while True:
        try:
            item = next(stream, None)
            if item is None:
                break
            connection, timestamp, data = item
            value = decode(connection, data) if decode is not None else data
        except damage as error:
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
    except DAMAGE as error:   # (ReaderError is one of them)
        raise BagError(f'cannot read {path}: {error}{_hint(path)}') from error
    try:
        yield reader
    finally:
        reader.close()


def connections_of(bag_path: Path | str, reader: Reader, topics: Iterable[str] | None,
                 skip_missing: bool) -> list[Connection]:
    """The reader's connections of ``topics`` (None: all).

    Raises:
        BagError: a topic of ``topics`` is not in the bag (unless ``skip_missing``).
    """
    wanted = None if topics is None else set(topics)
    in_bag = {c.topic for c in reader.connections}
    if wanted is not None and skip_missing:
        wanted &= in_bag
    if wanted is not None and not wanted <= in_bag:
        raise BagError(f'{bag_path} has no topic {", ".join(sorted(wanted - in_bag))} '
                       f'(it has: {", ".join(sorted(in_bag))})')
    return [c for c in reader.connections if wanted is None or c.topic in wanted]


def decoded_messages(bag_path: Path | str, topics: Iterable[str] | None = None,
                     skip_missing: bool = False) -> Iterator[BagMessage]:
    """Yield a bag's messages in timestamp order, deserialized by rosbags (no ROS needed).

    rosbags' generated deserializers take half the time of rclpy's; the messages have the
    field names of the rclpy classes (arrays of numbers are numpy arrays).

    Args:
        bag_path: the bag directory.
        topics: only these topics; None: every topic.
        skip_missing: topics of ``topics`` that the bag lacks are skipped, not an error.

    Raises:
        BagError: the bag cannot be read, a topic is not in it, or a type is not installed.
    """
    from bifr_bench.bag.typestore import bench_typestore, ensure_type

    store = bench_typestore()
    with open_bag(bag_path) as reader:
        connections = connections_of(bag_path, reader, topics, skip_missing)
        if not connections:
            return  # (rosbags reads every topic when given none)
        for connection in connections:
            ensure_type(store, connection.msgtype)

        def decode(connection: Connection, data: bytes) -> Any:
            return store.deserialize_cdr(data, connection.msgtype)

        for connection, timestamp, message in checked_messages(bag_path, reader, connections,
                                                               decode):
            yield BagMessage(connection.topic, timestamp, message)
