"""Recovery of a recording that was killed before it could finish its bag.

A recorder killed with SIGKILL (or by a power cut) leaves a bag directory without
``metadata.yaml``, and its storage file without an index: an mcap file without summary and
footer, ending in a partial chunk; an sqlite3 database with a rolled-back last transaction.
Everything the recorder flushed (see ``BagWriter.flush``) is there: every complete mcap chunk,
every committed sqlite3 transaction. ``recover`` reads it and writes a new, complete bag; the
broken one is left as it is. A bag that has its metadata.yaml but a truncated or bit-rotted
storage file is recovered the same way: every chunk whose checksum holds is saved, the
damaged ones are counted and skipped.
"""

from __future__ import annotations

import shutil
import sqlite3
import struct
import tempfile
from collections.abc import Iterator
from contextlib import suppress
from dataclasses import dataclass, field
from io import BytesIO
from pathlib import Path
from typing import BinaryIO

from rclpy.serialization import deserialize_message
from rosbags.interfaces import Connection
from rosbags.rosbag2 import ReaderError
from rosbags.rosbag2.metadata import parse_qos
from rosbags.rosbag2.storage_mcap import decompress, get_qos

from bifr_bench.bag.errors import BagError
from bifr_bench.bag.reader import DAMAGE, checked_messages, open_bag
from bifr_bench.bag.typestore import bench_typestore
from bifr_bench.bag.writer import BagWriter
from bifr_bench.ros.messages import MessageTypeError, get_message_class

_MAGIC = b'\x89MCAP0\r\n'
_SCHEMA, _CHANNEL, _MESSAGE, _CHUNK, _FOOTER, _DATA_END = 0x03, 0x04, 0x05, 0x06, 0x02, 0x0F


@dataclass
class Recovery:
    """What ``recover`` saved.

    Attributes:
        source: the broken bag.
        output: the complete bag written.
        counts: messages saved per topic.
        lost_bytes: bytes at the end of the storage file that held no complete record.
        damaged_chunks: mcap chunks skipped because their checksum or compression failed.
        damaged_messages: messages skipped because they do not deserialize as their type
            (bit rot inside a chunk without checksum).
    """

    source: Path
    output: Path
    counts: dict[str, int] = field(default_factory=dict)
    lost_bytes: int = 0
    damaged_chunks: int = 0
    damaged_messages: int = 0


@dataclass(frozen=True)
class _Topic:
    name: str
    type: str
    msgdef: str
    rihs01: str
    qos: str | bytes


def recover(source: Path | str, output: Path | str | None = None,
            dry_run: bool = False) -> Recovery:
    """Write a complete bag from what an unfinished recording left on disk.

    Args:
        source: the bag directory (without ``metadata.yaml``).
        output: the new bag; default ``SOURCE_recovered``. It must not exist.
        dry_run: only count what can be recovered; write nothing.

    Raises:
        BagError: the source is complete already, holds no storage file, or is unreadable.
    """
    source = Path(source)
    output = Path(output) if output is not None else source.with_name(source.name + '_recovered')
    if not source.is_dir():
        raise BagError(f'{source} is not a bag directory')
    if (source / 'metadata.yaml').exists() and _intact(source):
        raise BagError(f'{source} is complete (it has its metadata.yaml and every message '
                       f'reads); nothing to recover')
    mcaps, databases = sorted(source.glob('*.mcap')), sorted(source.glob('*.db3'))
    if len(mcaps) + len(databases) != 1:
        raise BagError(f'{source} holds {len(mcaps)} .mcap and {len(databases)} .db3 files; '
                       'bifr recovers a bag of exactly one storage file')
    recovery = Recovery(source, output)
    writer = None if dry_run else BagWriter(output, 'mcap' if mcaps else 'sqlite3',
                                            bench_typestore())
    try:
        if mcaps:
            with mcaps[0].open('rb') as stream:
                _copy(_mcap_records(stream, recovery), writer, recovery)
        else:
            _copy(_sqlite_records(databases[0]), writer, recovery)
    except BaseException:
        if writer is not None:
            # A half-copied output would block the next attempt ("exists already").
            with suppress(BagError):
                writer.close()
            shutil.rmtree(output, ignore_errors=True)
        raise
    if writer is not None:
        writer.close()
    return recovery


_Record = tuple[int, _Topic | None, int, bytes]


def _intact(bag: Path) -> bool:
    """Whether every message of a complete-looking bag reads back."""
    try:
        with open_bag(bag) as reader:
            connections = list(reader.connections)
            for _ in checked_messages(bag, reader, connections) if connections else ():
                pass
    except BagError:
        return False
    return True


def _copy(records: Iterator[_Record], writer: BagWriter | None, recovery: Recovery) -> None:
    """Write the records into ``writer`` (or only count them without one)."""
    connections: dict[int, Connection] = {}
    topics: dict[int, str] = {}
    classes: dict[int, type | None] = {}
    for key, topic, timestamp, data in records:
        if topic is not None:
            try:
                classes[key] = get_message_class(topic.type)
            except MessageTypeError:
                classes[key] = None  # not installed here: copied unchecked
        elif classes.get(key) is not None:
            try:
                deserialize_message(data, classes[key])
            except DAMAGE:
                recovery.damaged_messages += 1
                continue
        if writer is None:
            if topic is not None:
                topics[key] = topic.name
                recovery.counts.setdefault(topic.name, 0)
            elif key in topics:
                recovery.counts[topics[key]] += 1
        elif topic is not None:
            qos = get_qos(topic.qos) if isinstance(topic.qos, bytes) else parse_qos(topic.qos)
            known = topic.msgdef and topic.rihs01
            connections[key] = writer.add_topic(
                topic.name, topic.type, qos, msgdef=topic.msgdef if known else None,
                rihs01=topic.rihs01 if known else None)
            recovery.counts.setdefault(topic.name, 0)
        elif key in connections:
            writer.write(connections[key], timestamp, data)
            recovery.counts[connections[key].topic] += 1


