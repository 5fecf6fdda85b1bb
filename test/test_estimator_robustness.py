"""The estimator node under the real world's faults, injected by a test publisher.

A test process publishes a recorded-like oscillatory run (virtual-bench physics through the
sensor models) with faults on purpose — NaN samples, the wing markers occluded for a cycle,
an out-of-order and a duplicated stamp, every sensor stopping for 2 s — and checks that the
node keeps publishing, that its diagnostics count exactly what was injected, and that the
clean cycles after the faults are correct.
"""

from __future__ import annotations

import contextlib
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from bifr_model.bench_physics import Bench
from bifr_model.config import load_config
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rclpy.publisher import Publisher
from sensor_msgs.msg import JointState

from bifr_bench.config import bench_config_path
from bifr_bench.ros.qos import SENSOR_QOS
from bifr_bench.ros.time import to_seconds, to_stamp
from bifr_bench.sensors.encoder import quantize_angle
from bifr_bench.sensors.mocap import MARKER_IDS, MocapModel, MocapSettings
from bifr_bench.testing import (
    Collector,
    GraphProbe,
    ManagedProcess,
    node_command,
    wait_for_the_cycles_of,
)
from bifr_msgs.msg import CycleKinematics, Marker, MarkerFrame, MeanThrust

pytestmark = pytest.mark.slow

DURATION = 17.0          # s of data
NAN_AT = 8.0             # five encoder samples are NaN from here
OCCLUDED = (9.0, 9.2)    # markers 3 and 4 hidden (more than a cycle at 6 Hz)
OUT_OF_ORDER_AT = 10.0   # an extra encoder sample stamped 50 ms in the past
DUPLICATE_AT = 10.5      # an extra encoder sample with the stamp of the previous one
STOPPED = (11.0, 13.0)   # no sensor publishes, for 2 s of data and of wall time


def _recording(model: str) -> dict[str, np.ndarray]:
    config = load_config(bench_config_path(model))
    samples = Bench(config, 'oscillatory', dt=1e-3, mount='rigid').advance(int(DURATION * 1000))
    mocap = MocapModel(MocapSettings(rod_marker_distances=(0.05, 0.30),
                                     wing_marker_distances=(0.01, 0.08),
                                     horizon_markers=((-0.1, 0.05, -0.55), (0.1, 0.05, -0.55))),
                       config.bench.rod_length, seed=1)
    frames = slice(4, None, 5)
    positions, visible = mocap.frames(samples.time[frames], samples.pendulum_angle[frames],
                                      samples.flapping_angle[frames])
    return {'time': samples.time, 'gamma': quantize_angle(samples.pendulum_angle, 65536),
            'delta_v': samples.delta_v, 'thrust': samples.thrust,
            'frame_time': samples.time[frames], 'positions': positions, 'visible': visible}


def _joint_state(origin_ns: int, t: float, angle: float) -> JointState:
    message = JointState(name=['pendulum_hinge'], position=[angle])
    message.header.stamp = to_stamp(t, origin_ns)
    return message


def _frame(origin_ns: int, t: float, positions: np.ndarray, visible: np.ndarray) -> MarkerFrame:
    message = MarkerFrame()
    message.header.stamp = to_stamp(t, origin_ns)
    message.header.frame_id = 'mocap'
    for marker_id, position, seen in zip(MARKER_IDS, positions, visible, strict=True):
        marker = Marker(id=int(marker_id), visible=bool(seen))
        if seen:
            marker.position.x, marker.position.y, marker.position.z = map(float, position)
        else:
            marker.position.x = marker.position.y = marker.position.z = float('nan')
        message.markers.append(marker)
    return message


def _statuses(messages: list[DiagnosticArray]) -> int:
    return sum(s.name.endswith('estimator') for m in messages for s in m.status)


def _last_values(messages: list[DiagnosticArray]) -> dict[str, str]:
    status = [s for m in messages for s in m.status if s.name.endswith('estimator')][-1]
    return {v.key: v.value for v in status.values}


@dataclass(frozen=True)
class FedEstimator:
    """An oscillatory estimator node fed by the probe, and what the test sees of it.

    Attributes:
        probe: the test's node (spins the collectors).
        estimator: the estimator's process.
        encoder: the probe's publisher of /pendulum/joint_states (JointState).
        mocap: the probe's publisher of /mocap/markers (MarkerFrame).
        means: collector of /estimator/mean_thrust.
        cycles: collector of /estimator/cycles.
        diagnostics: collector of /diagnostics.
    """

    probe: GraphProbe
    estimator: ManagedProcess
    encoder: Publisher
    mocap: Publisher
    means: Collector
    cycles: Collector
    diagnostics: Collector


