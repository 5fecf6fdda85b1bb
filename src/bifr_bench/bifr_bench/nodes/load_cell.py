"""load_cell: the uni-axial load cell of the fixed test, on geometry_msgs/WrenchStamped.

Publishes ``load_cell/wrench`` (thrust along the cell's axis in ``wrench.force.x``, N) and
offers ``load_cell/tare`` (std_srvs/Trigger): the mean of the last ``tare_window`` seconds
of readings becomes the zero; ``load_cell/read_zero`` (std_srvs/Trigger) reads the zero the
same way without applying it (the check after the run: the drift). Every zero read is
published on ``load_cell/zero`` (bifr_msgs/LoadCellZero), so that it is in the bag and the
estimator corrects the run for the drift between the zero before and the zero after.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from geometry_msgs.msg import WrenchStamped
from std_srvs.srv import Trigger

from bifr_bench.parameters import parameters_of
from bifr_bench.ros.node_main import StartupError, run_node
from bifr_bench.ros.parameters import Parameter
from bifr_bench.ros.qos import SENSOR_QOS
from bifr_bench.ros.sensor_node import SensorNode, TruthState
from bifr_bench.sensors.load_cell import LoadCellModel, LoadCellSettings, Tare
from bifr_bench.sensors.sampling import TruthSampler
from bifr_bench.sources.daqmx_acquisition import DaqmxLoadCellSettings
from bifr_bench.sources.lab_files import read_load_cell
from bifr_bench.topics import (
    LOAD_CELL_READ_ZERO,
    LOAD_CELL_TARE,
    LOAD_CELL_WRENCH,
    LOAD_CELL_ZERO,
)
from bifr_msgs.msg import LoadCellZero

DAQMX_POLL_PERIOD = 0.01   # s; the blocks carry their sample-clock stamps

# The chain's parameters are LoadCellSettings' fields (their defaults, units and ranges stated
# once, there); the rest are the node's own.
PARAMETERS = parameters_of(LoadCellSettings) + [
    Parameter('tare_window', 1.0, 'length of the average each zero takes (tare, read_zero), s',
              minimum=1e-3, maximum=3600.0),
    Parameter('auto_tare', True, 'with source "sim": tare once by itself from the readings '
              "taken while the virtual bench's motor is still off (as an operator would)"),
    Parameter('frame_id', 'load_cell', "frame of the wrench (x: the cell's axis)"),
] + parameters_of(DaqmxLoadCellSettings, prefix='daqmx_')


class LoadCellNode(SensorNode):
    """The load cell, simulated from the mount force or replayed from a LabVIEW file."""

    LIVE_SOURCES = ('daqmx',)
    TRUTH_ARRAYS = ('mount_force',)

    def __init__(self) -> None:
        super().__init__('load_cell', PARAMETERS)

    def setup_live_source(self, source: str) -> None:
        from bifr_bench.sources.daqmx_adapter import (
            DaqmxUnavailable,
            check_driver,
            load_cell_reader,
        )

        self.daqmx_settings = self.settings_of(DaqmxLoadCellSettings, 'daqmx_')
        try:
            self.driver_version = check_driver()
        except DaqmxUnavailable as error:
            raise StartupError(str(error)) from error
        self.read_daqmx(load_cell_reader(self.daqmx_settings, self.settings['rate']),
                        self.daqmx_settings.max_clock_drift, DAQMX_POLL_PERIOD,
                        lambda stamps, raw: self._publish(stamps, self.daqmx_settings.force(raw)))

    def setup_sensor(self) -> None:
        s = self.settings
        sensor = self.settings_of(LoadCellSettings)
        self.model = LoadCellModel(sensor, seed=s['seed'])
        self.sampler = TruthSampler(sensor.rate)
        self.tare_window = max(1, int(round(s['tare_window'] * sensor.rate)))
        self.tare = Tare(self.tare_window)
        self.rest_readings = 0
        self.tared = False
        self.publisher = self.create_publisher(WrenchStamped, LOAD_CELL_WRENCH, SENSOR_QOS)
        self.zero_publisher = self.create_publisher(LoadCellZero, LOAD_CELL_ZERO, 10)
        self.create_service(Trigger, LOAD_CELL_TARE, self._on_tare)
        self.create_service(Trigger, LOAD_CELL_READ_ZERO, self._on_read_zero)

    def _publish(self, stamps: np.ndarray, readings: np.ndarray) -> int:
        self.tare.add(readings, stamps)
        for stamp, force in zip(stamps, self.tare.apply(readings), strict=True):
            message = WrenchStamped()
            message.header.stamp = self.stamp(float(stamp))
            message.header.frame_id = self.settings['frame_id']
            message.wrench.force.x = float(force)
            self.publisher.publish(message)
        return len(stamps)

    def publish_truth(self, times: np.ndarray, state: TruthState) -> int:
        stamps, values = self.sampler.sample(times, np.asarray(state.mount_force))
        readings = self.model.read(stamps, values[:, 0])
        motor_off = state.flapping_frequency == 0.0
        if self.settings['auto_tare'] and not self.tared and not motor_off:
            # The motor started: zero with the rest readings there are, if enough.
            self._auto_tare(enough=self.rest_readings >= max(1, self.tare_window // 10))
        count = self._publish(stamps, readings)
        if self.settings['auto_tare'] and not self.tared and motor_off:
            self.rest_readings += len(readings)
            if self.rest_readings >= self.tare_window:
                self._auto_tare(enough=True)
        return count

    def _auto_tare(self, enough: bool) -> None:
        self.tared = True
        if enough:
            self._read_zero(apply=True)
            self.get_logger().info(f'auto tare: zero set to {self.tare.offset:.6g} N')
        else:
            self.get_logger().warning(
                'auto tare skipped: the motor was already running when the load cell started; '
                'call the load_cell/tare service with the motor off')

    def load_file(self, path: Path) -> np.ndarray:
        times, self._file_force = read_load_cell(path)
        return times

    def publish_replayed(self, indices: range, stamps: np.ndarray) -> int:
        return self._publish(*self.valid_samples(
            stamps, self._file_force[indices.start:indices.stop]))

    def _read_zero(self, apply: bool) -> LoadCellZero:
        """Read the zero from the last readings, apply it if asked, publish it."""
        zero, uncertainty, middle, count = self.tare.read()
        if apply:
            self.tare.offset = zero
        message = LoadCellZero(zero=zero, zero_standard_uncertainty=uncertainty,
                               published_zero=self.tare.offset,
                               residual=zero - self.tare.offset,
                               window=count / self.settings['rate'],
                               sample_count=count, applied=apply)
        message.header.stamp = self.stamp(middle)
        message.header.frame_id = self.settings['frame_id']
        self.zero_publisher.publish(message)
        return message

    def _on_tare(self, request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:
        return self._answer(response, apply=True)

    def _on_read_zero(self, request: Trigger.Request,
                      response: Trigger.Response) -> Trigger.Response:
        return self._answer(response, apply=False)

    def _answer(self, response: Trigger.Response, apply: bool) -> Trigger.Response:
        try:
            zero = self._read_zero(apply)
        except RuntimeError as error:
            response.success, response.message = False, str(error)
            return response
        self.tared = self.tared or apply
        response.success = True
        response.message = (f'{"zero set to" if apply else "zero read:"} {zero.zero:.6g} N ± '
                            f'{zero.zero_standard_uncertainty:.2g} N (mean of the last '
                            f'{zero.sample_count} readings; residual {zero.residual:.3g} N)')
        self.get_logger().info(response.message)
        return response

    def extra_status(self) -> dict[str, object]:
        return {'tare_offset_n': self.tare.offset, **super().extra_status()}


def main(args: list[str] | None = None) -> int:
    return run_node(LoadCellNode, args)


if __name__ == '__main__':
    raise SystemExit(main())
