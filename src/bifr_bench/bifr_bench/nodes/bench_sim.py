"""bench_sim: the virtual bench — the robot on the load-cell mount or on the free pendulum.

Runs bifr_model's bench physics in real time (or ``time_scale`` times faster, publishing
``/clock`` for nodes with ``use_sim_time``) and publishes the ground truth on
``bench/state`` (bifr_msgs/BenchState, batches of ``batch_size`` samples at
``state_rate``). The robot rests for ``start_delay`` seconds (so the load cell can be
tared), then spins up to ``frequency`` over ``spin_up_time``. The ``bench_sim/stop_motor``
service stops the motor at once: from then on the bench is at rest again (the wings at their
rest angle, no thrust, the pendulum hanging), so that the load cell's zero can be read
after the run (the tare protocol, docs/estimator.md); the mount's ringing after the stop is
the load-cell model's.
"""

from __future__ import annotations

import time

import numpy as np
from bifr_model.bench_physics import MIN_STEPS_PER_CYCLE, Bench
from bifr_model.bench_run import BenchRun
from bifr_model.config import MOUNT_KINDS
from bifr_model.errors import BifrModelError
from rclpy.duration import Duration
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from std_srvs.srv import Trigger

from bifr_bench.config import (
    config_parameters,
    load_model_config,
    node_section,
    resolve_config_path,
)
from bifr_bench.errors import StartupError
from bifr_bench.ros.diagnostics import OK, WARN, DiagnosticsPublisher, Status
from bifr_bench.ros.node_main import run_node
from bifr_bench.ros.parameters import Parameter, declare_parameters
from bifr_bench.ros.qos import SENSOR_QOS
from bifr_bench.ros.time import to_stamp
from bifr_bench.topics import BENCH_SIM_START_MOTOR, BENCH_SIM_STOP_MOTOR, BENCH_STATE, CLOCK
from bifr_msgs.msg import BenchState

SETUPS = (BenchState.SETUP_FIXED, BenchState.SETUP_OSCILLATORY)

PARAMETERS = [
    Parameter('setup', BenchState.SETUP_FIXED, 'the test: robot on the load cell ("fixed") or '
              'on the free pendulum ("oscillatory")', choices=SETUPS),
    *config_parameters(robot_model_description='robot on the bench: "A" two wings, "B" four '
                       'wings'),
    Parameter('mount', '', 'how the robot sits on the rod\'s end: "rigid" (the rigid pendulum), '
              '"spring" or "rod" (compliant; docs/bench.md); empty: the config file\'s '
              'bench.mount', choices=('', *MOUNT_KINDS)),
    Parameter('frequency', 6.0, 'flapping frequency f after spin-up, Hz (default: the config '
              "file's bench.flapping_frequency)", minimum=0.1, maximum=100.0),
    Parameter('state_rate', 1000.0, 'rate of the ground-truth samples, Hz; times '
              f'steps_per_sample at least {MIN_STEPS_PER_CYCLE} × frequency',
              minimum=1.0, maximum=20000.0),
    Parameter('batch_size', 10, 'ground-truth samples per BenchState message', minimum=1,
              maximum=10000),
    Parameter('steps_per_sample', 1, 'physics steps per ground-truth sample', minimum=1,
              maximum=1000),
    Parameter('start_delay', 3.0, 'time at rest before the motor starts by itself, s',
              minimum=0.0, maximum=3600.0),
    Parameter('autostart', True, 'start the motor after start_delay; false: rest until the '
              'bench_sim/start_motor service is called'),
    Parameter('spin_up_time', 2.0, 'time the motor takes to reach the frequency, s (default: '
              "the config file's bench.spin_up_time)",
              minimum=0.0, maximum=600.0),
    Parameter('time_scale', 1.0, 'bench seconds per wall second (1: real time; above 1 also '
              'publishes /clock)', minimum=0.01, maximum=1000.0),
    Parameter('duration', 0.0, 'bench time after which the node stops publishing and exits, s '
              '(0: run until stopped)', minimum=0.0, maximum=1e6),
]


