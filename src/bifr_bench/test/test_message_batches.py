"""Bulk CDR decoding against rclpy's own deserialization, field by field.

Random messages (strings of any length, UTF-8 beyond ASCII, empty and long arrays, ragged
between messages) are serialized by rclpy, decoded in one batch, and every field of every
message must equal what ``rclpy.serialization.deserialize_message`` gives for the same bytes.
"""

from __future__ import annotations

import numpy as np
import pytest
from geometry_msgs.msg import WrenchStamped
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import JointState

from bifr_bench.message_batches import (
    BENCH_STATE_ARRAYS,
    BULK_FROM,
    CdrError,
    decode,
    decode_marker_frame,
    decode_wrench,
)
from bifr_bench.ros.time import to_nanoseconds
from bifr_msgs.msg import BenchState, LoadCellZero, Marker, MarkerFrame, StroboscopeFrequency

_ALPHABET = list('abcXYZ_/019 ') + ['é', 'γ', 'Δ', '🙂']


def _text(rng: np.random.Generator) -> str:
    # lengths 0..20 cover every alignment of the field after the string
    return ''.join(rng.choice(_ALPHABET, size=int(rng.integers(0, 21))))


def _floats(rng: np.random.Generator, most: int = 12) -> list[float]:
    values = rng.normal(size=int(rng.integers(0, most + 1))) * 10.0 ** rng.integers(-9, 9)
    values = values.tolist()
    if values and rng.random() < 0.3:
        values[int(rng.integers(len(values)))] = float(rng.choice([np.nan, np.inf, -0.0]))
    return values


def _header(message, rng: np.random.Generator) -> None:  # noqa: ANN001
    message.header.stamp.sec = int(rng.integers(-2**31, 2**31))
    message.header.stamp.nanosec = int(rng.integers(0, 10**9))
    message.header.frame_id = _text(rng)


def _wrench(rng: np.random.Generator) -> WrenchStamped:
    m = WrenchStamped()
    _header(m, rng)
    for vector in (m.wrench.force, m.wrench.torque):
        vector.x, vector.y, vector.z = rng.normal(size=3).tolist()
    return m


def _joint_state(rng: np.random.Generator) -> JointState:
    m = JointState()
    _header(m, rng)
    m.name = [_text(rng) for _ in range(int(rng.integers(0, 4)))]
    m.position, m.velocity, m.effort = _floats(rng, 3), _floats(rng, 3), _floats(rng, 3)
    return m


def _marker_frame(rng: np.random.Generator) -> MarkerFrame:
    m = MarkerFrame()
    _header(m, rng)
    markers = []
    for _ in range(int(rng.integers(0, 9))):
        marker = Marker(id=int(rng.integers(0, 256)), visible=bool(rng.random() < 0.7))
        marker.position.x, marker.position.y, marker.position.z = rng.normal(size=3).tolist()
        markers.append(marker)
    m.markers = markers
    return m


def _stroboscope(rng: np.random.Generator) -> StroboscopeFrequency:
    m = StroboscopeFrequency(frequency=float(rng.normal()), resolution=float(rng.random()))
    _header(m, rng)
    return m


def _zero(rng: np.random.Generator) -> LoadCellZero:
    m = LoadCellZero(zero=float(rng.normal()), zero_standard_uncertainty=float(rng.random()),
                     published_zero=float(rng.normal()), residual=float(rng.normal()),
                     window=float(rng.random()), sample_count=int(rng.integers(0, 2**32)),
                     applied=bool(rng.random() < 0.5))
    _header(m, rng)
    return m


def _bench_state(rng: np.random.Generator) -> BenchState:
    m = BenchState(setup=_text(rng), robot_model=_text(rng),
                   flapping_frequency=float(rng.normal()), sample_period=float(rng.random()),
                   motor_time=float(rng.normal()))
    _header(m, rng)
    for name in BENCH_STATE_ARRAYS:
        setattr(m, name, _floats(rng))
    return m


def _same(ours: object, theirs: object) -> bool:
    if isinstance(theirs, float):
        return bool(np.array_equal(np.float64(ours), np.float64(theirs), equal_nan=True)) \
            and np.signbit(np.float64(ours)) == np.signbit(np.float64(theirs))
    return type(ours)(theirs) == ours and ours == theirs  # noqa: E721


def _check_header(batch, i: int, message) -> None:  # noqa: ANN001
    assert int(batch.header.stamp_ns[i]) == to_nanoseconds(message.header.stamp)
    assert batch.header.frame_id[i] == message.header.frame_id


def _check_floats(values: np.ndarray, expected) -> None:  # noqa: ANN001
    expected = np.asarray(expected, dtype=float)
    assert values.shape == expected.shape
    assert np.array_equal(values, expected, equal_nan=True)
    assert np.array_equal(np.signbit(values), np.signbit(expected))


CASES = [
    ('geometry_msgs/msg/WrenchStamped', _wrench, WrenchStamped),
    ('sensor_msgs/msg/JointState', _joint_state, JointState),
    ('bifr_msgs/msg/MarkerFrame', _marker_frame, MarkerFrame),
    ('bifr_msgs/msg/StroboscopeFrequency', _stroboscope, StroboscopeFrequency),
    ('bifr_msgs/msg/LoadCellZero', _zero, LoadCellZero),
    ('bifr_msgs/msg/BenchState', _bench_state, BenchState),
]


