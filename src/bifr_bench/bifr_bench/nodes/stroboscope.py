"""stroboscope: the flapping frequency as the stroboscope reads it, on
bifr_msgs/StroboscopeFrequency (``stroboscope/frequency``, 2 Hz by default)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from bifr_bench.ros.node_main import run_node
from bifr_bench.ros.parameters import Parameter
from bifr_bench.ros.qos import SENSOR_QOS
from bifr_bench.ros.sensor_node import SensorNode
from bifr_bench.sensors.sampling import TruthSampler
from bifr_bench.sensors.stroboscope import read_frequency
from bifr_bench.sources.lab_files import read_stroboscope
from bifr_msgs.msg import BenchState, StroboscopeFrequency

PARAMETERS = [
    Parameter('rate', 2.0, 'reading rate, Hz', minimum=0.01, maximum=100.0),
    Parameter('resolution', 0.01, 'resolution of the display, Hz', minimum=1e-6, maximum=10.0),
]


class StroboscopeNode(SensorNode):
    """The stroboscope, read off the virtual bench or replayed from a ``time,frequency`` file."""

    def __init__(self) -> None:
        super().__init__('stroboscope', PARAMETERS)

    def setup_sensor(self) -> None:
        self.sampler = TruthSampler(self.settings['rate'])
        self.publisher = self.create_publisher(StroboscopeFrequency, 'stroboscope/frequency',
                                               SENSOR_QOS)

    def _publish(self, stamps: np.ndarray, frequencies: np.ndarray) -> int:
        resolution = self.settings['resolution']
        for stamp, frequency in zip(stamps, frequencies, strict=True):
            message = StroboscopeFrequency(
                frequency=read_frequency(float(frequency), resolution), resolution=resolution)
            message.header.stamp = self.stamp(float(stamp))
            self.publisher.publish(message)
        return len(stamps)

    def publish_truth(self, times: np.ndarray, state: BenchState) -> int:
        stamps, _ = self.sampler.sample(times, np.zeros(len(times)))
        # The stroboscope is tuned to the robot's frequency at the reading's instant.
        return self._publish(stamps, np.full(len(stamps), state.flapping_frequency))

    def load_file(self, path: Path) -> np.ndarray:
        times, self._file_frequency = read_stroboscope(path)
        return times

    def publish_replayed(self, indices: range, stamps: np.ndarray) -> int:
        frequencies = self._file_frequency[indices.start:indices.stop]
        return self._publish(*self.valid_samples(
            stamps, frequencies, np.isfinite(frequencies) & (frequencies > 0)))


def main(args: list[str] | None = None) -> int:
    return run_node(StroboscopeNode, args)


if __name__ == '__main__':
    raise SystemExit(main())