class BenchSimNode(Node):
    """Steps the bench physics against the wall clock and publishes the ground truth."""

    def __init__(self) -> None:
        super().__init__('bench_sim')
        first = declare_parameters(self, PARAMETERS[1:3])
        path = resolve_config_path(first['robot_model'], first['config_file'])
        config = load_model_config(path)
        # The configuration file gives the defaults; -p name:=value overrides them.
        defaults = {'frequency': config.bench.flapping_frequency,
                    'spin_up_time': config.bench.spin_up_time}
        section = (f'config_file {str(path)!r}: simulation', node_section(path, 'simulation'))
        others = [p for p in PARAMETERS if p.name not in first]
        self.settings = {**first, **declare_parameters(self, others, defaults=defaults,
                                                       section=section)}
        s = self.settings
        steps_rate = s['state_rate'] * s['steps_per_sample']
        if steps_rate < MIN_STEPS_PER_CYCLE * s['frequency']:
            raise StartupError(
                f'parameter \'state_rate\' = {s["state_rate"]:g} Hz is too low: state_rate × '
                f'steps_per_sample ({s["steps_per_sample"]}) must be at least '
                f'{MIN_STEPS_PER_CYCLE} × frequency = '
                f'{MIN_STEPS_PER_CYCLE * s["frequency"]:g} Hz (physics steps per cycle)')
        # An explicit config_file decides the robot; robot_model only picks the default file.
        self.robot_model = config.robot.model
        self.sample_period = 1.0 / s['state_rate']
        try:
            bench = Bench(config, setup=s['setup'], frequency=s['frequency'],
                          dt=self.sample_period / s['steps_per_sample'],
                          spin_up_time=s['spin_up_time'], mount=s['mount'] or None)
        except BifrModelError as error:
            raise StartupError(str(error)) from error
        self.run = BenchRun(bench, self.sample_period, s['steps_per_sample'],
                            s['start_delay'] if s['autostart'] else None)
        self.publisher = self.create_publisher(BenchState, BENCH_STATE, SENSOR_QOS)
        self.clock_publisher = (self.create_publisher(Clock, CLOCK, 10)
                                if s['time_scale'] != 1.0 else None)
        self.epoch_ns = self.get_clock().now().nanoseconds
        self.start_wall = time.monotonic()
        # Samples of a run of given duration (the last batch may be shorter); None: no end.
        self.total_samples = (int(np.ceil(s['duration'] * s['state_rate'] - 1e-9))
                              if s['duration'] > 0 else None)
        self.done = False
        batch_time = s['batch_size'] * self.sample_period
        self.timer = self.create_timer(batch_time / s['time_scale'], self._on_timer)
        self.create_service(Trigger, BENCH_SIM_START_MOTOR, self._on_start_motor)
        self.create_service(Trigger, BENCH_SIM_STOP_MOTOR, self._on_stop_motor)
        DiagnosticsPublisher(self, self._status)
        mount = (f', {bench.mechanics.kind} mount' if s['setup'] == 'oscillatory' else '')
        self.get_logger().info(
            f'{s["setup"]} test of Model {self.robot_model} at {s["frequency"]:g} Hz{mount} '
            f'({path})')

    def _on_timer(self) -> None:
        s = self.settings
        target = (time.monotonic() - self.start_wall) * s['time_scale']
        if s['duration'] > 0:
            target = min(target, s['duration'])
        ended = s['duration'] > 0 and target >= s['duration']
        # Catch up after a late timer, but never more than a few batches at once.
        for _ in range(5):
            count = s['batch_size']
            if self.total_samples is not None:
                count = min(count, self.total_samples - self.run.samples_done)
            # A batch is due when its last sample's time has come; the last one (maybe
            # shorter, when the duration is no multiple of the batch time) at the end.
            last = self.total_samples is not None \
                and self.run.samples_done + count >= self.total_samples
            due = (self.run.samples_done + count) * self.sample_period <= target + 1e-12
            if count <= 0 or not (due or (last and ended)):
                break
            self._publish_batch(count)
        if self.total_samples is not None and self.run.samples_done >= self.total_samples:
            self.get_logger().info(f'ran {s["duration"]:g} s of bench time; stopping')
            self.timer.cancel()
            self.publisher.wait_for_all_acked(Duration(seconds=5))
            self.done = True

    def _publish_batch(self, count: int) -> None:
        batch = self.run.advance(count)
        message = BenchState(setup=self.settings['setup'], robot_model=self.robot_model,
                             sample_period=self.sample_period, motor_time=batch.motor_time,
                             flapping_frequency=batch.flapping_frequency)
        message.header.stamp = to_stamp(batch.start_time, self.epoch_ns)
        message.header.frame_id = 'bench'
        for name, values in batch.samples.items():
            setattr(message, name, values.tolist())
        self.publisher.publish(message)
        if self.clock_publisher is not None:
            clock = to_stamp(self.run.time, self.epoch_ns)
            self.clock_publisher.publish(Clock(clock=clock))

    # A start or a stop that already happened succeeds, saying so: a client whose answer
    # was lost asks again (bifr_bench.ros.service_call), and must hear the same.
    def _on_start_motor(self, request: Trigger.Request,
                        response: Trigger.Response) -> Trigger.Response:
        run = self.run
        if run.start_motor():
            response.success = True
            response.message = f'motor started at bench time {run.motor_start:g} s'
            self.get_logger().info(response.message)
        elif run.motor_stop is None:
            response.success = True
            response.message = f'the motor is running since bench time {run.motor_start:g} s'
        else:
            response.success = False
            response.message = (f'the motor stopped for good at bench time '
                                f'{run.motor_stop:g} s (a run starts it once)')
        return response

    def _on_stop_motor(self, request: Trigger.Request,
                       response: Trigger.Response) -> Trigger.Response:
        run = self.run
        if run.stop_motor():
            response.success = True
            response.message = f'motor stopped at bench time {run.motor_stop:g} s'
            self.get_logger().info(response.message)
        elif run.motor_stop is not None:
            response.success = True
            response.message = f'the motor stopped at bench time {run.motor_stop:g} s'
        else:
            response.success = False
            response.message = 'the motor is not running: it has not started'
        return response

    def _status(self, period: float) -> Status:
        bench_time = self.run.time
        wall = time.monotonic() - self.start_wall
        values: dict[str, object] = {
            'bench_time_s': bench_time,
            'real_time_factor': bench_time / wall if wall > 0 else 0.0,
            'physics_cost_fraction_of_real_time': self.run.physics_seconds / bench_time
            if bench_time > 0 else 0.0,
            'published_samples': self.run.samples_done,
        }
        behind = wall * self.settings['time_scale'] - bench_time
        if self.settings['duration'] == 0 and behind > 0.1:
            return Status(WARN, f'{behind:.2f} s behind the wall clock', values)
        return Status(OK, 'ok', values)


def main(args: list[str] | None = None) -> int:
    return run_node(BenchSimNode, args)


if __name__ == '__main__':
    raise SystemExit(main())
