"""truth_states: what a sensor node makes of the raw ground truth it takes from bench_sim."""

from __future__ import annotations

import numpy as np
import pytest
from rclpy.serialization import serialize_message

from bifr_bench.message_batches import CdrError
from bifr_bench.ros.sensor_node import truth_states
from bifr_msgs.msg import BenchState, MarkerFrame


def _state(k: int) -> BenchState:
    message = BenchState(sample_period=1e-3, flapping_frequency=6.0 + k, motor_time=0.5 * k)
    message.header.stamp.sec, message.header.stamp.nanosec = 7, 1000 * k
    message.thrust = [0.01 * k + 0.001 * i for i in range(k + 2)]
    message.delta_v = [-0.1 * i for i in range(k + 2)]
    message.pendulum_angle = [1.0] * (k + 2)
    return message


def test_each_message_gives_its_own_samples_of_the_arrays_asked_for() -> None:
    messages = [_state(k) for k in range(3)]
    states = truth_states([serialize_message(m) for m in messages], ('thrust', 'delta_v'))
    assert len(states) == len(messages)
    for state, message in zip(states, messages, strict=True):
        assert state.stamp_ns == 7_000_000_000 + message.header.stamp.nanosec
        assert state.flapping_frequency == message.flapping_frequency
        assert state.motor_time == message.motor_time
        assert state.sample_period == message.sample_period
        np.testing.assert_array_equal(state.thrust, message.thrust)
        np.testing.assert_array_equal(state.delta_v, message.delta_v)
        with pytest.raises(AttributeError, match='TRUTH_ARRAYS'):
            _ = state.pendulum_angle   # not asked for: not decoded


def test_a_message_of_another_type_is_refused() -> None:
    with pytest.raises(CdrError):
        truth_states([serialize_message(MarkerFrame())], ('thrust',))
