"""The virtual bench and the four sensor nodes as separate processes over real DDS."""

from __future__ import annotations

import contextlib
import math
import time
from pathlib import Path

import numpy as np
import pytest
from bifr_model.config import load_config
from bifr_model.normalization import thrust_scale
from bifr_model.prediction import model_cycle
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import WrenchStamped
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from bifr_bench.config import bench_config_path
from bifr_bench.estimation.markers import flapping_angle_from_markers
from bifr_bench.ros.time import to_nanoseconds, to_seconds
from bifr_bench.testing import GraphProbe, ManagedProcess, node_command, reliable_qos
from bifr_msgs.msg import BenchState, MarkerFrame, StroboscopeFrequency

pytestmark = pytest.mark.slow

# A reader history that holds a whole run at 1 kHz (a minute): the probe (one Python
# thread) may lag on a loaded machine, and a reader whose history is full drops the oldest
# samples; DDS stores and acknowledges what arrives whatever the probe's pace.
_WHOLE_RUN = reliable_qos(depth=60_000)


def _bench_config(model: str):
    """The configuration the nodes run with (the installed per-robot file)."""
    return load_config(bench_config_path(model))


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


def _node_reports(messages: list[DiagnosticArray], node: str) -> list[dict[str, str]]:
    """The key/values of every /diagnostics status of ``node``, in the order received."""
    return [{v.key: v.value for v in status.values} for message in messages
            for status in message.status if status.name.lstrip('/') == node]


