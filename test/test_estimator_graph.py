"""Estimator and model nodes against the virtual bench: real processes over real DDS."""

from __future__ import annotations

import contextlib
import math
import sys
from pathlib import Path

import numpy as np
import pytest
from bifr_model.config import load_config
from bifr_model.prediction import model_cycle, predict_cycle
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import WrenchStamped
from std_srvs.srv import Trigger

from bifr_bench.config import bench_config_path
from bifr_bench.ros.time import to_seconds
from bifr_bench.testing import GraphProbe, ManagedProcess, node_command, wait_for_the_cycles_of
from bifr_msgs.msg import BenchState, CycleKinematics, CyclePrediction, MeanThrust

pytestmark = pytest.mark.slow


def _run(log_dir: Path, setup: str, model: str, steady_cycles: int,
         cpu_hogs: int = 0, mount: str = 'rigid') -> dict[str, list]:
    """Run the whole graph until the estimator has ``steady_cycles`` steady cycles.

    ``cpu_hogs`` busy processes (one core each) run beside the graph; ``mount`` is given to
    bench_sim and the estimator alike ('': the config's compliant preset).
    """
    sensor = 'load_cell' if setup == 'fixed' else 'pendulum'
    chosen = {'mount': mount} if mount else {}   # (an empty value is no value on a command line)
    nodes = {sensor: {}, 'mocap': {}, 'stroboscope': {},
             'estimator': {'setup': setup, **chosen}, 'model': {},
             'bench_sim': {'setup': setup, 'autostart': False, **chosen}}
    with GraphProbe() as probe, contextlib.ExitStack() as stack:
        state = probe.subscribe('/bench/state', BenchState, raw=True)
        cycles = probe.subscribe('/estimator/cycles', CycleKinematics)
        means = probe.subscribe('/estimator/mean_thrust', MeanThrust)
        predictions = probe.subscribe('/model/prediction', CyclePrediction)
        diagnostics = probe.subscribe('/diagnostics', DiagnosticArray)
        for k in range(cpu_hogs):
            stack.enter_context(ManagedProcess([sys.executable, '-c', 'while True: pass'],
                                               log_dir / f'cpu_hog_{k}.log'))
        for name, params in nodes.items():
            stack.enter_context(ManagedProcess(node_command(name, {'robot_model': model,
                                                                   **params}),
                                               log_dir / f'{name}.log'))
        # As on the lab's bench: tare the load cell with the motor off, then start it.
        services = ['/bench_sim/start_motor'] + (['/load_cell/tare'] if setup == 'fixed' else [])
        clients = [probe.node.create_client(Trigger, name) for name in services]
        probe.spin_until(lambda: all(c.service_is_ready() for c in clients), 30, 'services')
        if setup == 'fixed':
            wrench = probe.subscribe('/load_cell/wrench', WrenchStamped, raw=True)
            probe.spin_until(lambda: len(wrench.messages) > 1000, 30, '1 s of readings at rest')
        for client in sorted(clients, key=lambda c: c.srv_name != '/load_cell/tare'):
            answer = probe.call(client, Trigger.Request(), 30)
            assert answer.success, answer.message
        try:
            probe.spin_until(lambda: len(means.messages) >= steady_cycles, 90,
                             f'{steady_cycles} steady cycles')
        except TimeoutError as error:
            last = [(s.message, {v.key: v.value for v in s.values})
                    for m in diagnostics.messages[-20:] for s in m.status
                    if s.name.endswith('estimator')]
            raise AssertionError(f'{len(cycles.messages)} cycles, {len(means.messages)} '
                                 f'means; the estimator said: {last[-3:]}') from error
        # The means up to this one are returned, not those that come while the test waits
        # below: each cycle they hold is here and has had its prediction waited for (the
        # model node answers in cycle order).
        count = len(means.messages)
        final = means.messages[count - 1]
        wait_for_the_cycles_of(probe, final, cycles)
        last = final.last_cycle_index
        probe.spin_until(lambda: any(p.cycle_index == last for p in predictions.messages), 10,
                         'the prediction of the last cycle')
        # The estimator's diagnostics after the last cycle: wait for its next status.
        seen = _statuses(diagnostics.messages, 'estimator')
        probe.spin_until(lambda: _statuses(diagnostics.messages, 'estimator') > seen, 20,
                         "the estimator's next diagnostics")
    return {'state': state.decoded(), 'cycles': cycles.messages, 'means': means.messages[:count],
            'predictions': predictions.messages, 'diagnostics': diagnostics.messages}


