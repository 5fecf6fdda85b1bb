"""mocap: the motion-capture tracker, on bifr_msgs/MarkerFrame.

Publishes ``mocap/markers``: markers 1 & 2 on the rod, 3 & 4 on a wing's leading edge,
5 & 6 fixed at the bottom (local horizon), in the tracker's own frame — rotated and offset
from the bench, so consumers must use markers 5 & 6 (docs/interfaces.md).
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from bifr_bench.config import load_model_config
from bifr_bench.errors import StartupError
from bifr_bench.parameters import parameters_of
from bifr_bench.ros.node_main import run_node
from bifr_bench.ros.parameters import Parameter
from bifr_bench.ros.qos import SENSOR_QOS
from bifr_bench.ros.sensor_node import SensorNode, TruthState
from bifr_bench.sensors.mocap import MARKER_IDS, MocapModel, MocapSettings
from bifr_bench.sensors.sampling import TruthSampler
from bifr_bench.sources.lab_files import read_mocap
from bifr_bench.sources.natnet_acquisition import NatNetAcquisition, NatNetSettings
from bifr_bench.sources.natnet_link import NatNetLink
from bifr_bench.topics import MOCAP_MARKERS
from bifr_msgs.msg import Marker, MarkerFrame

# How often the NatNet sockets are read, s: the kernel stamps each datagram's arrival, so
# this only bounds the publishing delay.
NATNET_POLL_PERIOD = 0.002

# The tracker's parameters are MocapSettings' fields (stated once, there; two in another
# form: horizon_markers flattened, tracker_rpy in degrees); the rest are the node's own and
# its live source's.
PARAMETERS = parameters_of(MocapSettings) + [
    Parameter('frame_id', 'mocap', "the tracker's frame"),
] + parameters_of(NatNetSettings, prefix='natnet_')


class MocapNode(SensorNode):
    """The tracker, simulated from the bench state, replayed from an export, or live over
    NatNet."""

    LIVE_SOURCES = ('natnet',)

    TRUTH_ARRAYS = ('pendulum_angle', 'flapping_angle', 'mount_deflection')

    def __init__(self) -> None:
        self.acquisition: NatNetAcquisition | None = None
        self.link: NatNetLink | None = None
        super().__init__('mocap', PARAMETERS)

    def setup_live_source(self, source: str) -> None:
        settings = self.settings_of(NatNetSettings, 'natnet_')
        self.acquisition = NatNetAcquisition(settings)
        try:
            self.link = NatNetLink(settings)
        except OSError as error:
            raise StartupError(f'natnet: cannot open the sockets on {settings.local_address} '
                               f'(natnet_local_address; {error.strerror})') from error
        self._reported = (0, 0)
        self.create_timer(NATNET_POLL_PERIOD, self._on_natnet)

    def _on_natnet(self) -> None:
        assert self.link is not None and self.acquisition is not None
        self.link.request(time.monotonic())
        samples = [s for data, arrival in self.link.receive()
                   if (s := self.acquisition.receive(data, arrival)) is not None]
        if samples:
            self._published(self._publish(
                np.array([self.live_seconds(s.stamp) for s in samples]),
                np.array([s.positions for s in samples]),
                np.array([s.visible for s in samples])))

    def source_problem(self) -> str:
        if self.acquisition is None:
            return ''
        a = self.acquisition
        now = (a.malformed, a.dropped_frames)
        new_malformed, new_dropped = now[0] - self._reported[0], now[1] - self._reported[1]
        self._reported = now
        problems = []
        if new_malformed:
            problems.append(f'{new_malformed} malformed NatNet packets (last: {a.last_error})')
        if new_dropped:
            problems.append(f'{new_dropped} frames lost (frame numbers skipped)')
        return '; '.join(problems)

    def destroy_node(self) -> None:
        if self.link is not None:
            self.link.close()
        super().destroy_node()

    def setup_sensor(self) -> None:
        s = self.settings
        settings = self.settings_of(MocapSettings)
        rod_length = load_model_config(self.config_path).bench.rod_length
        self.model = MocapModel(settings, rod_length, seed=s['seed'])
        self.sampler = TruthSampler(settings.rate)
        self.publisher = self.create_publisher(MarkerFrame, MOCAP_MARKERS, SENSOR_QOS)
        self.occluded = np.zeros(6, dtype=int)

    def _publish(self, stamps: np.ndarray, positions: np.ndarray, visible: np.ndarray) -> int:
        self.occluded += np.count_nonzero(~visible, axis=0)
        for stamp, frame_positions, frame_visible in zip(stamps, positions, visible, strict=True):
            message = MarkerFrame()
            message.header.stamp = self.stamp(float(stamp))
            message.header.frame_id = self.settings['frame_id']
            markers = []
            for marker_id, position, seen in zip(MARKER_IDS, frame_positions, frame_visible,
                                                 strict=True):
                marker = Marker(id=int(marker_id), visible=bool(seen))
                marker.position.x, marker.position.y, marker.position.z = map(float, position)
                markers.append(marker)
            message.markers = markers
            self.publisher.publish(message)
        return len(stamps)

    def publish_truth(self, times: np.ndarray, state: TruthState) -> int:
        # The markers ride with the robot's mount deflection q (0 on a rigid mount).
        deflection = state.arrays['mount_deflection']
        stamps, values = self.sampler.sample(
            times, np.column_stack([state.pendulum_angle, state.flapping_angle, deflection]))
        positions, visible = self.model.frames(stamps, values[:, 0], values[:, 1],
                                               values[:, 2])
        return self._publish(stamps, positions, visible)

    def load_file(self, path: Path) -> np.ndarray:
        times, self._file_positions, self._file_visible = read_mocap(path)
        return times

    def publish_replayed(self, indices: range, stamps: np.ndarray) -> int:
        frames = slice(indices.start, indices.stop)
        return self._publish(stamps, self._file_positions[frames], self._file_visible[frames])

    def extra_status(self) -> dict[str, object]:
        values: dict[str, object] = {f'occluded_frames_marker_{i}': int(n)
                                     for i, n in zip(MARKER_IDS, self.occluded, strict=True)}
        a = self.acquisition
        if a is not None:
            server = a.server
            values.update({
                'natnet_server': (f'{server.application} NatNet '
                                  f'{".".join(map(str, server.natnet_version))}'
                                  if server else 'no NAT_SERVERINFO yet'),
                'natnet_version_parsed': f'{a.version[0]}.{a.version[1]}',
                'natnet_frames': a.frames, 'natnet_malformed_packets': a.malformed,
                'natnet_lost_frames': a.dropped_frames, 'natnet_gaps': a.gaps,
                'natnet_latency_s': a.last_latency,
                'natnet_latency_corrected': a.clock_frequency > 0})
        return values


def main(args: list[str] | None = None) -> int:
    return run_node(MocapNode, args)


if __name__ == '__main__':
    raise SystemExit(main())
