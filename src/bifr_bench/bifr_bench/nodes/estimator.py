"""estimator: Δv, the flapping cycles, the mean thrust and C_T, live.

Reads ``load_cell/wrench``, ``pendulum/joint_states``, ``mocap/markers`` and
``stroboscope/frequency`` and ``load_cell/zero`` (the tare protocol); publishes ``estimator/delta_v`` (bifr_msgs/VibrationVelocity),
``estimator/cycles`` (bifr_msgs/CycleKinematics, one per flapping cycle) and
``estimator/mean_thrust`` (bifr_msgs/MeanThrust, one per steady cycle). The methods are
those of the pure core (bifr_bench.estimation, docs/estimator.md).
"""

from __future__ import annotations

import math
import time
from collections import Counter
from dataclasses import fields
from functools import partial
from typing import Any

from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node

from bifr_bench.config import ROBOT_MODELS, load_model_config, resolve_config_path
from bifr_bench.estimation import Estimator, SettingsError
from bifr_bench.estimation.settings import SETUPS, EstimatorSettings
from bifr_bench.estimation import stream_clocks
from bifr_bench.ros.diagnostics import OK, WARN, DiagnosticsPublisher, Status
from bifr_bench.ros.estimator_io import INPUT_TOPICS, OUTPUT_TOPICS, EstimatorIO
from bifr_bench.ros.estimator_io import config_uncertainty, estimator_settings
from bifr_bench.ros.node_main import StartupError, run_node
from bifr_bench.ros.parameters import Parameter, declare_parameters
from bifr_bench.ros.qos import SENSOR_QOS
from bifr_bench.ros.queued import queued_messages_with_info
from bifr_bench.ros.time import to_seconds

# Messages one input callback takes at most: 0.25 s of the 1 kHz streams.
_DRAIN_LIMIT = 250
# The streams whose stamps enter the same cycles (their hosts' clocks must agree), and the
# stroboscope, whose offsets are only reported (docs/network.md).
_ALIGNED_STREAMS = ('load_cell/wrench', 'pendulum/joint_states', 'mocap/markers')
_CLOCK_STREAMS = _ALIGNED_STREAMS + ('stroboscope/frequency',)

PARAMETERS = [
    Parameter('setup', 'fixed', 'the test: "fixed" (load cell) or "oscillatory" (pendulum)',
              choices=SETUPS),
    Parameter('robot_model', 'A', 'robot on the bench, selects the default config_file',
              choices=ROBOT_MODELS),
    Parameter('config_file', '', 'per-robot configuration file (empty: the installed one of '
              'robot_model): rod length, masses, normalization'),
    Parameter('joint_name', 'pendulum_hinge', 'the encoder\'s joint in the JointState'),
    Parameter('poll_period', 0.02, 'time between two publications of the outputs, s',
              minimum=0.001, maximum=1.0),
]
# Method parameters: passed to EstimatorSettings under the same names, with its defaults.
_CORE_DEFAULTS = {f.name: f.default for f in fields(EstimatorSettings)}
METHOD_PARAMETERS = [
    Parameter('phase_grid_size', _CORE_DEFAULTS['phase_grid_size'],
              'points of the phase grid t/tau = k/n', minimum=8, maximum=4096),
    Parameter('differentiator_window', _CORE_DEFAULTS['differentiator_window'],
              'Savitzky-Golay window of the differentiator, encoder samples (odd); latency '
              '(N-1)/2 samples', minimum=5, maximum=201),
    Parameter('differentiator_order', _CORE_DEFAULTS['differentiator_order'],
              'polynomial order of the differentiator', minimum=2, maximum=6),
    Parameter('steady_cycles', _CORE_DEFAULTS['steady_cycles'],
              'cycles the steady-state rule looks at', minimum=2, maximum=1000),
    Parameter('steady_angle_tolerance', _CORE_DEFAULTS['steady_angle_tolerance'],
              'largest spread of the per-cycle mean pendulum angle over steady_cycles, rad',
              minimum=1e-6, maximum=1.0),
    Parameter('steady_frequency_tolerance', _CORE_DEFAULTS['steady_frequency_tolerance'],
              'largest relative spread of the per-cycle frequency over steady_cycles',
              minimum=1e-6, maximum=1.0),
    Parameter('staleness_timeout', 2.0, 'how far a sensor stream may lag the newest one '
              'before it counts as stale and cycles close without it, s',
              minimum=0.01, maximum=60.0),
]


