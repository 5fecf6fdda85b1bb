"""pendulum: the hinge encoder of the oscillatory test, on sensor_msgs/JointState.

Publishes ``pendulum/joint_states``: joint ``pendulum_hinge``, position γ (rad) quantized to
the encoder's counts. Sources: the virtual bench, a file, a serial encoder
(``source:=serial``, docs/instruments.md).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from sensor_msgs.msg import JointState

from bifr_bench.parameters import parameters_of
from bifr_bench.ros.node_main import StartupError, run_node
from bifr_bench.ros.parameters import Parameter
from bifr_bench.ros.qos import SENSOR_QOS
from bifr_bench.ros.sensor_node import SensorNode, TruthState
from bifr_bench.sensors.encoder import EncoderSettings, quantize_angle
from bifr_bench.sensors.sampling import TruthSampler
from bifr_bench.sources.daqmx_acquisition import DaqmxEncoderSettings
from bifr_bench.sources.lab_files import read_encoder
from bifr_bench.sources.serial_lines import SerialEncoderSettings, encoder_angle
from bifr_bench.sources.serial_link import SerialInstrument
from bifr_bench.topics import PENDULUM_JOINT, PENDULUM_JOINT_STATES

# How often the serial reader's chunks are taken, s (they carry their arrival times).
SERIAL_POLL_PERIOD = 0.005

# The encoder's parameters are EncoderSettings' fields (stated once, there); the rest are
# the node's own and its live sources'.
PARAMETERS = parameters_of(EncoderSettings) + [
    Parameter('joint_name', PENDULUM_JOINT, 'name of the joint in the JointState'),
] + parameters_of(SerialEncoderSettings, prefix='serial_') + parameters_of(
    DaqmxEncoderSettings, prefix='daqmx_')


class PendulumNode(SensorNode):
    """The hinge encoder, simulated from the pendulum angle or replayed from a file."""

    LIVE_SOURCES = ('serial', 'daqmx')
    TRUTH_ARRAYS = ('pendulum_angle',)

    def __init__(self) -> None:
        self.serial: SerialInstrument | None = None
        super().__init__('pendulum', PARAMETERS)

    def setup_live_source(self, source: str) -> None:
        if source == 'daqmx':
            self._setup_daqmx()
            return
        self.serial_settings = self.settings_of(SerialEncoderSettings, 'serial_')
        self.serial = SerialInstrument(self.serial_settings)
        self.create_timer(SERIAL_POLL_PERIOD, self._on_serial)

    def _on_serial(self) -> None:
        assert self.serial is not None
        readings = self.serial.readings()
        if readings:
            cpr = self.settings['counts_per_revolution']
            self._published(self._publish(
                np.array([self.live_seconds(r.stamp) for r in readings]),
                np.array([encoder_angle(r.value, self.serial_settings, cpr)
                          for r in readings])))

    def _setup_daqmx(self) -> None:
        from bifr_bench.sources.daqmx_adapter import (
            DaqmxUnavailable,
            check_driver,
            encoder_pulses,
            encoder_reader,
        )

        settings = self.settings_of(DaqmxEncoderSettings, 'daqmx_')
        cpr = self.settings['counts_per_revolution']
        try:
            encoder_pulses(settings, cpr)
            check_driver()
        except (ValueError, DaqmxUnavailable) as error:
            raise StartupError(str(error)) from error
        self.read_daqmx(encoder_reader(settings, self.settings['rate'], cpr),
                        settings.max_clock_drift, SERIAL_POLL_PERIOD, self._publish)

    def source_problem(self) -> str:
        if self.serial is not None:
            return self.serial.problem()
        return super().source_problem()   # the NI-DAQmx task's, if that is the source

    def extra_status(self) -> dict[str, object]:
        if self.serial is not None:
            return self.serial.status()
        return super().extra_status()

    def destroy_node(self) -> None:
        if self.serial is not None:
            self.serial.close()
        super().destroy_node()

    def setup_sensor(self) -> None:
        encoder = self.settings_of(EncoderSettings)
        self.sampler = TruthSampler(encoder.rate)
        self.publisher = self.create_publisher(JointState, PENDULUM_JOINT_STATES, SENSOR_QOS)

    def _publish(self, stamps: np.ndarray, angles: np.ndarray) -> int:
        name = [self.settings['joint_name']]
        for stamp, angle in zip(stamps, angles, strict=True):
            message = JointState(name=name, position=[float(angle)])
            message.header.stamp = self.stamp(float(stamp))
            self.publisher.publish(message)
        return len(stamps)

    def publish_truth(self, times: np.ndarray, state: TruthState) -> int:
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
