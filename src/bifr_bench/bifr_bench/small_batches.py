"""Small batches of the bench's messages through rclpy's deserializer, as the bulk arrays.

``bifr_bench.message_batches.decode`` uses this below ``BULK_FROM`` messages, where a numpy
pass per field costs more than rclpy's deserialization of each message; the arrays are
those the bulk decoder gives (tests compare both with rclpy field by field).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from rclpy.serialization import deserialize_message

from bifr_bench.message_batches import (
    BENCH_STATE_ARRAYS,
    BenchStateBatch,
    CdrError,
    HeaderBatch,
    JointStateBatch,
    LoadCellZeroBatch,
    MarkerFrameBatch,
    Ragged,
    Raw,
    StroboscopeBatch,
    WrenchBatch,
)
from bifr_bench.ros.messages import MessageTypeError, get_message_class


def _header(messages: Sequence[Any]) -> HeaderBatch:
    stamps = np.array([m.header.stamp.sec * 1_000_000_000 + m.header.stamp.nanosec
                       for m in messages], dtype=np.int64)
    return HeaderBatch(stamps, np.array([m.header.frame_id for m in messages] or [],
                                        dtype=object))


def _ragged(rows: Sequence[Sequence[Any]], dtype: Any = np.float64) -> Ragged:
    counts = np.array([len(r) for r in rows], dtype=np.int64)
    values = [v for r in rows for v in r]
    return Ragged(np.array(values, dtype=dtype) if values else np.empty(0, dtype=dtype),
                  counts)


def _floats(values: list[float]) -> np.ndarray:
    return np.array(values, dtype=np.float64)


def _wrench(m: Sequence[Any], **_: Any) -> WrenchBatch:
    force = np.array([[x.wrench.force.x, x.wrench.force.y, x.wrench.force.z] for x in m],
                     dtype=np.float64).reshape(-1, 3)
    torque = np.array([[x.wrench.torque.x, x.wrench.torque.y, x.wrench.torque.z] for x in m],
                      dtype=np.float64).reshape(-1, 3)
    return WrenchBatch(_header(m), force, torque)


def _joint_state(m: Sequence[Any], **_: Any) -> JointStateBatch:
    return JointStateBatch(_header(m), _ragged([list(x.name) for x in m], object),
                           _ragged([x.position for x in m]), _ragged([x.velocity for x in m]),
                           _ragged([x.effort for x in m]))


def _marker_frame(m: Sequence[Any], **_: Any) -> MarkerFrameBatch:
    markers = [k for x in m for k in x.markers]
    return MarkerFrameBatch(
        _header(m), np.array([k.id for k in markers], dtype=np.uint8),
        np.array([[k.position.x, k.position.y, k.position.z] for k in markers],
                 dtype=np.float64).reshape(-1, 3),
        np.array([k.visible for k in markers], dtype=bool),
        np.array([len(x.markers) for x in m], dtype=np.int64))


def _stroboscope(m: Sequence[Any], **_: Any) -> StroboscopeBatch:
    return StroboscopeBatch(_header(m), _floats([x.frequency for x in m]),
                            _floats([x.resolution for x in m]))


def _zero(m: Sequence[Any], **_: Any) -> LoadCellZeroBatch:
    return LoadCellZeroBatch(
        _header(m), *(_floats([getattr(x, f) for x in m]) for f in
                      ('zero', 'zero_standard_uncertainty', 'published_zero', 'residual',
                       'window')),
        np.array([x.sample_count for x in m], dtype=np.uint32),
        np.array([x.applied for x in m], dtype=bool))


def _bench_state(m: Sequence[Any], arrays: Sequence[str] = BENCH_STATE_ARRAYS
                 ) -> BenchStateBatch:
    unknown = sorted(set(arrays) - set(BENCH_STATE_ARRAYS))
    if unknown:
        raise ValueError(f'BenchState has no array {unknown[0]!r}')
    return BenchStateBatch(
        _header(m), np.array([x.setup for x in m], dtype=object),
        np.array([x.robot_model for x in m], dtype=object),
        _floats([x.flapping_frequency for x in m]), _floats([x.sample_period for x in m]),
        _floats([x.motor_time for x in m]),
        np.array([len(x.flapping_angle) for x in m], dtype=np.int64),
        {name: _ragged([getattr(x, name) for x in m]) for name in arrays})


_FROM_OBJECTS = {
    'geometry_msgs/msg/WrenchStamped': _wrench,
    'sensor_msgs/msg/JointState': _joint_state,
    'bifr_msgs/msg/MarkerFrame': _marker_frame,
    'bifr_msgs/msg/StroboscopeFrequency': _stroboscope,
    'bifr_msgs/msg/LoadCellZero': _zero,
    'bifr_msgs/msg/BenchState': _bench_state,
}


def from_objects(type_name: str, messages: Raw, **options: Any) -> object:
    """Deserialize ``messages`` with rclpy and gather the batch of ``type_name``.

    Raises:
        KeyError: no decoder for the type. CdrError: bytes rclpy cannot deserialize.
    """
    gather = _FROM_OBJECTS[type_name]
    try:
        cls = get_message_class(type_name)
    except MessageTypeError as error:
        raise KeyError(type_name) from error
    try:
        objects = [deserialize_message(bytes(data), cls) for data in messages]
    except Exception as error:  # noqa: BLE001 - rclpy raises RMWError and others
        raise CdrError(f'{type_name}: a message of the batch cannot be deserialized '
                       f'({type(error).__name__})') from error
    return gather(objects, **options)
