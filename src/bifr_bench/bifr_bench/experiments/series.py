"""Run the paper's experiment series on the bench: one launch per test, each recorded.

For every robot model and setup, ``bifr launch bifr_bench <setup>_test.launch.xml`` starts
the graph and records every topic to a bag; this module watches the estimator's running
mean and ends the test (Ctrl-C to the launcher, which closes the bag) once enough steady
cycles are in it.
"""

from __future__ import annotations

import os
import signal
import subprocess
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node

from bifr_model.bench_physics import SETUPS
from bifr_msgs.msg import MeanThrust
from bifr_bench.experiments.results import ExperimentResult, read_result
from bifr_bench.children import dying_with_parent
from bifr_bench.ros.qos import SENSOR_QOS
from bifr_bench.stopping import StopRequest


class ExperimentError(RuntimeError):
    """A test that did not produce its result (the message says why and where the log is)."""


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
    steady_cycles: int = 30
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


def _bifr_executable() -> str:
    from ament_index_python.packages import get_package_prefix

    return str(Path(get_package_prefix('bifr_bench')) / 'lib' / 'bifr_bench' / 'bifr')


def run_experiment(plan: ExperimentPlan, progress: Callable[[str], None] = print,
                   timeout: float = 120.0) -> ExperimentResult:
    """Run one test to its steady cycles, record it, and read its result from the bag.

    Raises:
        ExperimentError: the graph did not reach the steady cycles in ``timeout`` s, or the
            launcher failed.
    """
    plan.log.parent.mkdir(parents=True, exist_ok=True)
    command = [_bifr_executable(), 'launch', 'bifr_bench', f'{plan.setup}_test.launch.xml',
               f'robot_model:={plan.robot_model}', 'record:=true', f'bag:={plan.bag}',
               'autostart:=false', *plan.launch_arguments]
    with StopRequest() as stop:
        try:
            with open(plan.log, 'wb') as log:
                launcher = subprocess.Popen(dying_with_parent(command), stdout=log,
                                            stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                            start_new_session=True)
        except OSError as error:
            raise ExperimentError(f'cannot start the launch: {error}') from error
        try:
            _monitor(plan, launcher, progress, timeout, stop)
        finally:
            _stop(launcher)
    if launcher.returncode not in (0,):
        raise ExperimentError(f'the launch exited with {launcher.returncode}; see {plan.log}')
    return read_result(plan.bag, plan.steady_cycles)


def _monitor(plan: ExperimentPlan, launcher: subprocess.Popen[bytes],
             progress: Callable[[str], None], timeout: float, stop: StopRequest) -> None:
    """Start the motor and wait for the steady cycles of the launched test."""
    context = Context()
    rclpy.init(context=context)
    node = Node('bifr_experiment_monitor', context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    latest: list[MeanThrust] = []
    node.create_subscription(MeanThrust, '/estimator/mean_thrust', latest.append, SENSOR_QOS)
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

    try:
        _start_motor(node, spin_until, tare=plan.setup == 'fixed')
        progress('  motor started' + (' (load cell tared at rest)'
                                      if plan.setup == 'fixed' else ''))
        spin_until(steady_enough, f'{plan.steady_cycles} steady cycles')
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.shutdown(context=context)


def _start_motor(node: Node, spin_until: Callable[[Callable[[], bool], str], None],
                 tare: bool) -> None:
    """As on the lab's bench: tare the load cell with the motor off, then start the motor."""
    from geometry_msgs.msg import WrenchStamped
    from std_srvs.srv import Trigger

    start = node.create_client(Trigger, '/bench_sim/start_motor')
    calls = [start]
    if tare:
        readings: list[object] = []
        node.create_subscription(WrenchStamped, '/load_cell/wrench', readings.append,
                                 SENSOR_QOS, raw=True)
        calls.insert(0, node.create_client(Trigger, '/load_cell/tare'))
        spin_until(lambda: len(readings) >= 1000, '1 s of load-cell readings at rest')
    for client in calls:
        spin_until(client.service_is_ready, f'the service {client.srv_name}')
        future = client.call_async(Trigger.Request())
        spin_until(future.done, f'the answer of {client.srv_name}')
        if not future.result().success:
            raise ExperimentError(f'{client.srv_name}: {future.result().message}')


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
                steady_cycles: int = 30, launch_arguments: tuple[str, ...] = ()
                ) -> list[ExperimentPlan]:
    """The tests of a series: every setup of every model, bags and logs under ``output``."""
    return [ExperimentPlan(model, setup, output / 'bags' / f'{setup}_{model}',
                           output / 'logs' / f'{setup}_{model}.log', steady_cycles,
                           launch_arguments)
            for model in models for setup in setups]