@contextlib.contextmanager
def _estimator_fed_by_probe(log_dir: Path, model: str,
                            **parameters: object) -> Iterator[FedEstimator]:
    """An oscillatory estimator node, the probe's encoder and mocap publishers matched to
    it, and the probe's collectors of its means, cycles and diagnostics."""
    with GraphProbe() as probe, ManagedProcess(
            node_command('estimator', {'setup': 'oscillatory', 'robot_model': model,
                                       'mount': 'rigid', **parameters}),   # the recording's
            log_dir / 'estimator.log') as estimator:
        encoder = probe.node.create_publisher(JointState, '/pendulum/joint_states', SENSOR_QOS)
        mocap = probe.node.create_publisher(MarkerFrame, '/mocap/markers', SENSOR_QOS)
        means = probe.subscribe('/estimator/mean_thrust', MeanThrust)
        cycles = probe.subscribe('/estimator/cycles', CycleKinematics)
        diagnostics = probe.subscribe('/diagnostics', DiagnosticArray)
        probe.spin_until(lambda: encoder.get_subscription_count() > 0
                         and mocap.get_subscription_count() > 0 and means.matched > 0
                         and cycles.matched > 0, 30, 'the estimator')
        yield FedEstimator(probe, estimator, encoder, mocap, means, cycles, diagnostics)


def test_faults_are_counted_and_the_estimates_recover(log_dir: Path) -> None:
    model = 'A'
    data = _recording(model)
    frame_visible = data['visible'].copy()
    occluded = (data['frame_time'] >= OCCLUDED[0]) & (data['frame_time'] < OCCLUDED[1])
    frame_visible[np.ix_(occluded, [2, 3])] = False
    stopped = lambda t: STOPPED[0] <= t < STOPPED[1]  # noqa: E731

    # Stale after 0.5 s, well inside the 2 s stop (the node's default, 2 s, is sized for
    # streams lagging on a loaded machine).
    with _estimator_fed_by_probe(log_dir, model, staleness_timeout=0.5) as fed:
        probe, encoder, mocap = fed.probe, fed.encoder, fed.mocap
        means, cycles, diagnostics = fed.means, fed.cycles, fed.diagnostics
        origin_ns = time.time_ns()
        k = j = 0
        nan_left = 5
        injected = {'out_of_order': False, 'duplicate': False}
        # Real time: the node judges staleness against its clock.
        start = time.monotonic()
        while k < len(data['time']):
            now = time.monotonic() - start
            while k < len(data['time']) and data['time'][k] <= now:
                t = float(data['time'][k])
                if stopped(t):
                    k += 1
                    continue
                angle = float(data['gamma'][k])
                if t >= NAN_AT and nan_left:
                    angle, nan_left = float('nan'), nan_left - 1
                encoder.publish(_joint_state(origin_ns, t, angle))
                if t >= OUT_OF_ORDER_AT and not injected['out_of_order']:
                    encoder.publish(_joint_state(origin_ns, t - 0.05, angle))
                    injected['out_of_order'] = True
                if t >= DUPLICATE_AT and not injected['duplicate']:
                    encoder.publish(_joint_state(origin_ns, t, angle))
                    injected['duplicate'] = True
                k += 1
            while j < len(data['frame_time']) and data['frame_time'][j] <= now:
                if stopped(float(data['frame_time'][j])):
                    j += 1
                    continue
                mocap.publish(_frame(origin_ns, float(data['frame_time'][j]),
                                     data['positions'][j], frame_visible[j]))
                j += 1
            probe.spin_for(0.005)
        probe.spin_until(lambda: any(to_seconds(m.header.stamp) - origin_ns * 1e-9 > 16.0
                                     for m in means.messages), 20, 'means after the restart')
        # Its diagnostics after the restart: wait for the next status.
        seen = _statuses(diagnostics.messages)
        probe.spin_until(lambda: _statuses(diagnostics.messages) > seen, 20,
                         "the estimator's next diagnostics")
        assert fed.estimator.poll() is None, 'the estimator must keep running'
        last = means.messages[-1]
        wait_for_the_cycles_of(probe, last, cycles)

    values = _last_values(diagnostics.messages)
    assert values['encoder.dropped.nan'] == '5'
    assert values['encoder.dropped.out_of_order'] == '1'
    assert values['encoder.dropped.duplicate_stamp'] == '1'
    assert values['marker_3.occluded'] == str(np.count_nonzero(occluded))
    assert values['marker_4.occluded'] == str(np.count_nonzero(occluded))
    assert int(values['encoder.gaps']) >= 1 and int(values['markers.gaps']) >= 1
    # While the sensors were stopped, the node said so.
    assert any(s.level == DiagnosticStatus.WARN and 'stale' in s.message
               for m in diagnostics.messages for s in m.status if s.name.endswith('estimator'))

    # The clean cycles after the restart: the mean restarted and is right again.
    origin = origin_ns * 1e-9
    assert to_seconds(last.header.stamp) - origin > STOPPED[1], 'no mean after the stop'
    clean = [c for c in cycles.messages if c.steady and c.cycle_index <= last.last_cycle_index
             and to_seconds(c.header.stamp) - origin > STOPPED[1]]
    assert clean
    first = to_seconds(clean[0].header.stamp) - origin
    end = to_seconds(clean[-1].header.stamp) - origin + clean[-1].period
    window = (data['time'] >= first) & (data['time'] < end)
    assert last.thrust == pytest.approx(np.mean(data['thrust'][window]), rel=0.01)
    for cycle in clean:
        grid = to_seconds(cycle.header.stamp) - origin + np.asarray(cycle.phase) * cycle.period
        true = np.interp(grid, data['time'], data['delta_v'])
        error = np.sqrt(np.mean((np.asarray(cycle.delta_v) - true) ** 2))
        assert error < 0.05 * (true.max() - true.min()) / 2


