"""Between the estimator core and ROS: messages in, messages out, the same live and offline.

The estimator node and the offline path (a bag read back) both call these functions, so
that the same messages give the same numbers. Stamps become float seconds since an origin
in integer nanoseconds: the start of the hour of the first stamp seen, so that a live run
and its recording, replayed, share the origin.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
from bifr_model.config import BenchModelConfig
from bifr_model.mount import mount_mechanics
from bifr_model.normalization import thrust_coefficient
from geometry_msgs.msg import WrenchStamped
from sensor_msgs.msg import JointState

from bifr_bench.estimation import (
    Cycle,
    DeltaVBatch,
    Estimator,
    EstimatorSettings,
    MeanThrustEstimate,
)
from bifr_bench.estimation.intake import MARKER_COUNT, marker_frame
from bifr_bench.estimation.markers import MARKER_IDS
from bifr_bench.message_batches import JointStateBatch, MarkerFrameBatch
from bifr_bench.ros.time import to_nanoseconds, to_stamp
from bifr_bench.topics import (
    ESTIMATOR_CYCLES,
    ESTIMATOR_DELTA_V,
    ESTIMATOR_MEAN_THRUST,
    LOAD_CELL_WRENCH,
    LOAD_CELL_ZERO,
    MOCAP_MARKERS,
    PENDULUM_JOINT,
    PENDULUM_JOINT_STATES,
    STROBOSCOPE_FREQUENCY,
)
from bifr_msgs.msg import (
    CycleKinematics,
    LoadCellZero,
    MarkerFrame,
    MeanThrust,
    StroboscopeFrequency,
    VibrationVelocity,
)

_HOUR_NS = 3600 * 1_000_000_000

# What feeds rows [start, stop) of a decoded batch at their core times (s, (stop − start,)):
# -> accepted, per row.
BatchFeeder = Callable[[int, int, np.ndarray], np.ndarray]

# The topics the estimator reads, relative to its namespace, and their types.
INPUT_TOPICS = {
    LOAD_CELL_WRENCH: WrenchStamped,
    PENDULUM_JOINT_STATES: JointState,
    MOCAP_MARKERS: MarkerFrame,
    STROBOSCOPE_FREQUENCY: StroboscopeFrequency,
    LOAD_CELL_ZERO: LoadCellZero,
}
# The order in which the samples of one poll are fed: the stroboscope first (a cycle that
# closes on the others' samples reads the stroboscope at its end), a zero at the end (it
# completes the tare protocol of the cycles closed before it).
FEED_ORDER = (STROBOSCOPE_FREQUENCY, PENDULUM_JOINT_STATES, LOAD_CELL_WRENCH, MOCAP_MARKERS,
              LOAD_CELL_ZERO)
OUTPUT_TOPICS = {
    ESTIMATOR_DELTA_V: VibrationVelocity,
    ESTIMATOR_CYCLES: CycleKinematics,
    ESTIMATOR_MEAN_THRUST: MeanThrust,
}


#: The keys of a configuration file's ``uncertainty`` section (standard uncertainties).
UNCERTAINTY_KEYS = ('robot_mass', 'rod_mass', 'rod_length', 'gravity', 'pendulum_zero',
                    'air_density', 'wing_length', 'wing_area', 'flapping_amplitude_deg',
                    'load_cell_drift', 'delta_v_gain', 'delta_v_marker_gain',
                    'mount_stiffness')


def uncertainty_settings(config: BenchModelConfig, uncertainty: Mapping[str, Any],
                         counts_per_revolution: int | None = None) -> dict[str, float]:
    """The uncertainty settings of the estimator from a config file's ``uncertainty`` section.

    The geometry's terms become one relative uncertainty of the normalization
    ½ρ(2πfRΦ)²SN: √((u_ρ/ρ)² + (2u_R/R)² + (2u_φ₀/φ₀)² + (u_S/S)²) (Φ ∝ φ₀).

    Args:
        config: robot and bench.
        uncertainty: the section (keys of UNCERTAINTY_KEYS; a missing key is 0).
        counts_per_revolution: the encoder's counts (its quantization step), if known.

    Raises:
        ValueError: an unknown key or a value that is not a finite number >= 0.
    """
    unknown = sorted(set(uncertainty) - set(UNCERTAINTY_KEYS))
    if unknown:
        raise ValueError(f'uncertainty.{unknown[0]}: unknown key (allowed: '
                         f'{", ".join(UNCERTAINTY_KEYS)})')
    u: dict[str, float] = {}
    for key in UNCERTAINTY_KEYS:
        value = uncertainty.get(key, 0.0)
        if isinstance(value, bool) or not isinstance(value, (int, float)) \
                or not math.isfinite(value) or value < 0:
            raise ValueError(f'uncertainty.{key} = {value!r}: must be a finite number >= 0')
        u[key] = float(value)
    robot, bench = config.robot, config.bench
    geometry = math.sqrt((u['air_density'] / bench.air_density) ** 2
                         + (2 * u['wing_length'] / robot.wing_length) ** 2
                         + (2 * math.radians(u['flapping_amplitude_deg'])
                            / robot.flapping_amplitude) ** 2
                         + (u['wing_area'] / robot.wing_area) ** 2)
    return {'robot_mass_uncertainty': u['robot_mass'], 'rod_mass_uncertainty': u['rod_mass'],
            'gravity_uncertainty': u['gravity'], 'pendulum_zero_uncertainty': u['pendulum_zero'],
            'encoder_resolution': (2 * math.pi / counts_per_revolution
                                   if counts_per_revolution else 0.0),
            'normalization_uncertainty': geometry,
            'load_cell_drift_uncertainty': u['load_cell_drift'],
            'mount_stiffness_uncertainty': u['mount_stiffness']}


def config_uncertainty(path: Any, config: BenchModelConfig) -> dict[str, float]:
    """:func:`uncertainty_settings` of a configuration file (its ``uncertainty`` section and
    the encoder's ``sensors.pendulum.counts_per_revolution``).

    Raises:
        StartupError: the file cannot be read, or a value of the section is invalid.
    """
    from bifr_bench.config import node_sections
    from bifr_bench.errors import StartupError

    pendulum, mocap, uncertainty = node_sections(path, ('sensors', 'pendulum'),
                                                 ('sensors', 'mocap'), ('uncertainty',))
    counts = pendulum.get('counts_per_revolution')
    # Marker 2's place on the rod: the robot's Δv from the markers is extrapolated from it.
    distances = mocap.get('rod_marker_distances')
    try:
        settings = uncertainty_settings(config, uncertainty, counts)
    except ValueError as error:
        raise StartupError(f'config_file {str(path)!r}: {error}') from error
    if distances is not None:
        settings['rod_marker_distance'] = float(distances[1])
    return settings


def estimator_settings(config: BenchModelConfig, setup: str, **method: Any
                       ) -> EstimatorSettings:
    """The estimator's settings for a robot on its bench.

    Args:
        config: robot and bench (bifr_model configuration).
        setup: ``'fixed'`` or ``'oscillatory'``.
        method: further parameters of :class:`EstimatorSettings` (window sizes, the
            uncertainties of :func:`uncertainty_settings`, ...).
    """
    robot, bench = config.robot, config.bench
    mount = mount_mechanics(config)

    def normalize(thrust: float, frequency: float) -> float:
        return float(thrust_coefficient(thrust, robot, bench.air_density, frequency))

    return EstimatorSettings(
        setup=setup, robot_model=robot.model, rod_length=bench.rod_length,
        robot_mass=robot.mass, rod_mass=bench.rod_mass, gravity=bench.gravity,
        thrust_coefficient=normalize, mount_stiffness=mount.stiffness,
        mount_gravity_mass=mount.gravity_mass if mount.compliant else 0.0,
        stroke_plane_angle=bench.stroke_plane_angle, **method)


class EstimatorIO:
    """Feeds an Estimator from messages and turns its output into messages.

    Args:
        estimator: the core.
        joint_name: the encoder's joint in the JointState messages.
    """

    def __init__(self, estimator: Estimator, joint_name: str = PENDULUM_JOINT):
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
        if topic == LOAD_CELL_WRENCH:
            return self.estimator.add_load_cell(t, message.wrench.force.x)
        if topic == PENDULUM_JOINT_STATES:
            try:
                angle = message.position[list(message.name).index(self.joint_name)]
            except (ValueError, IndexError):
                angle = message.position[0] if len(message.position) == 1 \
                    and not message.name else float('nan')
            return self.estimator.add_encoder(t, angle)
        if topic == MOCAP_MARKERS:
            ids = np.array([m.id for m in message.markers], dtype=int)
            positions = np.array([[m.position.x, m.position.y, m.position.z]
                                  for m in message.markers], dtype=float).reshape(-1, 3)
            visible = np.array([m.visible for m in message.markers], dtype=bool)
            return self.estimator.add_markers(t, ids, positions, visible)
        if topic == STROBOSCOPE_FREQUENCY:
            return self.estimator.add_stroboscope(t, message.frequency)
        if topic == LOAD_CELL_ZERO:
            return self.estimator.add_load_cell_zero(t, message.residual,
                                                     message.zero_standard_uncertainty)
        raise KeyError(f'the estimator reads no topic {topic!r}')

    def batch_feeder(self, topic: str, batch: Any) -> tuple[np.ndarray, BatchFeeder]:
        """The stamps (int ns, shape (n,)) of a bulk-decoded batch of an input topic
        (``bifr_bench.message_batches``) and what feeds its rows [start, stop) at core times
        ``t`` (s, shape (stop − start,)) to the estimator's batch methods.

        The rows give the estimator exactly the numbers ``feed`` gives it for their messages
        (the same floats, the same joint lookup, the same marker frames), and a batch method
        gives the numbers of its samples fed one by one: so any split of the rows, fed in
        order, gives the numbers of feeding the messages one by one.
        """
        stamps = batch.header.stamp_ns
        estimator = self.estimator
        if topic == LOAD_CELL_WRENCH:
            force = batch.force[:, 0]
            return stamps, lambda a, b, t: estimator.add_load_cell_batch(t, force[a:b])
        if topic == PENDULUM_JOINT_STATES:
            angle = joint_angles(batch, self.joint_name)
            return stamps, lambda a, b, t: estimator.add_encoder_batch(t, angle[a:b])
        if topic == MOCAP_MARKERS:
            positions, visible, malformed = marker_frames(batch)
            return stamps, lambda a, b, t: estimator.add_markers_batch(
                t, positions[a:b], visible[a:b], malformed[a:b])
        if topic == STROBOSCOPE_FREQUENCY:
            frequency = batch.frequency
            return stamps, lambda a, b, t: estimator.add_stroboscope_batch(t, frequency[a:b])
        if topic == LOAD_CELL_ZERO:
            residual = batch.residual.tolist()
            uncertainty = batch.zero_standard_uncertainty.tolist()

            def zeros(a: int, b: int, t: np.ndarray) -> np.ndarray:
                return np.array([estimator.add_load_cell_zero(time, residual[i], uncertainty[i])
                                 for i, time in zip(range(a, b), t.tolist(), strict=True)],
                                dtype=bool)
            return stamps, zeros
        raise KeyError(f'the estimator reads no topic {topic!r}')

    def time_array(self, stamps: np.ndarray) -> np.ndarray:
        """Core times (s, shape (n,)) of stamps in int ns, as ``feed`` computes them; the
        first stamp sets the origin if none is set yet."""
        if stamps.size and self.origin_ns is None:
            first = int(stamps[0])
            self.origin_ns = first - first % _HOUR_NS
        # int64 → float64 is exact below 2⁵³ ns (104 days from the origin), as Python's
        # int → float in feed; the product rounds the same.
        return np.asarray((stamps - (self.origin_ns or 0)).astype(np.float64) * 1e-9)

    def times(self, stamps: np.ndarray) -> list[float]:
        """``time_array`` as a list of floats."""
        return list(self.time_array(stamps).tolist())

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
            mean_pendulum_angle=mean.mean_pendulum_angle,
            thrust_uncertainty=mean.thrust_uncertainty,
            thrust_statistical_uncertainty=mean.thrust_statistical_uncertainty,
            thrust_coefficient_uncertainty=mean.thrust_coefficient_uncertainty,
            thrust_coefficient_statistical_uncertainty=(
                mean.thrust_coefficient_statistical_uncertainty),
            flapping_frequency_uncertainty=mean.flapping_frequency_uncertainty,
            budget_terms=[name for name, _ in mean.budget],
            budget_values=[float(value) for _, value in mean.budget],
            first_cycle_index=max(0, mean.first_cycle_index), gap_restarts=mean.gap_restarts)
        nan = math.nan
        zero = mean.zero
        before = zero.before if zero is not None else None
        after = zero.after if zero is not None else None
        message.zero_before = before.residual if before is not None else nan
        message.zero_before_time = before.time - mean.stamp if before is not None else nan
        message.zero_after = after.residual if after is not None else nan
        message.zero_after_time = after.time - mean.stamp if after is not None else nan
        message.drift_rate = zero.drift_rate if zero is not None else nan
        message.drift_correction = zero.correction if zero is not None else nan
        message.drift_corrected = zero is not None and zero.drift_corrected
        message.header.stamp = self.stamp(mean.stamp)
        return message


def joint_angles(batch: JointStateBatch, joint_name: str) -> np.ndarray:
    """γ of each JointState message as ``EstimatorIO.feed`` takes it: the position of
    ``joint_name``, else the only position of a message without names, else NaN."""
    names, positions = batch.name, batch.position
    count = names.counts.size
    if np.all(names.counts == 1) and np.all(positions.counts == 1):
        return np.where(names.values == joint_name, positions.values, np.nan)
    angles = np.full(count, np.nan)
    name_offsets, position_offsets = names.offsets.tolist(), positions.offsets.tolist()
    for i in range(count):
        row = names.values[name_offsets[i]:name_offsets[i + 1]].tolist()
        values = positions.values[position_offsets[i]:position_offsets[i + 1]]
        if joint_name in row and row.index(joint_name) < values.size:
            angles[i] = values[row.index(joint_name)]
        elif values.size == 1 and not row:
            angles[i] = values[0]
    return angles


def marker_frames(batch: MarkerFrameBatch) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every MarkerFrame message's markers as ``EstimatorIO.feed`` gives them, ordered by id.

    Returns:
        (positions (n, 6, 3) m, visible (n, 6), malformed (n,)): a malformed message's
        row (unknown or repeated ids) is NaN and not visible.
    """
    count = batch.counts.size
    ids = batch.id.astype(int)
    if np.all(batch.counts == MARKER_COUNT) and np.array_equal(
            ids.reshape(count, MARKER_COUNT), np.broadcast_to(MARKER_IDS, (count, MARKER_COUNT))):
        return (batch.position.reshape(count, MARKER_COUNT, 3),
                batch.visible.reshape(count, MARKER_COUNT), np.zeros(count, dtype=bool))
    positions = np.full((count, MARKER_COUNT, 3), np.nan)
    visible = np.zeros((count, MARKER_COUNT), dtype=bool)
    malformed = np.zeros(count, dtype=bool)
    ends = np.cumsum(batch.counts).tolist()
    for i, (start, end) in enumerate(zip([0, *ends[:-1]], ends, strict=True)):
        frame = marker_frame(ids[start:end], batch.position[start:end],
                             batch.visible[start:end])
        if frame is None:
            malformed[i] = True
        else:
            positions[i], visible[i] = frame
    return positions, visible, malformed