def test_every_topic_at_its_rate_with_monotonic_stamps(log_dir: Path) -> None:
    """Rates are judged by the header stamps, losses by counts against each publisher's own.

    Receive times say nothing about a rate: DDS delivers in bursts (a reliable writer's
    repairs, a reader catching up), so a window of receive times holds several per cent more
    or fewer messages than were sampled in it. The stamps are the sample clock; the sensor
    nodes' diagnostics count what they published. The probe matches every sensor before the
    bench starts, so each sensor's whole output must arrive: received == published.
    """
    sensors = {'load_cell': ('load_cell/wrench', WrenchStamped, 1000.0),
               'pendulum': ('pendulum/joint_states', JointState, 1000.0),
               'mocap': ('mocap/markers', MarkerFrame, 200.0),
               'stroboscope': ('stroboscope/frequency', StroboscopeFrequency, 2.0)}
    duration, state_period = 8.0, 0.01   # s of bench time; s per BenchState message
    with GraphProbe() as probe, contextlib.ExitStack() as stack:
        collectors = {node: probe.subscribe('/' + topic, cls, _WHOLE_RUN, raw=True)
                      for node, (topic, cls, _) in sensors.items()}
        state = probe.subscribe('/bench/state', BenchState, _WHOLE_RUN, raw=True)
        diagnostics = probe.subscribe('/diagnostics', DiagnosticArray)
        for name in sensors:
            stack.enter_context(ManagedProcess(node_command(name, {'robot_model': 'A'}),
                                               log_dir / f'{name}.log'))
        probe.spin_until(lambda: all(c.matched for c in collectors.values()), 30,
                         'the probe matched to every sensor')
        bench = stack.enter_context(ManagedProcess(node_command('bench_sim', {
            'setup': 'oscillatory', 'robot_model': 'A', 'start_delay': 0.0,
            'duration': duration}), log_dir / 'bench_sim.log'))
        # bench_sim ends after `duration` s of bench time, however slow the machine.
        probe.spin_until(lambda: bench.poll() is not None, 120, 'the end of the bench run')
        assert bench.poll() == 0, bench.output()[-3000:]

        def final_count(node: str) -> int | None:
            """The node's published count once two reports agree (its stream has ended)."""
            counts = [int(r['published_samples']) for r in _node_reports(diagnostics.messages,
                                                                         node)]
            return counts[-1] if len(counts) >= 2 and counts[-1] == counts[-2] else None

        def all_delivered() -> bool:
            finals = {node: final_count(node) for node in sensors}
            return all(n is not None and len(collectors[node].messages) >= n
                       for node, n in finals.items())

        try:
            probe.spin_until(all_delivered, 60, 'every published sample delivered')
        except TimeoutError as error:
            counts = {node: (len(collectors[node].messages), final_count(node))
                      for node in sensors}
            raise AssertionError(f'(received, published) per sensor: {counts}') from error
    for node, (topic, _, rate) in sensors.items():
        reports = _node_reports(diagnostics.messages, node)
        published = int(reports[-1]['published_samples'])
        messages = collectors[node].decoded()
        assert len(messages) == published, f'{topic}: {len(messages)} of {published} received'
        stamps = np.array([to_nanoseconds(m.header.stamp) for m in messages])
        periods = np.diff(stamps)
        assert np.all(periods > 0), f'{topic}: stamps not increasing'
        # The sample clock: every period is the nominal one (to the stamps' rounding to
        # 1 ns), so the rate over the whole run is exact and no sample is missing.
        np.testing.assert_allclose(periods, 1e9 / rate, rtol=0, atol=2, err_msg=topic)
        # A sensor that discovered the bench late missed its first batches (not a loss:
        # it never published them); what it did publish spans most of the run.
        assert (stamps[-1] - stamps[0]) * 1e-9 >= duration / 2, f'{topic}: {len(stamps)}'
        values = reports[-1]
        assert float(values['configured_rate_hz']) == rate
        assert values['invalid_samples'] == '0'
        # The node's own achieved rate, reported over the elapsed second: a report taken
        # while the stream ran (its count grew since the previous one and the next). The
        # median, because a report whose second holds the stream's start or end is partial.
        counts = [int(r['published_samples']) for r in reports]
        streaming = [reports[k] for k in range(1, len(reports) - 1)
                     if counts[k - 1] > 0 and counts[k + 1] > counts[k] > counts[k - 1]]
        if rate >= 100:
            assert len(streaming) >= 3, f'{node}: {len(streaming)} reports while streaming'
            achieved = [float(r['achieved_rate_hz']) for r in streaming]
            assert np.median(achieved) == pytest.approx(rate, rel=0.05), node
            assert np.median([float(r['last_sample_age_s']) for r in streaming]) < 0.5, node
    # The ground truth: batches of 10 samples every 10 ms of bench time, none missing after
    # the first one received (the probe may match bench_sim after its first messages).
    truth = state.decoded()
    motor_times = np.array([m.motor_time for m in truth])
    np.testing.assert_allclose(np.diff(motor_times), state_period, atol=1e-9)
    assert motor_times[-1] == pytest.approx(duration - state_period, abs=1e-9)
    assert all(len(m.thrust) == 10 for m in truth)
    stamps = np.array([to_nanoseconds(m.header.stamp) for m in truth])
    np.testing.assert_allclose(np.diff(stamps), state_period * 1e9, rtol=0, atol=2)


def test_fixed_test_mean_load_cell_force_after_tare(log_dir: Path) -> None:
    model, frequency = 'A', 6.0
    with GraphProbe() as probe, _graph(log_dir, 'fixed', model,
                                       {'autostart': False, 'spin_up_time': 1.0},
                                       sensors=('load_cell',)):
        wrench = probe.subscribe('/load_cell/wrench', WrenchStamped, _WHOLE_RUN, raw=True)
        state = probe.subscribe('/bench/state', BenchState, _WHOLE_RUN)
        tare = probe.node.create_client(Trigger, '/load_cell/tare')
        start_motor = probe.node.create_client(Trigger, '/bench_sim/start_motor')
        probe.spin_until(lambda: len(wrench.messages) > 300 and tare.service_is_ready()
                         and start_motor.service_is_ready(), 30,
                         'readings at rest and the services')
        for client in (tare, start_motor):
            answer = probe.call(client, Trigger.Request(), 30)
            assert answer.success, answer.message
        tared_after = time.monotonic()

        def full_speed_since() -> float:
            full = [to_seconds(m.header.stamp) for m in state.messages
                    if m.flapping_frequency >= frequency - 1e-9]
            return full[-1] - full[0] if full else 0.0

        probe.spin_until(lambda: full_speed_since() > 5.0, 40, '5 s at full speed')
    readings = wrench.decoded()
    times = np.array([to_seconds(m.header.stamp) for m in readings])
    assert np.max(np.diff(times)) < 1.5e-3, 'no load-cell reading lost'
    force = np.array([m.wrench.force.x for m in readings])
    # Readings received after the tare's answer are tared.
    tared = np.array(wrench.receive_times) > tared_after
    full_speed = min(to_seconds(m.header.stamp) for m in state.messages
                     if m.flapping_frequency >= frequency - 1e-9)
    steady = _whole_cycles(times, full_speed + 0.5, frequency) & tared
    assert np.count_nonzero(steady) >= 3000   # 3 s of readings at full speed
    config = _bench_config(model)
    cycle = model_cycle(config, frequency=frequency)
    expected = cycle.mean_ct0 * thrust_scale(config.robot, config.bench.air_density, frequency)
    assert np.mean(force[steady]) == pytest.approx(expected, rel=0.01)


