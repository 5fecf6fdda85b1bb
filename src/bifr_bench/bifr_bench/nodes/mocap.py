"""mocap: the motion-capture tracker, on bifr_msgs/MarkerFrame.

Publishes ``mocap/markers``: markers 1 & 2 on the rod, 3 & 4 on a wing's leading edge,
5 & 6 fixed at the bottom (local horizon), in the tracker's own frame — rotated and offset
from the bench, so consumers must use markers 5 & 6 (docs/interfaces.md).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from bifr_msgs.msg import BenchState, Marker, MarkerFrame
from bifr_bench.config import load_model_config
from bifr_bench.ros.node_main import StartupError, run_node
from bifr_bench.ros.parameters import Parameter
from bifr_bench.ros.qos import SENSOR_QOS
from bifr_bench.ros.sensor_node import SensorNode
from bifr_bench.sensors.mocap import MARKER_IDS, MocapModel, MocapSettings
from bifr_bench.sensors.sampling import TruthSampler
from bifr_bench.sources.lab_files import read_mocap

_DEFAULTS = MocapSettings()
PARAMETERS = [
    Parameter('rate', _DEFAULTS.rate, 'frame rate, Hz', minimum=1.0, maximum=2000.0),
    Parameter('noise', _DEFAULTS.noise, 'standard deviation of each coordinate, m',
              minimum=0.0, maximum=0.01),
    Parameter('dropout_rate', _DEFAULTS.dropout_rate, 'occlusions per second per marker',
              minimum=0.0, maximum=100.0),
    Parameter('dropout_duration', _DEFAULTS.dropout_duration, 'length of an occlusion, s',
              minimum=1e-3, maximum=10.0),
    Parameter('rod_marker_distances', list(_DEFAULTS.rod_marker_distances),
              'distances of markers 1 and 2 from the hinge along the rod, m (s1 < s2)',
              minimum=0.0, maximum=10.0, length=2),
    Parameter('wing_root_offset', _DEFAULTS.wing_root_offset,
              'lateral offset of the wing root from the rod end, m', minimum=-1.0, maximum=1.0),
    Parameter('wing_marker_distances', list(_DEFAULTS.wing_marker_distances),
              'distances of markers 3 and 4 from the wing root along the leading edge, m '
              '(r3 < r4)', minimum=0.0, maximum=2.0, length=2),
    Parameter('horizon_markers', [c for p in _DEFAULTS.horizon_markers for c in p],
              'bench-frame positions of markers 5 and 6, x5 y5 z5 x6 y6 z6, m',
              minimum=-10.0, maximum=10.0, length=6),
    Parameter('tracker_rpy_deg', [float(np.rad2deg(a)) for a in _DEFAULTS.tracker_rpy],
              'roll, pitch, yaw of the bench frame in the tracker frame, degrees',
              minimum=-360.0, maximum=360.0, length=3),
    Parameter('tracker_offset', list(_DEFAULTS.tracker_offset),
              'position of the hinge in the tracker frame, m', minimum=-100.0, maximum=100.0,
              length=3),
    Parameter('frame_id', 'mocap', 'the tracker\'s frame'),
]


class MocapNode(SensorNode):
    """The tracker, simulated from the bench state or replayed from an export."""

    def __init__(self) -> None:
        super().__init__('mocap', PARAMETERS)

    def setup_sensor(self) -> None:
        s = self.settings
        try:
            settings = MocapSettings(
                rate=s['rate'], noise=s['noise'], dropout_rate=s['dropout_rate'],
                dropout_duration=s['dropout_duration'],
                rod_marker_distances=tuple(s['rod_marker_distances']),
                wing_root_offset=s['wing_root_offset'],
                wing_marker_distances=tuple(s['wing_marker_distances']),
                horizon_markers=tuple(map(tuple, np.reshape(s['horizon_markers'], (-1, 3)))),
                tracker_rpy=tuple(np.deg2rad(s['tracker_rpy_deg'])),
                tracker_offset=tuple(s['tracker_offset']))
        except ValueError as error:
            raise StartupError(str(error)) from error
        rod_length = load_model_config(self.config_path).bench.rod_length
        self.model = MocapModel(settings, rod_length, seed=s['seed'])
        self.sampler = TruthSampler(settings.rate)
        self.publisher = self.create_publisher(MarkerFrame, 'mocap/markers', SENSOR_QOS)
        self.occluded = np.zeros(6, dtype=int)

    def _publish(self, stamps: np.ndarray, positions: np.ndarray, visible: np.ndarray) -> int:
        self.occluded += np.count_nonzero(~visible, axis=0)
        for stamp, frame_positions, frame_visible in zip(stamps, positions, visible):
            message = MarkerFrame()
            message.header.stamp = self.stamp(float(stamp))
            message.header.frame_id = self.settings['frame_id']
            markers = []
            for marker_id, position, seen in zip(MARKER_IDS, frame_positions, frame_visible):
                marker = Marker(id=int(marker_id), visible=bool(seen))
                marker.position.x, marker.position.y, marker.position.z = map(float, position)
                markers.append(marker)
            message.markers = markers
            self.publisher.publish(message)
        return len(stamps)

    def publish_truth(self, times: np.ndarray, state: BenchState) -> int:
        # The markers ride with the robot's mount deflection q (0 on a rigid mount).
        deflection = (state.mount_deflection if len(state.mount_deflection) == len(times)
                      else np.zeros(len(times)))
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
        return {f'occluded_frames_marker_{i}': int(n) for i, n in zip(MARKER_IDS, self.occluded)}


def main(args: list[str] | None = None) -> int:
    return run_node(MocapNode, args)


if __name__ == '__main__':
    raise SystemExit(main())
