"""Between the estimator core and ROS: messages in, messages out, the same live and offline.

The estimator node and the offline path (a bag read back) both call these functions, so
that the same messages give the same numbers. Stamps become float seconds since an origin
in integer nanoseconds: the start of the hour of the first stamp seen, so that a live run
and its recording, replayed, share the origin.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from bifr_model.config import BenchModelConfig
from bifr_model.normalization import thrust_coefficient
from geometry_msgs.msg import WrenchStamped
from sensor_msgs.msg import JointState

from bifr_msgs.msg import CycleKinematics, MarkerFrame, MeanThrust, StroboscopeFrequency
from bifr_msgs.msg import VibrationVelocity
from bifr_bench.estimation import Cycle, DeltaVBatch, Estimator, EstimatorSettings
from bifr_bench.estimation import MeanThrustEstimate
from bifr_bench.ros.time import to_nanoseconds, to_stamp

_HOUR_NS = 3600 * 1_000_000_000

# The topics the estimator reads, relative to its namespace, and their types.
INPUT_TOPICS = {
    'load_cell/wrench': WrenchStamped,
    'pendulum/joint_states': JointState,
    'mocap/markers': MarkerFrame,
    'stroboscope/frequency': StroboscopeFrequency,
}
OUTPUT_TOPICS = {
    'estimator/delta_v': VibrationVelocity,
    'estimator/cycles': CycleKinematics,
    'estimator/mean_thrust': MeanThrust,
}


def estimator_settings(config: BenchModelConfig, setup: str, **method: Any
                       ) -> EstimatorSettings:
    """The estimator's settings for a robot on its bench.

    Args:
        config: robot and bench (bifr_model configuration).
        setup: ``'fixed'`` or ``'oscillatory'``.
        method: method parameters of :class:`EstimatorSettings` (window sizes, ...).
    """
    robot, bench = config.robot, config.bench

    def normalize(thrust: float, frequency: float) -> float:
        return float(thrust_coefficient(thrust, robot, bench.air_density, frequency))

    return EstimatorSettings(
        setup=setup, robot_model=robot.model, rod_length=bench.rod_length,
        robot_mass=robot.mass, rod_mass=bench.rod_mass, gravity=bench.gravity,
        thrust_coefficient=normalize, **method)


class EstimatorIO:
    """Feeds an Estimator from messages and turns its output into messages.

    Args:
        estimator: the core.
        joint_name: the encoder's joint in the JointState messages.
    """

    def __init__(self, estimator: Estimator, joint_name: str = 'pendulum_hinge'):
        self.estimator = estimator
        self.joint_name = joint_name
        self.origin_ns: int | None = None

    def _time(self, stamp: Any) -> float:
        nanoseconds = to_nanoseconds(stamp)
        if self.origin_ns is None:
            self.origin_ns = nanoseconds - nanoseconds % _HOUR_NS
        return (nanoseconds - self.origin_ns) * 1e-9

    def feed(self, topic: str, message: Any) -> bool:
        """Give one message of an input topic (a key of INPUT_TOPICS) to the estimator.

        Returns:
            whether the estimator accepted the sample.
        """
        t = self._time(message.header.stamp)
        if topic == 'load_cell/wrench':
            return self.estimator.add_load_cell(t, message.wrench.force.x)
        if topic == 'pendulum/joint_states':
            try:
                angle = message.position[list(message.name).index(self.joint_name)]
            except (ValueError, IndexError):
                angle = message.position[0] if len(message.position) == 1 \
                    and not message.name else float('nan')
            return self.estimator.add_encoder(t, angle)
        if topic == 'mocap/markers':
            ids = np.array([m.id for m in message.markers], dtype=int)
            positions = np.array([[m.position.x, m.position.y, m.position.z]
                                  for m in message.markers], dtype=float).reshape(-1, 3)
            visible = np.array([m.visible for m in message.markers], dtype=bool)
            return self.estimator.add_markers(t, ids, positions, visible)
        if topic == 'stroboscope/frequency':
            return self.estimator.add_stroboscope(t, message.frequency)
        raise KeyError(f'the estimator reads no topic {topic!r}')

    def seconds(self, time: Any) -> float:
        """Core time of an rclpy Time (the node's clock), s since the origin."""
        return (time.nanoseconds - (self.origin_ns or 0)) * 1e-9

    def stamp(self, seconds: float) -> Any:
        """The ROS stamp of core time ``seconds``."""
        return to_stamp(seconds, self.origin_ns or 0)

    def delta_v_message(self, batch: DeltaVBatch) -> VibrationVelocity:
        """The VibrationVelocity message of a Δv batch."""
        message = VibrationVelocity(latency=batch.latency)
        message.header.stamp = self.stamp(float(batch.time[0]))
        message.time_offset = (batch.time - batch.time[0]).tolist()
        message.pendulum_angle = batch.pendulum_angle.tolist()
        message.delta_v = batch.delta_v.tolist()
        return message

    def cycle_message(self, cycle: Cycle) -> CycleKinematics:
        """The CycleKinematics message of a cycle."""
        message = CycleKinematics(
            setup=cycle.setup, robot_model=cycle.robot_model, cycle_index=cycle.index,
            steady=cycle.steady, period=cycle.period,
            mean_pendulum_angle=cycle.mean_pendulum_angle, mean_thrust=cycle.mean_thrust,
            phase=cycle.phase.tolist(), flapping_angle=cycle.flapping_angle.tolist(),
            flapping_rate=cycle.flapping_rate.tolist(), delta_v=cycle.delta_v.tolist(),
            thrust=cycle.thrust.tolist())
        message.header.stamp = self.stamp(cycle.start_time)
        return message

    def mean_thrust_message(self, mean: MeanThrustEstimate) -> MeanThrust:
        """The MeanThrust message of a running estimate."""
        message = MeanThrust(
            setup=mean.setup, robot_model=mean.robot_model,
            flapping_frequency=mean.flapping_frequency,
            stroboscope_frequency=mean.stroboscope_frequency, thrust=mean.thrust,
            thrust_standard_error=mean.thrust_standard_error,
            thrust_coefficient=mean.thrust_coefficient,
            thrust_coefficient_standard_error=mean.thrust_coefficient_standard_error,
            cycle_count=mean.cycle_count, last_cycle_index=mean.last_cycle_index,
            mean_pendulum_angle=mean.mean_pendulum_angle)
        message.header.stamp = self.stamp(mean.stamp)
        return message
