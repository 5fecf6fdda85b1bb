"""The virtual bench and the four sensor nodes as separate processes over real DDS."""

from __future__ import annotations

import contextlib
import math
from pathlib import Path

import numpy as np
import pytest
from geometry_msgs.msg import WrenchStamped
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from bifr_bench.ros.time import to_seconds
from bifr_bench.testing import GraphProbe, ManagedProcess, node_command
from bifr_model.config import default_config
from bifr_model.prediction import model_cycle
from bifr_model.normalization import thrust_scale
from bifr_msgs.msg import BenchState, MarkerFrame, StroboscopeFrequency

pytestmark = pytest.mark.slow


def _truth_columns(messages: list[BenchState], name: str) -> tuple[np.ndarray, np.ndarray]:
    times = np.concatenate([to_seconds(m.header.stamp) + np.arange(len(m.thrust)) * m.sample_period
                            for m in messages])
    return times, np.concatenate([np.asarray(getattr(m, name)) for m in messages])


def _whole_cycles(times: np.ndarray, start: float, frequency: float) -> np.ndarray:
    """Mask of the samples in the largest whole number of periods after ``start``."""
    cycles = math.floor((times[-1] - start) * frequency)
    return (times >= start) & (times < start + cycles / frequency)


@contextlib.contextmanager
def _graph(log_dir: Path, setup: str, model: str, extra: dict[str, object] | None = None,
           sensors: tuple[str, ...] = ('load_cell', 'pendulum', 'mocap', 'stroboscope')):
    with contextlib.ExitStack() as stack:
        processes = {}
        for name in sensors:
            processes[name] = stack.enter_context(ManagedProcess(
                node_command(name, {'robot_model': model}), log_dir / f'{name}.log'))
        params = {'setup': setup, 'robot_model': model, **(extra or {})}
        processes['bench_sim'] = stack.enter_context(ManagedProcess(
            node_command('bench_sim', params), log_dir / 'bench_sim.log'))
        yield processes


def test_every_topic_at_its_rate_with_monotonic_stamps(log_dir: Path) -> None:
    expected = {'load_cell/wrench': (WrenchStamped, 1000.0),
                'pendulum/joint_states': (JointState, 1000.0),
                'mocap/markers': (MarkerFrame, 200.0),
                'stroboscope/frequency': (StroboscopeFrequency, 2.0),
                'bench/state': (BenchState, 100.0)}
    with GraphProbe() as probe, _graph(log_dir, 'oscillatory', 'A', {'start_delay': 0.0}):
        collectors = {topic: probe.subscribe('/' + topic, cls) for topic, (cls, _) in
                      expected.items()}
        probe.spin_until(lambda: all(c.messages for c in collectors.values()), 30,
                         'a first message on every topic')
        probe.spin_for(6.0)
    for topic, (_, rate) in expected.items():
        collector = collectors[topic]
        stamps = np.array([to_seconds(m.header.stamp) for m in collector.messages])
        assert np.all(np.diff(stamps) > 0), f'{topic}: stamps not increasing'
        received = np.array(collector.receive_times)
        window = (received >= received[0] + 1.0) & (received <= received[-1])
        span = received[window][-1] - received[window][0]
        count = np.count_nonzero(window) - 1
        if rate >= 100:
            assert count / span == pytest.approx(rate, rel=0.02), topic
            assert (len(stamps) - 1) / (stamps[-1] - stamps[0]) == pytest.approx(rate, rel=1e-6)
        else:
            periods = np.diff(stamps)
            np.testing.assert_allclose(periods, 1.0 / rate, rtol=1e-6)


def test_fixed_test_mean_load_cell_force_after_tare(log_dir: Path) -> None:
    model, frequency = 'A', 6.0
    with GraphProbe() as probe, _graph(log_dir, 'fixed', model,
                                       {'start_delay': 4.0, 'spin_up_time': 1.0},
                                       sensors=('load_cell',)):
        wrench = probe.subscribe('/load_cell/wrench', WrenchStamped)
        state = probe.subscribe('/bench/state', BenchState)
        tare = probe.node.create_client(Trigger, '/load_cell/tare')
        probe.spin_until(lambda: len(wrench.messages) > 300 and tare.service_is_ready(), 30,
                         'readings at rest and the tare service')
        future = tare.call_async(Trigger.Request())
        probe.spin_until(future.done, 10, 'the tare')
        assert future.result().success, future.result().message
        assert state.messages[-1].flapping_frequency == 0.0, 'the tare must happen at rest'
        tared_after = to_seconds(wrench.messages[-1].header.stamp)

        def full_speed_since() -> float:
            full = [to_seconds(m.header.stamp) for m in state.messages
                    if m.flapping_frequency >= frequency - 1e-9]
            return full[-1] - full[0] if full else 0.0

        probe.spin_until(lambda: full_speed_since() > 5.0, 40, '5 s at full speed')
    times = np.array([to_seconds(m.header.stamp) for m in wrench.messages])
    force = np.array([m.wrench.force.x for m in wrench.messages])
    full_speed = min(to_seconds(m.header.stamp) for m in state.messages
                     if m.flapping_frequency >= frequency - 1e-9)
    steady = _whole_cycles(times, full_speed + 0.5, frequency) & (times > tared_after)
    assert np.count_nonzero(steady) > 4000
    config = default_config(model)
    cycle = model_cycle(config, frequency=frequency)
    expected = cycle.mean_ct0 * thrust_scale(config.robot, config.bench.air_density, frequency)
    assert np.mean(force[steady]) == pytest.approx(expected, rel=0.01)


def test_bad_parameters_stop_the_node_with_a_named_error(log_dir: Path, tmp_path: Path) -> None:
    import yaml
    from bifr_bench.config import default_config_path

    content = yaml.safe_load(default_config_path('A').read_text())
    negative_mass = tmp_path / 'negative_mass.yaml'
    content['robot']['mass'] = -0.005
    negative_mass.write_text(yaml.safe_dump(content))
    content['robot']['mass'] = 0.005
    zero_rod = tmp_path / 'zero_rod.yaml'
    content['bench']['rod_length'] = 0.0
    zero_rod.write_text(yaml.safe_dump(content))
    cases = [({'config_file': negative_mass}, r'robot\.mass.*-0\.005'),
             ({'config_file': zero_rod}, r'bench\.rod_length.*0'),
             ({'robot_model': 'C'}, r"'robot_model' = 'C' is not allowed: one of 'A', 'B'"),
             ({'frequency': 0.0}, r"'frequency' = 0\.0 is not allowed: \(0, 100\]"),
             ({'frequency': -2}, r"'frequency' = -2\.0 is not allowed")]
    for k, (params, message) in enumerate(cases):
        with ManagedProcess(node_command('bench_sim', params), log_dir / f'bad_{k}.log') as node:
            assert node.wait(timeout=30) == 2, node.output()
            assert __import__('re').search(message, node.output()), node.output()
