"""Run the paper's experiment series on the bench: one launch per test, each recorded.

For every robot model and setup, ``bifr launch bifr_bench <setup>_test.launch.xml`` starts
the graph and records every topic to a bag; this module watches the estimator's running
mean and ends the test (Ctrl-C to the launcher, which closes the bag) once enough steady
cycles are in it.

The fixed test follows the lab's tare protocol (docs/estimator.md): the load cell is zeroed
with the motor off, the motor runs until the steady cycles are in, the motor stops, the
mount settles, and the zero is read again; the estimator corrects the run linearly for the
drift between the two zeros. Each zero averages ``tare_window`` s of readings, derived from
the run's length so that its noise is at most a third of the run's statistical error.

Every run draws a fresh noise seed (passed as ``seed:=``, recorded in the bag's
diagnostics and in the result) unless a ``seed:=`` is given.
"""

from __future__ import annotations

import os
import secrets
import signal
import subprocess
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import rclpy
from bifr_model.bench_physics import SETUPS
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node

from bifr_bench.children import dying_with_parent
from bifr_bench.experiments.results import ExperimentResult, read_result
from bifr_bench.ros.qos import SENSOR_QOS
from bifr_bench.sensors.load_cell import LoadCellSettings, tare_window
from bifr_bench.stopping import StopRequest
from bifr_bench.topics import (
    BENCH_SIM_START_MOTOR,
    BENCH_SIM_STOP_MOTOR,
    ESTIMATOR_MEAN_THRUST,
    LOAD_CELL_READ_ZERO,
    LOAD_CELL_TARE,
    LOAD_CELL_WRENCH,
    absolute,
)
from bifr_msgs.msg import MeanThrust


class ExperimentError(RuntimeError):
    """A test that did not produce its result (the message says why and where the log is)."""


#: Steady flapping cycles a test measures unless told (``--cycles`` of experiments, sweep).
STEADY_CYCLES = 30
#: Seconds a test may take to reach its steady cycles (``bifr sweep --timeout``).
RUN_TIMEOUT = 120.0


@dataclass(frozen=True)
class ExperimentPlan:
    """One test of the series.

    Attributes:
        robot_model: ``'A'`` or ``'B'``.
        setup: ``'fixed'`` or ``'oscillatory'``.
        bag: where the recording goes (must not exist).
        log: where the launcher's output goes.
        steady_cycles: steady cycles to measure before the test ends.
        launch_arguments: further ``name:=value`` arguments (frequency, source, ...).
    """

    robot_model: str
    setup: str
    bag: Path
    log: Path
    steady_cycles: int = STEADY_CYCLES
    launch_arguments: tuple[str, ...] = ()


def check_run_arguments(cycles: int, launch_arguments: list[str] | tuple[str, ...]) -> None:
    """Validate what a series or a sweep is given for each run.

    Raises:
        ExperimentError: fewer than 2 steady cycles, or a launch argument not ``name:=value``.
    """
    if cycles < 2:
        raise ExperimentError(f'--cycles {cycles}: at least 2 steady cycles are needed')
    bad = [word for word in launch_arguments if ':=' not in word]
    if bad:
        raise ExperimentError(f'launch arguments are name:=value, got {" ".join(bad)}')


# The mount settles after the motor stops before the zero is read again, s (the 250 Hz,
# ζ = 0.05 mount rings down in 1/(ζ·2π·250 Hz) = 13 ms; the 100 Hz low-pass in less).
SETTLE_TIME = 0.5
# Readings per second of the load cell (the zero windows are counted in readings).
_LOAD_CELL_RATE = LoadCellSettings().rate
# The estimator's mean, in the root namespace the tests run in.
_MEAN_THRUST = absolute(ESTIMATOR_MEAN_THRUST)


def launch_value(launch_arguments: tuple[str, ...] | list[str], name: str) -> str | None:
    """The value of ``name:=value`` among the launch arguments (the last one), or None."""
    values = [word.split(':=', 1)[1] for word in launch_arguments
              if word.split(':=', 1)[0] == name]
    return values[-1] if values else None