def _truth(states: list[BenchState], name: str) -> tuple[np.ndarray, np.ndarray]:
    times = np.concatenate([to_seconds(m.header.stamp) + np.arange(len(m.thrust))
                            * m.sample_period for m in states])
    return times, np.concatenate([np.asarray(getattr(m, name)) for m in states])


def _statuses(messages: list[DiagnosticArray], node: str) -> int:
    return sum(s.name.endswith(node) for m in messages for s in m.status)


def _diagnostic(messages: list[DiagnosticArray], node: str, key: str) -> str:
    values = [v.value for m in messages for s in m.status if s.name.endswith(node)
              for v in s.values if v.key == key]
    assert values, f'no diagnostics {key!r} from {node}'
    return values[-1]


def _last_mean_and_truth(run: dict[str, list], truth: str) -> tuple[MeanThrust, list, float]:
    """The last running mean, its steady cycles, and the true mean thrust over them."""
    mean = run['means'][-1]
    # The mean holds the consecutive steady cycles since its start (a gap restarts it).
    steady = [c for c in run['cycles'] if c.steady
              and mean.first_cycle_index <= c.cycle_index <= mean.last_cycle_index]
    start = to_seconds(steady[0].header.stamp)
    end = to_seconds(steady[-1].header.stamp) + steady[-1].period
    times, values = _truth(run['state'], truth)
    return mean, steady, float(np.mean(values[(times >= start) & (times < end)]))


def _check_model_node(run: dict[str, list], config_model: str) -> None:
    config = load_config(bench_config_path(config_model))
    by_index = {c.cycle_index: c for c in run['cycles']}
    checked = 0
    for prediction in run['predictions']:
        cycle = by_index.get(prediction.cycle_index)
        if cycle is None:
            continue
        offline = predict_cycle(config, cycle.phase, cycle.flapping_angle, cycle.period,
                                cycle.delta_v, max_harmonic=10)
        np.testing.assert_allclose(prediction.thrust_coefficient_no_vibration, offline.ct0,
                                   rtol=1e-9, atol=0)
        np.testing.assert_allclose(prediction.thrust_coefficient_with_vibration, offline.ctv,
                                   rtol=1e-9, atol=0)
        assert prediction.mean_thrust_coefficient_no_vibration == pytest.approx(
            offline.mean_ct0, rel=1e-9)
        assert prediction.relative_change == pytest.approx(offline.relative_change,
                                                           rel=1e-9, abs=1e-12)
        checked += 1
    assert checked >= 5


@pytest.mark.parametrize('model', ['A', 'B'])
def test_oscillatory_test_estimates(log_dir: Path, model: str) -> None:
    run = _run(log_dir, 'oscillatory', model, steady_cycles=12)
    config = load_config(bench_config_path(model))
    frequency = config.bench.flapping_frequency
    mean, steady, true_thrust = _last_mean_and_truth(run, 'thrust')
    assert mean.thrust == pytest.approx(true_thrust, rel=0.01)
    assert mean.flapping_frequency == pytest.approx(frequency, rel=0.005)
    assert mean.cycle_count == len(steady)
    assert not any(c.steady for c in run['cycles'][:3]), 'spin-up cycles are not steady'

    # Δv on the phase grid of each steady cycle against the true l·γ̇.
    times, delta_v = _truth(run['state'], 'delta_v')
    for cycle in steady:
        grid = to_seconds(cycle.header.stamp) + np.asarray(cycle.phase) * cycle.period
        true = np.interp(grid, times, delta_v)
        amplitude = (true.max() - true.min()) / 2
        error = np.sqrt(np.mean((np.asarray(cycle.delta_v) - true) ** 2))
        assert error < 0.05 * amplitude, f'cycle {cycle.cycle_index}'

    # γ from the markers agrees with the encoder within the sensors' noise: 0.1 mm on
    # markers 0.25 m apart is 0.6 mrad; the encoder count is 0.1 mrad.
    disagreement = float(_diagnostic(run['diagnostics'], 'estimator',
                                     'pendulum_angle.disagreement_rms'))
    assert disagreement < 2e-3
    _check_model_node(run, model)


