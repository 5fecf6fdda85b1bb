"""estimator: Δv, the flapping cycles, the mean thrust and C_T, live.

Reads ``load_cell/wrench``, ``pendulum/joint_states``, ``mocap/markers`` and
``stroboscope/frequency`` and ``load_cell/zero`` (the tare protocol); publishes
``estimator/delta_v`` (bifr_msgs/VibrationVelocity),
``estimator/cycles`` (bifr_msgs/CycleKinematics, one per flapping cycle) and
``estimator/mean_thrust`` (bifr_msgs/MeanThrust, one per steady cycle). The methods are
those of the pure core (bifr_bench.estimation, docs/estimator.md).
"""

from __future__ import annotations

import math
import time
from collections import Counter
from functools import partial
from typing import Any

from bifr_model.bench_physics import SETUPS
from bifr_model.config import MOUNT_KINDS
from rclpy.clock import ROSClock
from rclpy.node import Node

from bifr_bench.config import config_parameters, load_model_config, resolve_config_path
from bifr_bench.errors import StartupError
from bifr_bench.estimation import DiagnosticsSnapshot, Estimator, SettingsError, stream_clocks
from bifr_bench.estimation.settings import EstimatorSettings
from bifr_bench.message_batches import CdrError
from bifr_bench.parameters import Parameter, parameters_of
from bifr_bench.ros.diagnostics import OK, WARN, DiagnosticsPublisher, Status
from bifr_bench.ros.estimator_io import (
    FEED_ORDER,
    INPUT_TOPICS,
    OUTPUT_TOPICS,
    EstimatorIO,
    config_uncertainty,
    estimator_settings,
)
from bifr_bench.ros.intake import PolledIntake
from bifr_bench.ros.messages import type_name_of
from bifr_bench.ros.node_main import run_node
from bifr_bench.ros.parameters import declare_parameters
from bifr_bench.ros.qos import SENSOR_QOS
from bifr_bench.small_batches import decode
from bifr_bench.topics import (
    ESTIMATOR_CYCLES,
    ESTIMATOR_DELTA_V,
    ESTIMATOR_MEAN_THRUST,
    LOAD_CELL_WRENCH,
    MOCAP_MARKERS,
    PENDULUM_JOINT,
    PENDULUM_JOINT_STATES,
    STROBOSCOPE_FREQUENCY,
)

# Messages of one topic a poll takes at most: 1 s of a 1 kHz stream (after a stall, the
# backlog is cleared over a few polls, and the timer keeps its turn).
_TAKE_LIMIT = 1000
# The streams whose stamps enter the same cycles (their hosts' clocks must agree), and the
# stroboscope, whose offsets are only reported (docs/network.md).
_ALIGNED_STREAMS = (LOAD_CELL_WRENCH, PENDULUM_JOINT_STATES, MOCAP_MARKERS)
_CLOCK_STREAMS = (*_ALIGNED_STREAMS, STROBOSCOPE_FREQUENCY)
# s of running time a watched stream that had received may stay silent, its publisher
# alive, before its reader counts as deaf and the intake moves to a new participant. A
# sensor that pauses while alive (all sensors stopped for 2 s in test_estimator_robustness,
# a DAQ task restarting) must not cost that move: with 0.5 s (its staleness_timeout) that
# test once waited 20 s in vain for means after the pause. A deaf reader is left 5 s.
_REVIVE_AFTER = 5.0

PARAMETERS = [
    Parameter('setup', 'fixed', 'the test: "fixed" (load cell) or "oscillatory" (pendulum)',
              choices=SETUPS),
    *config_parameters(': rod length, masses, normalization'),
    Parameter('joint_name', PENDULUM_JOINT, "the encoder's joint in the JointState"),
    Parameter('mount', '', "how the robot sits on the rod's end, as bench_sim's: rigid, spring "
              "or rod (empty: the config's bench.mount)", choices=('', *MOUNT_KINDS)),
    Parameter('poll_period', 0.02, 'time between two publications of the outputs, s',
              minimum=0.001, maximum=1.0),
]
# Method parameters: every field of EstimatorSettings that is not a bench constant (those
# come from config_file), generated from the fields' metadata: the same names, defaults,
# units and ranges as the core. The uncertainties' defaults are the configuration file's
# uncertainty section (a -p overrides them).
METHOD_PARAMETERS = parameters_of(EstimatorSettings)
_METHOD_NAMES = frozenset(p.name for p in METHOD_PARAMETERS)