def protocol_tare_window(steady_cycles: int, frequency: float) -> float:
    """Each zero's window, s: its noise a third of the run's statistical error.

    For white reading noise σ at the DAQ rate, the run's error is σ/√(rate·T_run) with
    T_run = cycles/f, and :func:`tare_window` gives 4.5·T_run (σ and the rate cancel).
    """
    run = steady_cycles / frequency
    return tare_window(1.0, 1.0, 1.0 / run ** 0.5)


def run_arguments(plan: 'ExperimentPlan') -> tuple[tuple[str, ...], int]:
    """The launch arguments of a run with its seed and tare window filled in, and the seed."""
    arguments = list(plan.launch_arguments)
    seed_text = launch_value(arguments, 'seed')
    seed = int(seed_text) if seed_text is not None else secrets.randbelow(2 ** 31)
    if seed_text is None:
        arguments.append(f'seed:={seed}')
    if plan.setup == 'fixed' and launch_value(arguments, 'tare_window') is None:
        frequency = float(launch_value(arguments, 'frequency') or 6.0)
        arguments.append(f'tare_window:={protocol_tare_window(plan.steady_cycles, frequency):.3f}')
    return tuple(arguments), seed


def _bifr_executable() -> str:
    from ament_index_python.packages import get_package_prefix

    return str(Path(get_package_prefix('bifr_bench')) / 'lib' / 'bifr_bench' / 'bifr')


def run_experiment(plan: ExperimentPlan, progress: Callable[[str], None] = print,
                   timeout: float = RUN_TIMEOUT) -> ExperimentResult:
    """Run one test to its steady cycles, record it, and read its result from the bag.

    Raises:
        ExperimentError: the graph did not reach the steady cycles in ``timeout`` s, or the
            launcher failed.
    """
    plan.log.parent.mkdir(parents=True, exist_ok=True)
    arguments, seed = run_arguments(plan)
    command = [_bifr_executable(), 'launch', 'bifr_bench', f'{plan.setup}_test.launch.xml',
               f'robot_model:={plan.robot_model}', 'record:=true', f'bag:={plan.bag}',
               'autostart:=false', *arguments]
    window = float(launch_value(arguments, 'tare_window') or 1.0)
    with StopRequest() as stop:
        try:
            with open(plan.log, 'wb') as log:
                launcher = subprocess.Popen(dying_with_parent(command), stdout=log,
                                            stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                            start_new_session=True)
        except OSError as error:
            raise ExperimentError(f'cannot start the launch: {error}') from error
        try:
            _monitor(plan, launcher, progress, timeout + 2 * window, stop, window)
        finally:
            _stop(launcher)
    if launcher.returncode not in (0,):
        raise ExperimentError(f'the launch exited with {launcher.returncode}; see {plan.log}')
    return read_result(plan.bag, plan.steady_cycles, seed=seed)


