"""pendulum: the hinge encoder of the oscillatory test, on sensor_msgs/JointState.

Publishes ``pendulum/joint_states``: joint ``pendulum_hinge``, position γ (rad) quantized to
the encoder's counts.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from sensor_msgs.msg import JointState

from bifr_bench.ros.node_main import run_node
from bifr_bench.ros.parameters import Parameter
from bifr_bench.ros.qos import SENSOR_QOS
from bifr_bench.ros.sensor_node import SensorNode
from bifr_bench.sensors.encoder import quantize_angle
from bifr_bench.sensors.sampling import TruthSampler
from bifr_bench.sources.lab_files import read_encoder
from bifr_msgs.msg import BenchState

PARAMETERS = [
    Parameter('rate', 1000.0, 'encoder sampling rate, Hz', minimum=1.0, maximum=20000.0),
    Parameter('counts_per_revolution', 65536, 'encoder resolution, counts per turn',
              minimum=1, maximum=2**31 - 1),
    Parameter('joint_name', 'pendulum_hinge', 'name of the joint in the JointState'),
]


class PendulumNode(SensorNode):
    """The hinge encoder, simulated from the pendulum angle or replayed from a file."""

    def __init__(self) -> None:
        super().__init__('pendulum', PARAMETERS)

    def setup_sensor(self) -> None:
        self.sampler = TruthSampler(self.settings['rate'])
        self.publisher = self.create_publisher(JointState, 'pendulum/joint_states', SENSOR_QOS)

    def _publish(self, stamps: np.ndarray, angles: np.ndarray) -> int:
        name = [self.settings['joint_name']]
        for stamp, angle in zip(stamps, angles, strict=True):
            message = JointState(name=name, position=[float(angle)])
            message.header.stamp = self.stamp(float(stamp))
            self.publisher.publish(message)
        return len(stamps)

    def publish_truth(self, times: np.ndarray, state: BenchState) -> int:
        stamps, values = self.sampler.sample(times, np.asarray(state.pendulum_angle))
        return self._publish(stamps, quantize_angle(values[:, 0],
                                                    self.settings['counts_per_revolution']))

    def load_file(self, path: Path) -> np.ndarray:
        times, self._file_angle = read_encoder(path)
        return times

    def publish_replayed(self, indices: range, stamps: np.ndarray) -> int:
        return self._publish(*self.valid_samples(
            stamps, self._file_angle[indices.start:indices.stop]))


def main(args: list[str] | None = None) -> int:
    return run_node(PendulumNode, args)


if __name__ == '__main__':
    raise SystemExit(main())
