"""The OptiTrack NatNet protocol (3.x and 4.x): packets decoded from, and encoded to, the
documented byte layout. Pure: bytes in, numbers out; no sockets, no ROS.

Layout (little-endian), as NaturalPoint's NatNet SDK documents it (NatNetTypes.h and the
SDK's PythonClient/NatNetClient.py):

* every packet: ``uint16 message id``, ``uint16 payload bytes``, payload;
* ``NAT_SERVERINFO`` (1), the answer to ``NAT_CONNECT`` (0): ``char name[256]``,
  ``uint8 app version[4]``, ``uint8 NatNet version[4]``, then (sSender_Server)
  ``uint64 high-resolution clock frequency`` (ticks/s), ``uint16 data port``,
  ``bool multicast``, ``uint8 multicast group[4]``;
* ``NAT_FRAMEOFDATA`` (7): ``int32 frame number``; marker sets (count, then per set a
  NUL-terminated name, ``int32 n``, n × 3 float32); legacy other markers (count, 3 float32
  each); rigid bodies (count; each ``int32 id``, 3 float32 position, 4 float32 quaternion,
  float32 mean error, int16 params); skeletons (count; each id, rigid-body count, rigid
  bodies); assets (4.1 and later only); labeled markers (count; each ``int32 id`` =
  model id << 16 | marker id, 3 float32 position, float32 size, int16 params (bit 0:
  occluded), float32 residual); force plates and devices (count; each id, channel count,
  per channel frame count and that many float32); suffix: uint32 timecode, uint32
  sub-frame, float64 timestamp (s), uint64 camera mid-exposure, uint64 camera data
  received, uint64 transmit (host clock ticks), in 4.x uint32 precision seconds and
  fraction, int16 params. From 4.1 on every count is followed by an int32 byte size of
  the section.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass, field

import numpy as np

NAT_CONNECT = 0
NAT_SERVERINFO = 1
NAT_REQUEST_MODELDEF = 4
NAT_FRAMEOFDATA = 7
NAT_KEEPALIVE = 10

# Labeled-marker params bit: the marker is occluded in this frame (position is a guess).
OCCLUDED = 0x01
SUPPORTED_MAJOR_VERSIONS = (3, 4)
# The largest count a real frame has (the SDK's own sanity bound on marker counts).
MAX_COUNT = 10000

_HEADER = struct.Struct('<HH')
_LABELED = struct.Struct('<i3ffhf')
_RIGID_BODY = struct.Struct('<i3f4ffh')
_SERVER_INFO = struct.Struct('<256s4B4BQH?4B')


class NatNetError(ValueError):
    """A packet that does not follow the NatNet layout (truncated, garbage, bad counts)."""


@dataclass(frozen=True)
class ServerInfo:
    """What a NAT_SERVERINFO packet says about the server.

    Attributes:
        application: the server application's name (e.g. "Motive").
        natnet_version: (major, minor, build, revision) of the stream.
        clock_frequency: ticks per second of the host's high-resolution clock, Hz.
        data_port: the server's data port.
        multicast: whether the server streams multicast.
        multicast_group: the group address, dotted.
    """

    application: str
    natnet_version: tuple[int, int, int, int]
    clock_frequency: int
    data_port: int
    multicast: bool
    multicast_group: str


@dataclass
class Frame:
    """One NAT_FRAMEOFDATA frame.

    Attributes:
        number: the frame number.
        marker_sets: name → positions (n, 3), in the server's length unit.
        labeled_ids: labeled-marker ids (model id << 16 | marker id), shape (k,).
        labeled_positions: their positions, shape (k, 3).
        labeled_params: their params (bit 0: occluded), shape (k,).
        timestamp: the server's frame time, s.
        mid_exposure: the cameras' mid-exposure time, host clock ticks (0 before 3.0).
        transmit: the time the server sent the frame, host clock ticks.
    """

    number: int
    marker_sets: dict[str, np.ndarray] = field(default_factory=dict)
    labeled_ids: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    labeled_positions: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    labeled_params: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    timestamp: float = 0.0
    mid_exposure: int = 0
    transmit: int = 0


class _Reader:
    """Bounded little-endian reads: running out of bytes raises NatNetError."""

    def __init__(self, data: bytes):
        self.data = memoryview(data)
        self.offset = 0

    def take(self, count: int) -> memoryview:
        if count < 0 or self.offset + count > len(self.data):
            raise NatNetError(f'truncated: needed {count} bytes at offset {self.offset}, '
                              f'{len(self.data) - self.offset} left')
        chunk = self.data[self.offset:self.offset + count]
        self.offset += count
        return chunk

    def unpack(self, layout: struct.Struct) -> tuple:
        return layout.unpack(self.take(layout.size))

    def int32(self) -> int:
        return int.from_bytes(self.take(4), 'little', signed=True)

    def count(self, what: str) -> int:
        n = self.int32()
        if not 0 <= n <= MAX_COUNT:
            raise NatNetError(f'{what} count {n} is outside 0..{MAX_COUNT}')
        return n

    def string(self) -> str:
        end = bytes(self.data[self.offset:]).find(b'\0')
        if end < 0:
            raise NatNetError(f'truncated: no NUL after the name at offset {self.offset}')
        text = bytes(self.take(end)).decode('utf-8', errors='replace')
        self.take(1)
        return text

    def floats(self, count: int) -> np.ndarray:
        return np.frombuffer(self.take(4 * count), dtype='<f4').astype(float)


def split_packet(datagram: bytes) -> tuple[int, bytes]:
    """(message id, payload) of one datagram.

    Raises:
        NatNetError: shorter than its header or than the payload size it declares.
    """
    if len(datagram) < _HEADER.size:
        raise NatNetError(f'truncated: {len(datagram)} bytes, less than the 4-byte header')
    message, size = _HEADER.unpack_from(datagram)
    if size > len(datagram) - _HEADER.size:
        raise NatNetError(f'truncated: the header says {size} payload bytes, '
                          f'{len(datagram) - _HEADER.size} arrived')
    return message, bytes(datagram[_HEADER.size:_HEADER.size + size])


def parse_server_info(payload: bytes) -> ServerInfo:
    """Decode a NAT_SERVERINFO payload.

    Raises:
        NatNetError: too short.
    """
    if len(payload) < _SERVER_INFO.size:
        raise NatNetError(f'truncated server info: {len(payload)} bytes, expected '
                          f'{_SERVER_INFO.size}')
    values = _SERVER_INFO.unpack_from(payload)
    name = values[0].partition(b'\0')[0].decode('utf-8', errors='replace')
    return ServerInfo(application=name, natnet_version=tuple(values[5:9]),
                      clock_frequency=values[9], data_port=values[10],
                      multicast=bool(values[11]),
                      multicast_group='.'.join(map(str, values[12:16])))


def _section(reader: _Reader, what: str, sized: bool) -> int:
    """Read a section's count (and, from 4.1 on, its byte size, unused: every part is
    decoded, so a wrong size cannot mislead)."""
    count = reader.count(what)
    if sized:
        reader.int32()
    return count


def _skip_channels(reader: _Reader, count: int) -> None:
    """Force plates and devices: id, channels, each a frame count and float32 values."""
    for _ in range(count):
        reader.int32()
        for _ in range(reader.count('channel')):
            reader.take(4 * reader.count('channel frame'))


def parse_frame(payload: bytes, version: tuple[int, int]) -> Frame:
    """Decode a NAT_FRAMEOFDATA payload of NatNet ``version`` (major, minor).

    Raises:
        NatNetError: the payload does not follow the layout (the message says where).
    """
    major, minor = version
    if major not in SUPPORTED_MAJOR_VERSIONS:
        raise NatNetError(f'NatNet {major}.{minor} is not supported (3.x and 4.x are)')
    sized = (major, minor) >= (4, 1)
    reader = _Reader(payload)
    frame = Frame(number=reader.int32())
    for _ in range(_section(reader, 'marker set', sized)):
        name = reader.string()
        n = reader.count('marker')
        frame.marker_sets[name] = reader.floats(3 * n).reshape(n, 3)
    reader.take(12 * _section(reader, 'other marker', sized))
    for _ in range(_section(reader, 'rigid body', sized)):
        reader.unpack(_RIGID_BODY)
    for _ in range(_section(reader, 'skeleton', sized)):
        reader.int32()
        for _ in range(reader.count('skeleton rigid body')):
            reader.unpack(_RIGID_BODY)
    if sized:
        # Assets (4.1): skipped by their byte size, the one section bifr does not read.
        reader.count('asset')
        reader.take(reader.int32())
    count = _section(reader, 'labeled marker', sized)
    raw = np.frombuffer(reader.take(_LABELED.size * count), dtype=np.dtype([
        ('id', '<i4'), ('xyz', '<f4', 3), ('size', '<f4'), ('params', '<i2'),
        ('residual', '<f4')]))
    frame.labeled_ids = raw['id'].astype(np.int64)
    frame.labeled_positions = raw['xyz'].astype(float).reshape(count, 3)
    frame.labeled_params = raw['params'].astype(np.int64)
    _skip_channels(reader, _section(reader, 'force plate', sized))
    _skip_channels(reader, _section(reader, 'device', sized))
    reader.take(8)                                   # timecode, sub-frame
    frame.timestamp = struct.unpack('<d', reader.take(8))[0]
    frame.mid_exposure, _, frame.transmit = struct.unpack('<QQQ', reader.take(24))
    if major >= 4:
        reader.take(8)                               # precision timestamp
    reader.take(2)                                   # params
    return frame


# ---- encoding: what a NatNet server sends (the emulator of the tests and the bench) ----

def packet(message: int, payload: bytes) -> bytes:
    """One datagram: header and payload."""
    return _HEADER.pack(message, len(payload)) + payload


def encode_server_info(version: tuple[int, int, int, int], clock_frequency: int,
                       data_port: int, multicast: bool, group: str,
                       application: str = 'bifr NatNet emulator') -> bytes:
    """A NAT_SERVERINFO datagram."""
    return packet(NAT_SERVERINFO, _SERVER_INFO.pack(
        application.encode()[:255], 1, 0, 0, 0, *version, clock_frequency, data_port,
        multicast, *map(int, group.split('.'))))


def encode_frame(frame: Frame, version: tuple[int, int]) -> bytes:
    """A NAT_FRAMEOFDATA datagram of ``frame`` in NatNet ``version`` (major, minor)."""
    major, minor = version
    sized = (major, minor) >= (4, 1)

    def section(count: int, body: bytes) -> bytes:
        return struct.pack('<i', count) + (struct.pack('<i', len(body)) if sized else b'') + body

    sets = b''.join(name.encode() + b'\0' + struct.pack('<i', len(xyz))
                    + np.asarray(xyz, dtype='<f4').tobytes()
                    for name, xyz in frame.marker_sets.items())
    labeled = b''.join(_LABELED.pack(int(i), *map(float, xyz), 0.01, int(p), 0.0002)
                       for i, xyz, p in zip(frame.labeled_ids, frame.labeled_positions,
                                            frame.labeled_params, strict=True))
    body = (struct.pack('<i', frame.number) + section(len(frame.marker_sets), sets)
            + section(0, b'') + section(0, b'') + section(0, b''))
    if sized:
        body += section(0, b'')
    body += section(len(frame.labeled_ids), labeled) + section(0, b'') + section(0, b'')
    body += struct.pack('<IIdQQQ', 0, 0, frame.timestamp, frame.mid_exposure,
                        frame.mid_exposure, frame.transmit)
    if major >= 4:
        body += struct.pack('<II', 0, 0)
    body += struct.pack('<h', 0)
    return packet(NAT_FRAMEOFDATA, body)