class EstimatorNode(Node):
    """Wires the estimator core to the sensor topics and its output topics."""

    def __init__(self) -> None:
        super().__init__('estimator')
        s = declare_parameters(self, PARAMETERS)
        path = resolve_config_path(s['robot_model'], s['config_file'])
        # The same override as bench_sim's: Δv's sensor and T̄ depend on it.
        config = load_model_config(path).with_mount(s['mount'])
        # The file's uncertainties are the parameters' defaults; what else it gives (marker
        # 2's place on the rod) is a bench constant, passed on as it is.
        from_file = config_uncertainty(path, config)
        constants = {key: from_file.pop(key) for key in list(from_file)
                     if key not in _METHOD_NAMES}
        method = declare_parameters(self, METHOD_PARAMETERS, defaults=from_file)
        try:
            settings = estimator_settings(config, s['setup'], **constants, **method)
        except SettingsError as error:
            raise StartupError(str(error)) from error
        self.estimator_settings = settings
        self.io = EstimatorIO(Estimator(settings), s['joint_name'])
        # Times the core was recreated because a required stream's clock went back.
        self.restarts = 0
        self.publishers_ = {topic: self.create_publisher(cls, topic, SENSOR_QOS)
                            for topic, cls in OUTPUT_TOPICS.items()}
        # Samples DDS reports lost on the way (a stalled estimator whose publishers' history
        # overflowed): counted per topic, beside the core's own gap counts.
        self.lost: Counter[str] = Counter()
        # The inputs are taken at each poll, all that arrived since the last, decoded in
        # bulk (bifr_bench.message_batches) and fed in order, instead of one executor
        # wake-up and one Python message object per sample (≈ 2,200 a second at the default
        # rates): the outputs are only computed at the poll anyway (ros/intake.py).
        # A stream silent for _REVIVE_AFTER while its publisher lives is subscribed anew
        # (ros/intake.py); not the stroboscope, whose readings may be manual and seldom,
        # nor the zero, read once per tare.
        self.intake = PolledIntake(self, 'estimator_intake')
        for topic, cls in INPUT_TOPICS.items():
            self.intake.subscribe(topic, cls, SENSOR_QOS, partial(self._on_lost, topic),
                                  revive_after=_REVIVE_AFTER
                                  if topic in _ALIGNED_STREAMS else None)
        self.types = {topic: type_name_of(cls) for topic, cls in INPUT_TOPICS.items()}
        self.malformed = 0
        self.received = 0
        self.snapshot: DiagnosticsSnapshot | None = None
        self.stream_clocks = stream_clocks.StreamClocks()
        self.create_timer(s['poll_period'], self._poll)
        DiagnosticsPublisher(self, self._status)
        self.get_logger().info(
            f'{s["setup"]} test of Model {settings.robot_model}: Δv latency '
            f'{1e3 * self.io.estimator.latency:.1f} ms')

    def _take_samples(self) -> None:
        """Decode and feed what each input topic queued since the last poll."""
        for topic in FEED_ORDER:
            raw, infos = self.intake.take_with_info(topic, _TAKE_LIMIT)
            if not raw:
                continue
            self.received += len(raw)
            try:
                batch = decode(self.types[topic], raw)
            except CdrError:
                # Not from a well-behaved publisher: decode each alone, count the bad ones.
                for one in raw:
                    try:
                        self._feed_batch(topic, decode(self.types[topic], [one]))
                    except CdrError:
                        self.malformed += 1
                continue
            self._observe_clocks(topic, self._feed_batch(topic, batch), infos)

    def _feed_batch(self, topic: str, batch: Any) -> Any:
        stamps, feed = self.io.batch_feeder(topic, batch)
        feed(0, stamps.size, self.io.time_array(stamps))
        return stamps

    def _observe_clocks(self, topic: str, stamps: Any, infos: list[dict[str, Any]]) -> None:
        # Arrival (DDS, wall clock) − stamp and − DDS source time of every sample: how far
        # each host's clock is off this one. Stamps on simulated time share no time base
        # with the arrival: only the DDS times count then.
        if topic not in _CLOCK_STREAMS or len(infos) != len(stamps):
            return
        clock = self.get_clock()
        simulated = isinstance(clock, ROSClock) and clock.ros_time_is_active
        for stamp, info in zip(stamps.tolist(), infos, strict=True):
            self.stream_clocks.add(topic, None if simulated else stamp * 1e-9, None,
                                   info['source_timestamp'] * 1e-9,
                                   info['received_timestamp'] * 1e-9)

    def _on_lost(self, topic: str, info: Any) -> None:
        self.lost[topic] += info.total_count_change

    def _poll(self) -> None:
        self._take_samples()
        if self.io.origin_ns is None:
            return
        # The stamps are capture times on this clock: a stream that stops grows old.
        output = self.io.estimator.poll(now=self.io.seconds(self.get_clock().now()))
        if output.delta_v is not None:
            self.publishers_[ESTIMATOR_DELTA_V].publish(
                self.io.delta_v_message(output.delta_v))
        for cycle in output.cycles:
            self.publishers_[ESTIMATOR_CYCLES].publish(self.io.cycle_message(cycle))
        for mean in output.mean_thrust:
            self.publishers_[ESTIMATOR_MEAN_THRUST].publish(self.io.mean_thrust_message(mean))
        self.snapshot = output.diagnostics
        jumped = [name for name, stream in self.snapshot.streams.items()
                  if stream.required and stream.clock_went_back]
        if jumped:
            # A restarted bench or a looped recording: the samples before and after share
            # nothing, and the core never follows a clock back. Start afresh on the new one
            # (the samples it took as out of order are lost, and counted here).
            self.restarts += 1
            self.get_logger().warning(
                f'the clock of {", ".join(jumped)} went back: the estimator starts afresh '
                f'(restart {self.restarts})')
            self.io = EstimatorIO(Estimator(self.estimator_settings), self.io.joint_name)

    def destroy_node(self) -> None:
        """Destroy the intake, then this node."""
        self.intake.destroy()
        super().destroy_node()

    def _status(self, period: float) -> Status:
        if self.snapshot is None:
            return Status(WARN, 'no sensor sample yet', {'received_messages': self.received})
        values: dict[str, object] = {
            'received_messages': self.received,
            'estimator_restarts': self.restarts,
            'malformed_messages': self.malformed,
            **{f'lost_in_transport.{topic}': self.lost[topic] for topic in INPUT_TOPICS},
            **{f'revived.{topic}': self.intake.revived[topic] for topic in _ALIGNED_STREAMS},
            **self.snapshot.key_values()}
        clocks = self.stream_clocks.report(time.time())   # the DDS arrivals' clock
        frequency = next((f for f in (self.snapshot.cycle_frequency,
                                      self.snapshot.stroboscope_frequency)
                          if math.isfinite(f) and f > 0), math.nan)
        alignment = stream_clocks.check_alignment(clocks, _ALIGNED_STREAMS,
                                                  stream_clocks.alignment_tolerance(
                                                      frequency,
                                                      self.estimator_settings.phase_grid_size))
        values.update(stream_clocks.key_values(clocks, alignment))
        warnings = self.snapshot.warnings + alignment.warnings
        if warnings:
            return Status(WARN, '; '.join(warnings), values)
        return Status(OK, 'ok', values)


def main(args: list[str] | None = None) -> int:
    return run_node(EstimatorNode, args)


if __name__ == '__main__':
    raise SystemExit(main())