@pytest.mark.parametrize('model', ['A', 'B'])
def test_oscillatory_moment_balance_and_periodic_vibration(log_dir: Path, model: str) -> None:
    config = _bench_config(model)
    frequency = config.bench.flapping_frequency
    settle = 8.0    # s after the motor starts: 2 s spin-up, then the transient decays (≈1 s)
    with GraphProbe() as probe, _graph(log_dir, 'oscillatory', model, {'start_delay': 0.0,
                                                                       'mount': 'rigid'},
                                       sensors=('pendulum', 'mocap')):
        encoder = probe.subscribe('/pendulum/joint_states', JointState, _WHOLE_RUN, raw=True)
        markers = probe.subscribe('/mocap/markers', MarkerFrame, _WHOLE_RUN, raw=True)
        state = probe.subscribe('/bench/state', BenchState, _WHOLE_RUN)
        probe.spin_until(lambda: bool(state.messages), 30, 'the bench state')
        epoch = _epoch(state.messages)
        probe.spin_until(lambda: to_seconds(state.messages[-1].header.stamp)
                         > epoch + settle + 3.2, 60, '3 s of steady vibration')
    encoder_messages, marker_messages = encoder.decoded(), markers.decoded()
    truth_t, thrust = _truth_columns(state.messages, 'thrust')
    _, truth_gamma = _truth_columns(state.messages, 'pendulum_angle')
    _, truth_phi = _truth_columns(state.messages, 'flapping_angle')
    steady_truth = _whole_cycles(truth_t, epoch + settle, frequency)
    times = np.array([to_seconds(m.header.stamp) for m in encoder_messages])
    assert np.max(np.diff(times)) < 1.5e-3, 'no encoder sample lost'
    gamma = np.array([m.position[0] for m in encoder_messages])
    steady = _whole_cycles(times, epoch + settle, frequency)
    weight = (config.robot.mass + config.bench.rod_mass / 2) * config.bench.gravity
    mean_thrust = np.mean(thrust[steady_truth])
    assert weight * np.mean(np.sin(gamma[steady])) == pytest.approx(mean_thrust, rel=0.01)
    # The encoder reads the vibration the bench makes, to its count: the hinge angle of the
    # same instant within the quantization (a count is 2π/65536; rounding errs by 1/√12 of
    # one in RMS). (Whether the vibration is periodic is the physics' own test.)
    count = 2 * np.pi / 65536
    vibration = gamma[steady] - np.mean(gamma[steady])
    assert np.ptp(vibration) > 5 * count, 'the vibration is well above a count'
    true_gamma = np.interp(times[steady], truth_t, truth_gamma)
    assert np.sqrt(np.mean((gamma[steady] - true_gamma) ** 2)) < 0.5 * count

    # Mocap geometry, in the tracker's frame.
    positions = np.array([[[k.position.x, k.position.y, k.position.z] for k in m.markers]
                          for m in marker_messages])
    frame_t = np.array([to_seconds(m.header.stamp) for m in marker_messages])
    rod = np.linalg.norm(positions[:, 1] - positions[:, 0], axis=1)
    assert np.std(rod) < 3e-4 and np.mean(rod) == pytest.approx(0.25, abs=2e-4)
    horizon = positions[:, 4:6]
    assert np.max(np.std(horizon, axis=0)) < 2e-4
    # φ from markers 3 & 4 by the estimator's own geometry (docs/interfaces.md).
    phi = flapping_angle_from_markers(positions)
    expected_phi = np.interp(frame_t, truth_t, truth_phi)
    covered = (frame_t >= truth_t[0]) & (frame_t <= truth_t[-1])
    # 0.1 mm noise on markers 70 mm apart: a few mrad.
    assert np.sqrt(np.mean((phi - expected_phi)[covered] ** 2)) < 5e-3
    assert covered.sum() > 500