@pytest.mark.parametrize('size', [300, BULK_FROM, BULK_FROM - 1, 1])
@pytest.mark.parametrize('type_name,make,cls', CASES, ids=[c[0].split('/')[-1] for c in CASES])
def test_bulk_decoding_equals_rclpy_field_by_field(type_name: str, make, cls, size: int  # noqa: ANN001
                                                   ) -> None:
    """In bulk (numpy) from BULK_FROM messages, through rclpy's objects below."""
    rng = np.random.default_rng(sum(map(ord, type_name)) + size)
    messages = [make(rng) for _ in range(size)]
    raw = [serialize_message(m) for m in messages]
    batch = decode(type_name, raw)
    for i, data in enumerate(raw):
        message = deserialize_message(data, cls)
        _check_header(batch, i, message)
        if cls is WrenchStamped:
            f, t = message.wrench.force, message.wrench.torque
            _check_floats(batch.force[i], [f.x, f.y, f.z])
            _check_floats(batch.torque[i], [t.x, t.y, t.z])
        elif cls is JointState:
            assert list(batch.name.row(i)) == list(message.name)
            _check_floats(batch.position.row(i), message.position)
            _check_floats(batch.velocity.row(i), message.velocity)
            _check_floats(batch.effort.row(i), message.effort)
        elif cls is MarkerFrame:
            start = int(batch.counts[:i].sum())
            assert int(batch.counts[i]) == len(message.markers)
            for k, marker in enumerate(message.markers):
                assert int(batch.id[start + k]) == marker.id
                assert bool(batch.visible[start + k]) is marker.visible
                p = marker.position
                _check_floats(batch.position[start + k], [p.x, p.y, p.z])
        elif cls is StroboscopeFrequency:
            _check_floats(batch.frequency[i:i + 1], [message.frequency])
            _check_floats(batch.resolution[i:i + 1], [message.resolution])
        elif cls is LoadCellZero:
            for name in ('zero', 'zero_standard_uncertainty', 'published_zero', 'residual',
                         'window'):
                _check_floats(getattr(batch, name)[i:i + 1], [getattr(message, name)])
            assert int(batch.sample_count[i]) == message.sample_count
            assert bool(batch.applied[i]) is message.applied
        else:
            assert batch.setup[i] == message.setup
            assert batch.robot_model[i] == message.robot_model
            for name in ('flapping_frequency', 'sample_period', 'motor_time'):
                _check_floats(getattr(batch, name)[i:i + 1], [getattr(message, name)])
            for name in BENCH_STATE_ARRAYS:
                _check_floats(batch.arrays[name].row(i), getattr(message, name))


@pytest.mark.parametrize('size', [50, 3])
def test_bench_state_decodes_only_the_arrays_asked_for(size: int) -> None:
    rng = np.random.default_rng(3)
    messages = [_bench_state(rng) for _ in range(size)]
    raw = [serialize_message(m) for m in messages]
    batch = decode('bifr_msgs/msg/BenchState', raw, arrays=('flapping_angle', 'pendulum_angle'))
    assert set(batch.arrays) == {'flapping_angle', 'pendulum_angle'}
    for i, message in enumerate(messages):
        _check_floats(batch.arrays['pendulum_angle'].row(i), message.pendulum_angle)
        assert float(batch.sample_period[i]) == message.sample_period
    scalars = decode('bifr_msgs/msg/BenchState', raw, arrays=())
    assert scalars.arrays == {}
    assert scalars.counts.tolist() == [len(m.flapping_angle) for m in messages]
    with pytest.raises(ValueError, match="no array 'speed'"):
        decode('bifr_msgs/msg/BenchState', raw, arrays=('speed',))


def test_an_empty_batch_and_uniform_rows() -> None:
    batch = decode_marker_frame([])
    assert batch.counts.size == 0 and batch.position.shape == (0, 3)
    frames = [MarkerFrame(markers=[Marker(id=k) for k in range(1, 7)]) for _ in range(3)]
    joint = decode('sensor_msgs/msg/JointState',
                   [serialize_message(JointState(name=['a'], position=[float(i)]))
                    for i in range(4)])
    assert joint.position.uniform().tolist() == [[0.0], [1.0], [2.0], [3.0]]
    assert decode_marker_frame([serialize_message(f) for f in frames]).id.tolist() == \
        [1, 2, 3, 4, 5, 6] * 3


@pytest.mark.parametrize('cut', [0, 3, 10, 30])
def test_malformed_bytes_are_one_error_naming_the_message(cut: int) -> None:
    good = serialize_message(_marker_frame(np.random.default_rng(1)))
    while len(good) <= 30:
        good = serialize_message(_marker_frame(np.random.default_rng(len(good))))
    with pytest.raises(CdrError, match=r'MarkerFrame message 1 of the batch'):
        decode_marker_frame([good, good[:cut]])
    with pytest.raises(CdrError, match='little-endian'):
        decode_wrench([b'\x00\x00\x00\x00' + good[4:]])
    with pytest.raises(CdrError, match='MarkerFrame: a message of the batch'):
        decode('bifr_msgs/msg/MarkerFrame', [good, good[:cut]])   # the small path
