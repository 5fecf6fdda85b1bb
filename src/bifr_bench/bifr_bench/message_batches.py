"""The bench's sensor and ground-truth message types, decoded in bulk from CDR bytes.

Each ``decode_*`` function turns n serialized messages of one type into numpy arrays of
their fields (``bifr_bench.decoding``), in the field order of the .msg definition; the
tests compare every field with rclpy's deserialization of the same bytes. Stamps are
integer nanoseconds (``sec·10⁹ + nanosec``), as ``bifr_bench.ros.time.to_nanoseconds``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from bifr_bench.decoding import CdrBatch, CdrError, Ragged

__all__ = ['BenchStateBatch', 'CdrError', 'DECODERS', 'HeaderBatch', 'JointStateBatch',
           'LoadCellZeroBatch', 'MarkerFrameBatch', 'Ragged', 'StroboscopeBatch',
           'WrenchBatch', 'decode']

Raw = Sequence[bytes | bytearray | memoryview]
F64 = NDArray[np.float64]


@dataclass(frozen=True)
class HeaderBatch:
    """std_msgs/Header of n messages: ``stamp_ns`` (n,) int64, ``frame_id`` (n,) str."""

    stamp_ns: NDArray[np.int64]
    frame_id: NDArray[np.object_]


def _header(cursor: CdrBatch) -> HeaderBatch:
    sec = cursor.int32().astype(np.int64)
    nanosec = cursor.uint32().astype(np.int64)
    return HeaderBatch(sec * 1_000_000_000 + nanosec, cursor.string())


@dataclass(frozen=True)
class WrenchBatch:
    """geometry_msgs/WrenchStamped: force and torque (n, 3), N and N·m."""

    header: HeaderBatch
    force: F64
    torque: F64


def decode_wrench(messages: Raw) -> WrenchBatch:
    cursor = CdrBatch(messages, 'geometry_msgs/msg/WrenchStamped')
    header = _header(cursor)
    vectors = [cursor.float64() for _ in range(6)]
    return WrenchBatch(header, np.stack(vectors[:3], axis=1), np.stack(vectors[3:], axis=1))


@dataclass(frozen=True)
class JointStateBatch:
    """sensor_msgs/JointState: names, positions, velocities, efforts per message."""

    header: HeaderBatch
    name: Ragged
    position: Ragged
    velocity: Ragged
    effort: Ragged


def decode_joint_state(messages: Raw) -> JointStateBatch:
    cursor = CdrBatch(messages, 'sensor_msgs/msg/JointState')
    header = _header(cursor)
    batch = JointStateBatch(header, cursor.string_sequence(), cursor.float64_sequence(),
                            cursor.float64_sequence(), cursor.float64_sequence())
    return batch


@dataclass(frozen=True)
class MarkerFrameBatch:
    """bifr_msgs/MarkerFrame: per message a sequence of markers (id, position, visible).

    ``id``, ``position`` ((Σk, 3) m) and ``visible`` are flat over all markers of all
    frames, ``counts`` the markers of each frame.
    """

    header: HeaderBatch
    id: NDArray[np.uint8]
    position: F64
    visible: NDArray[np.bool_]
    counts: NDArray[np.int64]


def decode_marker_frame(messages: Raw) -> MarkerFrameBatch:
    cursor = CdrBatch(messages, 'bifr_msgs/msg/MarkerFrame')
    header = _header(cursor)
    counts = cursor.sequence_counts()
    total = int(counts.sum())
    ids = np.empty(total, dtype=np.uint8)
    positions = np.empty((total, 3))
    visible = np.empty(total, dtype=bool)
    slot = np.cumsum(counts) - counts
    for k in range(int(counts.max(initial=0))):
        rows = np.flatnonzero(counts > k)
        where = slot[rows] + k
        ids[where] = cursor.uint8(rows)
        for axis in range(3):
            positions[where, axis] = cursor.float64(rows)
        visible[where] = cursor.boolean(rows)
    return MarkerFrameBatch(header, ids, positions, visible, counts)


@dataclass(frozen=True)
class StroboscopeBatch:
    """bifr_msgs/StroboscopeFrequency: frequency and resolution (n,), Hz."""

    header: HeaderBatch
    frequency: F64
    resolution: F64


def decode_stroboscope(messages: Raw) -> StroboscopeBatch:
    cursor = CdrBatch(messages, 'bifr_msgs/msg/StroboscopeFrequency')
    batch = StroboscopeBatch(_header(cursor), cursor.float64(), cursor.float64())
    return batch


@dataclass(frozen=True)
class LoadCellZeroBatch:
    """bifr_msgs/LoadCellZero, field for field (N, s, counts, flag)."""

    header: HeaderBatch
    zero: F64
    zero_standard_uncertainty: F64
    published_zero: F64
    residual: F64
    window: F64
    sample_count: NDArray[np.uint32]
    applied: NDArray[np.bool_]


def decode_load_cell_zero(messages: Raw) -> LoadCellZeroBatch:
    cursor = CdrBatch(messages, 'bifr_msgs/msg/LoadCellZero')
    header = _header(cursor)
    values = [cursor.float64() for _ in range(5)]
    batch = LoadCellZeroBatch(header, *values, cursor.uint32(), cursor.boolean())
    return batch


def _bench_state_fields() -> dict[str, str]:
    """BenchState's fields and their types, in order, from the installed definition (the
    message grows with the bench; its layout is read, not copied)."""
    from bifr_msgs.msg import BenchState
    return dict(BenchState.get_fields_and_field_types())


_BENCH_STATE_FIELDS = _bench_state_fields()
#: The per-sample arrays of bifr_msgs/BenchState, in field order.
BENCH_STATE_ARRAYS = tuple(name for name, kind in _BENCH_STATE_FIELDS.items()
                           if kind == 'sequence<double>')


@dataclass(frozen=True)
class BenchStateBatch:
    """bifr_msgs/BenchState: the scalars (n,), the sample count of each message (that of
    its first array, flapping_angle; every array has it) and each array read as a Ragged."""

    header: HeaderBatch
    setup: NDArray[np.object_]
    robot_model: NDArray[np.object_]
    flapping_frequency: F64
    sample_period: F64
    motor_time: F64
    counts: NDArray[np.int64]
    arrays: dict[str, Ragged]


def decode_bench_state(messages: Raw, arrays: Sequence[str] = BENCH_STATE_ARRAYS
                       ) -> BenchStateBatch:
    """Decode BenchState messages; only the per-sample ``arrays`` named are kept (the
    others are skipped over, not converted), the scalars always.

    Raises:
        CdrError: malformed bytes. ValueError: an unknown array name.
    """
    unknown = sorted(set(arrays) - set(BENCH_STATE_ARRAYS))
    if unknown:
        raise ValueError(f'BenchState has no array {unknown[0]!r}')
    cursor = CdrBatch(messages, 'bifr_msgs/msg/BenchState')
    kept: dict[str, Ragged] = {}
    scalars: dict[str, NDArray] = {}
    counts = np.zeros(cursor.size, dtype=np.int64)
    last = max((BENCH_STATE_ARRAYS.index(a) for a in arrays), default=0)
    readers = {'string': cursor.string, 'double': cursor.float64}
    for name, kind in _BENCH_STATE_FIELDS.items():
        if kind == 'std_msgs/Header':
            header = _header(cursor)
        elif kind in readers:
            scalars[name] = readers[kind]()
        elif kind == 'sequence<double>':
            index = BENCH_STATE_ARRAYS.index(name)
            if index > last:
                break   # the rest is not asked for: not even stepped over
            if name in arrays:
                kept[name] = cursor.float64_sequence()
                read = kept[name].counts
            else:
                read = cursor.skip_float64_sequence()
            if index == 0:
                counts = read
        else:
            raise CdrError(f'bifr_msgs/msg/BenchState: no bulk decoding of {name} ({kind})')
    setup, model = scalars['setup'], scalars['robot_model']
    frequency, period = scalars['flapping_frequency'], scalars['sample_period']
    motor = scalars['motor_time']
    return BenchStateBatch(header, setup, model, frequency, period, motor, counts, kept)


DECODERS = {
    'geometry_msgs/msg/WrenchStamped': decode_wrench,
    'sensor_msgs/msg/JointState': decode_joint_state,
    'bifr_msgs/msg/MarkerFrame': decode_marker_frame,
    'bifr_msgs/msg/StroboscopeFrequency': decode_stroboscope,
    'bifr_msgs/msg/LoadCellZero': decode_load_cell_zero,
    'bifr_msgs/msg/BenchState': decode_bench_state,
}

#: Below this many messages, a numpy pass per field costs more than rclpy's deserializer
#: (measured with bench/bench_decoding.py): ``decode`` then deserializes each message
#: with rclpy and gathers the same arrays from the objects.
BULK_FROM = 16


def decode(type_name: str, messages: Raw, **options: object) -> object:
    """Decode serialized messages of ``type_name`` (a key of DECODERS) into one batch.

    Large batches are decoded in bulk with numpy, small ones (fewer than BULK_FROM) by
    rclpy message by message; both give the same arrays, value for value.

    Args:
        type_name: ``pkg/msg/Type``.
        messages: the serialized messages.
        options: of the type's decoder (``arrays`` of decode_bench_state).

    Raises:
        KeyError: no bulk decoder for the type. CdrError: malformed bytes.
    """
    if len(messages) >= BULK_FROM:
        return DECODERS[type_name](messages, **options)
    from bifr_bench.small_batches import from_objects
    return from_objects(type_name, messages, **options)
