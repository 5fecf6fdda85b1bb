"""A bag's raw records straight from its MCAP chunks, in the order rosbags gives them.

rosbags' reader (0.11) walks a chunk's records through a BytesIO, one small bytes object
and one named tuple per record, and merges the chunks with ``heapq.merge``: ~1.5 µs a
message, most of the cost of reading a sample bag's sensor topics. Here each chunk of an
indexed MCAP file is decompressed and checked by rosbags' own ``decompress`` (size and
CRC), and its records (MCAP: opcode u8, length u64, then a message record's channel id u16,
sequence u32, log time u64, publish time u64 and the serialized data) are walked with one
``struct.unpack_from`` each. The order is rosbags': its merge sorts by (log time, chunk
offset), each chunk's messages by log time in record order. Anything else — a bag of
several files each read in turn, a db3 file, messages compressed one by one, an MCAP file
without chunk index — goes through rosbags' reader itself.
"""

from __future__ import annotations

import struct
from collections.abc import Iterator, Sequence

import numpy as np
from rosbags.interfaces import Connection
from rosbags.rosbag2 import Reader, ReaderError
from rosbags.rosbag2.storage_mcap import McapReader, decompress

# After a record's opcode: its length, then a message record's channel, sequence, log time
# and publish time (MCAP's little-endian record layout).
_MESSAGE = struct.Struct('<QHIQQ')
_LENGTH = struct.Struct('<Q')
_MESSAGE_OPCODE = 0x05
_CHUNK_CRC = 9 + 24          # chunk record: opcode, length, start, end, size, then the CRC
_CHUNK_COMPRESSION = 9 + 40  # ... the CRC (u32), the compression's length (u32) and name


def raw_messages(reader: Reader, connections: Sequence[Connection]
                 ) -> Iterator[tuple[Connection, int, bytes]]:
    """``reader.messages(connections)``: (connection, log time ns, raw data), in its order.

    Raises:
        ReaderError, struct.error, ...: as rosbags' reader on a damaged file (a truncated
            record, a chunk's size or checksum wrong).
    """
    directory = getattr(reader, 'storage', None)
    storages = getattr(directory, 'storages', None)
    if (storages is None or len(storages) != 1 or not isinstance(storages[0], McapReader)
            or not storages[0].chunks or reader.compression_mode == 'message'):
        yield from reader.messages(connections=connections)
        return
    storage = storages[0]
    # rosbags' own match of the bag's connections to the file's channels.
    channels: dict[int, Connection] = {}
    for stored in storage.connections:
        for connection in connections:
            if (connection.topic == stored.topic and connection.msgtype == stored.msgtype
                    and connection.ext == stored.ext
                    and (not stored.digest or not connection.digest
                         or connection.digest == stored.digest)):
                channels[stored.id] = connection
                break
    stamps: list[int] = []
    offsets: list[int] = []
    found: list[tuple[Connection, bytes]] = []
    bio = storage.bio
    assert bio is not None   # (an open reader's)
    for chunk in storage.chunks:
        if not any(chunk.channel_count.get(cid, 0) for cid in channels):
            continue
        bio.seek(chunk.chunk_start_offset + _CHUNK_CRC)
        crc = int.from_bytes(_exact(bio, 4), 'little')
        bio.seek(chunk.chunk_start_offset + _CHUNK_COMPRESSION + len(chunk.compression))
        data = decompress(_exact(bio, chunk.compressed_size), chunk.compression,
                          chunk.uncompressed_size, crc)
        first, last = chunk.message_start_time, chunk.message_end_time
        position, size = 0, len(data)
        while position < size:
            if data[position] == _MESSAGE_OPCODE:
                length, channel, _, stamp, _ = _MESSAGE.unpack_from(data, position + 1)
                if length < 22:
                    raise ReaderError(f'Invalid message record length {length}.')
                start, end = position + 9 + 22, position + 9 + length
            else:
                (length,) = _LENGTH.unpack_from(data, position + 1)
                start, end, channel, stamp = 0, position + 9 + length, -1, 0
            if end > size:
                raise ReaderError(f'Truncated record at offset {position + 9}: expected '
                                  f'{length} bytes, got {size - position - 9}.')
            if channel in channels and first <= stamp <= last:
                stamps.append(stamp)
                offsets.append(chunk.chunk_start_offset)
                found.append((channels[channel], data[start:end]))
            position = end
    # (log time, chunk offset, record order): rosbags' merge of its sorted chunks.
    order = np.lexsort((np.arange(len(stamps)), np.array(offsets, dtype=np.int64),
                        np.array(stamps, dtype=np.uint64)))
    for index in order.tolist():
        owner, raw = found[index]
        yield owner, stamps[index], raw


def _exact(bio: object, size: int) -> bytes:
    """``size`` bytes from the file, or rosbags' error for a truncated record."""
    position = bio.tell()  # type: ignore[attr-defined]
    data: bytes = bio.read(size)  # type: ignore[attr-defined]
    if len(data) != size:
        raise ReaderError(f'Truncated record at offset {position}: expected {size} bytes, '
                          f'got {len(data)}.')
    return data