def _epoch(states: list[BenchState]) -> float:
    """Stamp of the motor's start."""
    return to_seconds(states[0].header.stamp) - states[0].motor_time


def test_csv_source_replays_a_lab_file_with_its_timing(log_dir: Path) -> None:
    from ament_index_python.packages import get_package_share_directory

    from bifr_bench.sources.lab_files import read_encoder

    path = Path(get_package_share_directory('bifr_bench')) / 'examples' / 'encoder.csv'
    file_times, file_angles = read_encoder(path)
    with GraphProbe() as probe:
        encoder = probe.subscribe('/pendulum/joint_states', JointState)
        with ManagedProcess(node_command('pendulum', {'source': 'csv', 'csv_file': path,
                                                'wait_for_subscribers': 1}),
                            log_dir / 'pendulum.log'):
            probe.spin_until(lambda: len(encoder.messages) == len(file_times), 30,
                             'every sample of the file')
    stamps = np.array([to_nanoseconds(m.header.stamp) for m in encoder.messages])
    np.testing.assert_allclose((stamps - stamps[0]) * 1e-9, file_times - file_times[0],
                               atol=1e-9)
    np.testing.assert_array_equal([m.position[0] for m in encoder.messages], file_angles)
    # Paced at the file's timing: never a sample before its stamp (the stamps are the node's
    # system clock, as receive_wall is), and not systematically late. (A window of receive
    # times would measure DDS's bursts, not the pacing.)
    lateness = np.array(encoder.receive_wall) - stamps * 1e-9
    assert np.min(lateness) > -1e-3
    assert np.median(lateness) < 0.25


def test_bad_parameters_stop_the_node_with_a_named_error(log_dir: Path, tmp_path: Path) -> None:
    import yaml
    from bifr_model.config import read_document

    from bifr_bench.config import bench_config_path

    content = read_document(bench_config_path('A'))
    negative_mass = tmp_path / 'negative_mass.yaml'
    content['robot']['mass'] = -0.005
    negative_mass.write_text(yaml.safe_dump(content))
    content['robot']['mass'] = 0.005
    zero_rod = tmp_path / 'zero_rod.yaml'
    content['bench']['rod_length'] = 0.0
    zero_rod.write_text(yaml.safe_dump(content))
    cases = [({'config_file': negative_mass}, r'robot\.mass.*-0\.005'),
             ({'config_file': zero_rod}, r'bench\.rod_length.*0'),
             ({'robot_model': 'C'}, r"'robot_model' = 'C' is not allowed: allowed one of 'A', "
                                    r"'B'"),
             ({'frequency': 0.0}, r"'frequency' = 0\.0 is out of range: allowed numbers in "
                                  r"\[0\.1, 100\]"),
             ({'frequency': -2}, r"'frequency' = -2 is out of range")]
    for k, (params, message) in enumerate(cases):
        with ManagedProcess(node_command('bench_sim', params), log_dir / f'bad_{k}.log') as node:
            assert node.wait(timeout=30) == 2, node.output()
            assert __import__('re').search(message, node.output()), node.output()