def _monitor(plan: ExperimentPlan, launcher: subprocess.Popen[bytes],
             progress: Callable[[str], None], timeout: float, stop: StopRequest,
             window: float = 1.0) -> None:
    """Start the motor, wait for the steady cycles of the launched test, and (fixed test)
    stop the motor and read the zero after the run."""
    context = Context()
    rclpy.init(context=context)
    node = Node('bifr_experiment_monitor', context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    latest: list[MeanThrust] = []
    node.create_subscription(MeanThrust, _MEAN_THRUST, latest.append, SENSOR_QOS)
    deadline = time.monotonic() + timeout

    def spin_until(done: Callable[[], bool], what: str) -> None:
        while not done():
            if stop.requested:
                # Raised here, between callbacks: Ctrl-C ends the series like any other.
                raise KeyboardInterrupt
            if launcher.poll() is not None:
                raise ExperimentError(f'the launch ended early (exit {launcher.returncode}); '
                                      f'see {plan.log}')
            if time.monotonic() > deadline:
                raise ExperimentError(f'{plan.setup} test of Model {plan.robot_model}: '
                                      f'{what} not reached after {timeout:g} s; see {plan.log}')
            executor.spin_once(timeout_sec=0.1)

    reported = -1

    def steady_enough() -> bool:
        nonlocal reported
        count = latest[-1].cycle_count if latest else 0
        if latest and count // 10 != reported // 10:
            reported = count
            progress(f'  {count:3d}/{plan.steady_cycles} steady cycles, '
                     f'C_T = {latest[-1].thrust_coefficient:.5f}')
        # One cycle more than needed, so that the recorder has the mean of the last one too.
        return count >= plan.steady_cycles + 1

    fixed = plan.setup == 'fixed'
    readings: list[object] = []
    if fixed:
        from geometry_msgs.msg import WrenchStamped

        node.create_subscription(WrenchStamped, absolute(LOAD_CELL_WRENCH), readings.append,
                                 SENSOR_QOS, raw=True)
    try:
        # The bag must hold every cycle of the mean: the recorder (the only subscriber of
        # the mean besides this monitor) is subscribed before the motor starts.
        spin_until(lambda: node.count_subscribers(_MEAN_THRUST) >= 2,
                   "the recorder's subscription")
        if fixed:
            # The zero before: a whole window of readings with the motor off.
            rest = len(readings)
            spin_until(lambda: len(readings) - rest >= window * _LOAD_CELL_RATE + 100,
                       f'{window:g} s of load-cell readings at rest')
            _call(node, spin_until, absolute(LOAD_CELL_TARE))
        _call(node, spin_until, absolute(BENCH_SIM_START_MOTOR))
        progress('  motor started' + (f' (load cell tared at rest over {window:g} s)'
                                      if fixed else ''))
        spin_until(steady_enough, f'{plan.steady_cycles} steady cycles')
        if fixed:
            count = latest[-1].cycle_count
            _call(node, spin_until, absolute(BENCH_SIM_STOP_MOTOR))
            stopped = len(readings)
            after = (SETTLE_TIME + window) * _LOAD_CELL_RATE + 100
            spin_until(lambda: len(readings) - stopped >= after,
                       f'{SETTLE_TIME + window:g} s of load-cell readings after the stop')
            _call(node, spin_until, absolute(LOAD_CELL_READ_ZERO))
            spin_until(lambda: latest[-1].drift_corrected and latest[-1].cycle_count >= count,
                       'the drift-corrected mean')
            progress(f'  motor stopped, zero read again: drift {latest[-1].drift_rate:.3g} N/s, '
                     f'correction {latest[-1].drift_correction:.3g} N')
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.shutdown(context=context)


def _call(node: Node, spin_until: Callable[[Callable[[], bool], str], None],
          service: str) -> None:
    """Call a std_srvs/Trigger service of the graph and insist on its success."""
    from std_srvs.srv import Trigger

    from bifr_bench.ros.service_call import ServiceCall

    client = node.create_client(Trigger, service)
    spin_until(client.service_is_ready, f'the service {service}')
    call = ServiceCall(client, Trigger.Request())
    spin_until(call.done, f'the answer of {service}')
    answer = call.result()
    if not answer.success:
        raise ExperimentError(f'{service}: {answer.message}')


def _stop(launcher: subprocess.Popen[bytes]) -> None:
    """Ctrl-C to the launcher (it stops every node and closes the bag), then insist."""
    for signum, wait in ((signal.SIGINT, 30.0), (signal.SIGTERM, 10.0), (signal.SIGKILL, 5.0)):
        if launcher.poll() is not None:
            return
        try:
            os.killpg(launcher.pid, signum)
        except ProcessLookupError:  # it ended since the poll
            return
        try:
            launcher.wait(wait)
            return
        except subprocess.TimeoutExpired:
            continue


def default_output_directory(root: Path) -> Path:
    """``root/experiments_<date>_<time>``: a fresh directory for one series."""
    return root / time.strftime('experiments_%Y-%m-%d_%H-%M-%S')


def plan_series(output: Path, models: tuple[str, ...], setups: tuple[str, ...] = SETUPS,
                steady_cycles: int = STEADY_CYCLES, launch_arguments: tuple[str, ...] = ()
                ) -> list[ExperimentPlan]:
    """The tests of a series: every setup of every model, bags and logs under ``output``."""
    return [ExperimentPlan(model, setup, output / 'bags' / f'{setup}_{model}',
                           output / 'logs' / f'{setup}_{model}.log', steady_cycles,
                           launch_arguments)
            for model in models for setup in setups]