@pytest.mark.parametrize('model', ['A', 'B'])
def test_oscillatory_test_on_the_compliant_mount(log_dir: Path, model: str) -> None:
    """The config's compliant preset: Δv from markers 1 & 2 is the robot's (within 5 % RMS
    of the true (l·γ̇ + q̇)·cos β over the steady cycles), the bending part is reported, and
    T̄ (corrected for the static deflection) is within its stated uncertainty of the truth."""
    run = _run(log_dir, 'oscillatory', model, steady_cycles=12, mount='')
    mean, steady, true_thrust = _last_mean_and_truth(run, 'thrust')
    assert mean.cycle_count == len(steady) >= 5   # (a restarted mean holds the cycles since)
    assert 'mount_stiffness' in list(mean.budget_terms)
    assert abs(mean.thrust - true_thrust) <= mean.thrust_uncertainty, (
        f'T̄ {mean.thrust:.6g} N, truth {true_thrust:.6g} N, u {mean.thrust_uncertainty:.3g} N')
    times, delta_v = _truth(run['state'], 'delta_v')
    errors, truths = [], []
    for cycle in steady:
        grid = to_seconds(cycle.header.stamp) + np.asarray(cycle.phase) * cycle.period
        true = np.interp(grid, times, delta_v)
        errors.append(np.asarray(cycle.delta_v) - true)
        truths.append(true)
    rms = float(np.sqrt(np.mean(np.square(truths))))
    error = float(np.sqrt(np.mean(np.square(errors))))
    assert error < 0.05 * rms, f'Δv error {error / rms:.2%} of its RMS'
    # The mount's own part, which the hinge encoder misses, is reported and is large.
    bending = float(_diagnostic(run['diagnostics'], 'estimator', 'delta_v.bending_rms'))
    assert bending > 0.5 * rms
    _check_model_node(run, model)


def test_fixed_test_estimates(log_dir: Path) -> None:
    model = 'A'
    run = _run(log_dir, 'fixed', model, steady_cycles=12)
    config = load_config(bench_config_path(model))
    mean, _, true_thrust = _last_mean_and_truth(run, 'mount_force')
    assert mean.thrust == pytest.approx(true_thrust, rel=0.01)
    expected = model_cycle(config, frequency=mean.flapping_frequency).mean_ct0
    assert mean.thrust_coefficient == pytest.approx(expected, rel=0.02)
    assert math.isfinite(mean.thrust_standard_error) and mean.thrust_standard_error > 0
    _check_model_node(run, model)


def test_steady_cycles_and_every_prediction_beside_a_cpu_hog(log_dir: Path) -> None:
    """A busy process takes one of the two cores: the estimator keeps up (it takes its
    queued samples in bulk), closes every cycle after the start complete, and the model
    node answers each one."""
    run = _run(log_dir, 'oscillatory', 'A', steady_cycles=20, cpu_hogs=1)
    mean, steady, true_thrust = _last_mean_and_truth(run, 'thrust')
    assert mean.thrust == pytest.approx(true_thrust, rel=0.01)
    assert mean.cycle_count == len(steady) >= 20
    first = steady[0].cycle_index
    later = [c for c in run['cycles'] if first <= c.cycle_index <= mean.last_cycle_index]
    # No cycle after the first steady one closed without a stream (a lost or stale input).
    incomplete = [c.cycle_index for c in later if not np.all(np.isfinite(c.delta_v))]
    assert not incomplete, f'cycles closed incomplete: {incomplete}'
    assert _diagnostic(run['diagnostics'], 'estimator', 'encoder.gaps') == '0'
    predicted = {p.cycle_index for p in run['predictions']}
    assert {c.cycle_index for c in later} <= predicted
    _check_model_node(run, 'A')