def _mcap_records(stream: BinaryIO, recovery: Recovery) -> Iterator[_Record]:
    """Topics (channel id, topic) and messages (channel id, None, time, data) of an mcap file."""
    if stream.read(8) != _MAGIC:
        raise BagError(f'{stream.name} is no mcap file')
    size = stream.seek(0, 2)
    stream.seek(8)
    schemas: dict[int, tuple[str, str, str]] = {}
    while True:
        start = stream.tell()
        head = stream.read(9)
        if len(head) < 9:
            recovery.lost_bytes = size - start
            return
        op, length = head[0], struct.unpack('<Q', head[1:])[0]
        if op in (_FOOTER, _DATA_END):
            return
        if start + 9 + length > size:
            recovery.lost_bytes = size - start
            return
        body = stream.read(length)
        if op == _CHUNK:
            try:
                records = _chunk_records(body)
            except (ReaderError, struct.error, ValueError, OverflowError):
                # Bit rot: the chunk's checksum or compression fails; the next one may hold.
                recovery.damaged_chunks += 1
                continue
            messages: list[_Record] = []
            for inner_op, inner in records:
                if inner_op == _MESSAGE:
                    messages.append(_message(inner))
                else:
                    messages.sort(key=lambda m: m[2])
                    yield from messages
                    messages = []
                    yield from _definition(inner_op, inner, schemas)
            messages.sort(key=lambda m: m[2])
            yield from messages
        elif op == _MESSAGE:
            yield _message(body)
        else:
            yield from _definition(op, body, schemas)


def _chunk_records(body: bytes) -> list[tuple[int, bytes]]:
    _, _, uncompressed_size, crc = struct.unpack_from('<QQQI', body, 0)
    offset = 28
    (name_length,) = struct.unpack_from('<I', body, offset)
    compression = body[offset + 4:offset + 4 + name_length].decode()
    offset += 4 + name_length
    (compressed_size,) = struct.unpack_from('<Q', body, offset)
    offset += 8
    data = decompress(body[offset:offset + compressed_size], compression, uncompressed_size, crc)
    records = []
    position = 0
    while position < len(data):
        op, length = data[position], struct.unpack_from('<Q', data, position + 1)[0]
        records.append((op, data[position + 9:position + 9 + length]))
        position += 9 + length
    return records


def _message(body: bytes) -> _Record:
    channel, _, log_time, _ = struct.unpack_from('<HIQQ', body, 0)
    return channel, None, log_time, body[22:]


def _definition(op: int, body: bytes, schemas: dict[int, tuple[str, str, str]]
                ) -> Iterator[_Record]:
    record = BytesIO(body)
    if op == _SCHEMA:
        (key,) = struct.unpack('<H', record.read(2))
        schemas[key] = (_string(record), _string(record), _string(record))
    elif op == _CHANNEL:
        key, schema_id = struct.unpack('<HH', record.read(4))
        topic, _encoding = _string(record), _string(record)
        (metadata_length,) = struct.unpack('<I', record.read(4))
        metadata = record.read(metadata_length)
        if schema_id not in schemas:
            raise BagError(f'channel {topic} has no schema; bifr recovers ros2 bags only')
        name, _schema_encoding, msgdef = schemas[schema_id]
        # mcap keeps no type hash: add_topic computes it from the installed definition.
        yield key, _Topic(topic, name, msgdef, '', metadata), 0, b''


def _string(record: BytesIO) -> str:
    (length,) = struct.unpack('<I', record.read(4))
    return record.read(length).decode()


def _sqlite_records(database: Path) -> Iterator[_Record]:
    """Topics and committed messages of a rosbag2 sqlite3 database, in time order."""
    with tempfile.TemporaryDirectory() as scratch:
        # A copy: opening the database rolls a hot journal back, which writes.
        copy = Path(scratch) / database.name
        shutil.copyfile(database, copy)
        for suffix in ('-journal', '-wal'):
            if (companion := database.with_name(database.name + suffix)).exists():
                shutil.copyfile(companion, copy.with_name(copy.name + suffix))
        try:
            connection = sqlite3.connect(copy)
            try:
                definitions = {
                    row[0]: (row[1], row[2]) for row in connection.execute(
                        'SELECT topic_type, encoded_message_definition, type_description_hash '
                        'FROM message_definitions')}
                for key, name, type_name, qos, rihs01 in connection.execute(
                        'SELECT id, name, type, offered_qos_profiles, type_description_hash '
                        'FROM topics ORDER BY id'):
                    msgdef = definitions.get(type_name, ('', ''))[0]
                    yield key, _Topic(name, type_name, msgdef, rihs01, qos), 0, b''
                for key, timestamp, data in connection.execute(
                        'SELECT topic_id, timestamp, data FROM messages ORDER BY timestamp, id'):
                    yield key, None, timestamp, bytes(data)
            finally:
                connection.close()
        except sqlite3.DatabaseError as error:
            raise BagError(f'cannot read {database}: {error}') from error