class EstimatorNode(Node):
    """Wires the estimator core to the sensor topics and its output topics."""

    def __init__(self) -> None:
        super().__init__('estimator')
        s = declare_parameters(self, PARAMETERS)
        method = declare_parameters(self, METHOD_PARAMETERS)
        path = resolve_config_path(s['robot_model'], s['config_file'])
        config = load_model_config(path)
        try:
            settings = estimator_settings(config, s['setup'], **config_uncertainty(path, config),
                                          **method)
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
        self.inputs = {topic: self.create_subscription(
            cls, topic, partial(self._on_sample, topic), SENSOR_QOS,
            event_callbacks=SubscriptionEventCallbacks(
                message_lost=partial(self._on_lost, topic)))
            for topic, cls in INPUT_TOPICS.items()}
        self.received = 0
        self.snapshot = None
        self.stream_clocks = stream_clocks.StreamClocks()
        self.create_timer(s['poll_period'], self._poll)
        DiagnosticsPublisher(self, self._status)
        self.get_logger().info(
            f'{s["setup"]} test of Model {settings.robot_model}: Δv latency '
            f'{1e3 * self.io.estimator.latency:.1f} ms')

    def _on_sample(self, topic: str, message: Any, info: dict[str, Any]) -> None:
        # The core screens every sample (NaN, disorder, gaps) and counts what it drops.
        self.io.feed(topic, message)
        self._observe_clock(topic, message, info)
        self.received += 1
        # And whatever else of the topic is waiting (a sensor's burst, or a backlog after
        # a stall), bounded so that the other topics and the poll timer get their turn.
        for queued, queued_info in queued_messages_with_info(self.inputs[topic], _DRAIN_LIMIT):
            self.io.feed(topic, queued)
            self._observe_clock(topic, queued, queued_info)
            self.received += 1

    def _observe_clock(self, topic: str, message: Any, info: dict[str, Any]) -> None:
        # Arrival (DDS, wall clock) − stamp and − DDS source time, of every sample (the
        # first one a wake-up hands over is often the late resend that unblocked the
        # queue): how far each host's clock is off this one. Stamps on simulated time
        # share no time base with the arrival: only the DDS times count then.
        if topic in _CLOCK_STREAMS:
            stamp = None if self.get_clock().ros_time_is_active \
                else to_seconds(message.header.stamp)
            self.stream_clocks.add(topic, stamp, None, info['source_timestamp'] * 1e-9,
                                   info['received_timestamp'] * 1e-9)

    def _on_lost(self, topic: str, info: Any) -> None:
        self.lost[topic] += info.total_count_change

    def _poll(self) -> None:
        if self.io.origin_ns is None:
            return
        # The stamps are capture times on this clock: a stream that stops grows old.
        output = self.io.estimator.poll(now=self.io.seconds(self.get_clock().now()))
        if output.delta_v is not None:
            self.publishers_['estimator/delta_v'].publish(
                self.io.delta_v_message(output.delta_v))
        for cycle in output.cycles:
            self.publishers_['estimator/cycles'].publish(self.io.cycle_message(cycle))
        for mean in output.mean_thrust:
            self.publishers_['estimator/mean_thrust'].publish(self.io.mean_thrust_message(mean))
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

    def _status(self, period: float) -> Status:
        if self.snapshot is None:
            return Status(WARN, 'no sensor sample yet', {'received_messages': self.received})
        values: dict[str, object] = {
            'received_messages': self.received,
            'estimator_restarts': self.restarts,
            **{f'lost_in_transport.{topic}': self.lost[topic] for topic in INPUT_TOPICS},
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