def test_a_clock_that_goes_back_restarts_the_estimator(log_dir: Path) -> None:
    """The sensors' clock jumps 60 s back mid-run (a restarted simulation, a looped
    recording): the node starts its core afresh on the new clock, says so, and publishes
    steady cycles and means stamped on it."""
    data = _recording('A')
    jump_at, jump = 8.0, 60.0   # s of data; s back
    with _estimator_fed_by_probe(log_dir, 'A') as fed:
        probe, encoder, mocap = fed.probe, fed.encoder, fed.mocap
        means, cycles, diagnostics = fed.means, fed.cycles, fed.diagnostics
        origin_ns = time.time_ns()
        back = lambda t: t - jump if t >= jump_at else t  # noqa: E731
        k = j = 0
        start = time.monotonic()
        while k < len(data['time']):
            now = time.monotonic() - start
            while k < len(data['time']) and data['time'][k] <= now:
                encoder.publish(_joint_state(origin_ns, back(float(data['time'][k])),
                                             float(data['gamma'][k])))
                k += 1
            while j < len(data['frame_time']) and data['frame_time'][j] <= now:
                t = float(data['frame_time'][j])
                mocap.publish(_frame(origin_ns, back(t), data['positions'][j],
                                     data['visible'][j]))
                j += 1
            probe.spin_for(0.005)
        origin = origin_ns * 1e-9
        new_clock = lambda m: to_seconds(m.header.stamp) - origin < 0  # noqa: E731
        probe.spin_until(lambda: any(new_clock(c) and c.steady for c in cycles.messages)
                         and any(m.last_cycle_index >= 0 and new_clock(m)
                                 for m in means.messages), 30, 'steady means on the new clock')
        seen = _statuses(diagnostics.messages)
        probe.spin_until(lambda: _statuses(diagnostics.messages) > seen, 20,
                         "the estimator's next diagnostics")
        assert fed.estimator.poll() is None, 'the estimator must keep running'
        last = means.messages[-1]
        wait_for_the_cycles_of(probe, last, cycles)
    assert _last_values(diagnostics.messages)['estimator_restarts'] == '1'
    assert 'went back: the estimator starts afresh' in fed.estimator.output()
    # On the new clock the mean is right again.
    clean = [c for c in cycles.messages if c.steady and new_clock(c)
             and c.cycle_index <= last.last_cycle_index][-last.cycle_count:]
    first = to_seconds(clean[0].header.stamp) - origin + jump
    end = to_seconds(clean[-1].header.stamp) - origin + jump + clean[-1].period
    window = (data['time'] >= first) & (data['time'] < end)
    assert last.thrust == pytest.approx(np.mean(data['thrust'][window]), rel=0.01)
