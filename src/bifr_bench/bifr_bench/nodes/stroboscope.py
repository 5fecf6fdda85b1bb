"""stroboscope: the flapping frequency as the stroboscope reads it, on
bifr_msgs/StroboscopeFrequency (``stroboscope/frequency``, 2 Hz by default).

Sources besides the virtual bench and a file: ``manual`` (the operator enters the display's
reading with ``bifr strobe 6.02``, the service ``stroboscope/enter_reading``) and ``serial``
(a stroboscope or tachometer with a serial output); docs/instruments.md."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from bifr_bench.parameters import parameters_of
from bifr_bench.ros.node_main import run_node
from bifr_bench.ros.qos import SENSOR_QOS
from bifr_bench.ros.sensor_node import SensorNode, TruthState
from bifr_bench.sensors.sampling import TruthSampler
from bifr_bench.sensors.stroboscope import StroboscopeSettings, read_frequency
from bifr_bench.sources.lab_files import read_stroboscope
from bifr_bench.sources.manual_reading import ManualReading
from bifr_bench.sources.serial_lines import SerialStroboscopeSettings
from bifr_bench.sources.serial_link import SerialInstrument
from bifr_bench.topics import STROBOSCOPE_ENTER_READING, STROBOSCOPE_FREQUENCY
from bifr_msgs.msg import StroboscopeFrequency
from bifr_msgs.srv import EnterStroboscopeReading

SERIAL_POLL_PERIOD = 0.02   # s; the readings carry their arrival times

# The reading's parameters are StroboscopeSettings' fields (stated once, there); the rest
# are its serial source's.
PARAMETERS = parameters_of(StroboscopeSettings) + parameters_of(SerialStroboscopeSettings,
                                                                prefix='serial_')


class StroboscopeNode(SensorNode):
    """The stroboscope, read off the virtual bench or replayed from a ``time,frequency`` file."""

    LIVE_SOURCES = ('manual', 'serial')

    # Only the scalars: f at each reading (the batch's sample count and period).
    TRUTH_ARRAYS = ()

    def __init__(self) -> None:
        self.manual: ManualReading | None = None
        self.serial: SerialInstrument | None = None
        super().__init__('stroboscope', PARAMETERS)

    def setup_live_source(self, source: str) -> None:
        if source == 'manual':
            self.manual = ManualReading(self.settings['resolution'])
            self.create_service(EnterStroboscopeReading, STROBOSCOPE_ENTER_READING,
                                self._on_enter)
            self.create_timer(1.0 / self.settings['rate'], self._on_manual_timer)
            return
        self.serial_settings = self.settings_of(SerialStroboscopeSettings, 'serial_')
        self.serial = SerialInstrument(self.serial_settings)
        self.create_timer(SERIAL_POLL_PERIOD, self._on_serial)

    def _on_enter(self, request: EnterStroboscopeReading.Request,
                  response: EnterStroboscopeReading.Response
                  ) -> EnterStroboscopeReading.Response:
        assert self.manual is not None
        try:
            response.message = self.manual.enter(request.frequency, time.time())
            response.success = True
            self.get_logger().info(f"operator's reading: {response.message}")
        except ValueError as error:
            response.success, response.message = False, str(error)
        return response

    def _on_manual_timer(self) -> None:
        assert self.manual is not None
        if self.manual.frequency is not None:
            self._published(self._publish(np.array([self.live_seconds(time.time())]),
                                          np.array([self.manual.frequency])))

    def _on_serial(self) -> None:
        assert self.serial is not None
        readings = [r for r in self.serial.readings() if r.value > 0]
        if readings:
            self._published(self._publish(
                np.array([self.live_seconds(r.stamp) for r in readings]),
                np.array([self.serial_settings.frequency(r.value) for r in readings])))

    def source_problem(self) -> str:
        return self.serial.problem() if self.serial is not None else ''

    def extra_status(self) -> dict[str, object]:
        if self.manual is not None:
            m = self.manual
            return {'manual_entries': m.entries,
                    'manual_frequency_hz': m.frequency if m.frequency else 'none entered yet',
                    'manual_entered_age_s': (time.time() - m.entered_at) if m.entered_at
                    else 'none entered yet'}
        return self.serial.status() if self.serial is not None else {}

    def destroy_node(self) -> None:
        if self.serial is not None:
            self.serial.close()
        super().destroy_node()

    def truth_poll_period(self) -> float:
        """A reading at most 0.1 s (or one reading period) late: the ground truth is taken
        ten times a second at the default 2 Hz, not at its 100 messages a second."""
        return min(0.1, 1.0 / self.settings['rate'])

    def setup_sensor(self) -> None:
        reading = self.settings_of(StroboscopeSettings)
        self.sampler = TruthSampler(reading.rate)
        self.publisher = self.create_publisher(StroboscopeFrequency, STROBOSCOPE_FREQUENCY,
                                               SENSOR_QOS)

    def _publish(self, stamps: np.ndarray, frequencies: np.ndarray) -> int:
        resolution = self.settings['resolution']
        for stamp, frequency in zip(stamps, frequencies, strict=True):
            message = StroboscopeFrequency(
                frequency=read_frequency(float(frequency), resolution), resolution=resolution)
            message.header.stamp = self.stamp(float(stamp))
            self.publisher.publish(message)
        return len(stamps)

    def publish_truth(self, times: np.ndarray, state: TruthState) -> int:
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
