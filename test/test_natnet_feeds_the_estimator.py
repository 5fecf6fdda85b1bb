"""The motion capture live over NatNet feeds the estimator as the simulated tracker does.

The virtual bench runs; a bridge in this test turns its ground truth into the tracker's
frames (the mocap sensor model, as ``source:=sim`` would) and streams them from the NatNet
emulator over loopback UDP, each with its capture time as the mid-exposure and sent when the
truth arrives (10–20 ms later); the mocap node reads them with ``source:=natnet``. The
estimator's results must be those the oscillatory test gives with the simulated tracker
(test_estimator_graph's bounds): T̄ on the truth within 1 %, Δv within 5 % of its amplitude,
and γ from the markers agreeing with the encoder within the sensors' noise.
"""

from __future__ import annotations

import contextlib
from pathlib import Path

import numpy as np
import pytest
from bifr_model.config import load_config
from diagnostic_msgs.msg import DiagnosticArray
from std_srvs.srv import Trigger

from bifr_bench.config import bench_config_path, node_section
from bifr_bench.parameters import from_parameters, parameters_of
from bifr_bench.ros.time import to_seconds
from bifr_bench.sensors.mocap import MocapModel, MocapSettings
from bifr_bench.sensors.sampling import TruthSampler
from bifr_bench.sources.natnet_emulator import NatNetEmulator
from bifr_bench.testing import GraphProbe, ManagedProcess, node_command, reliable_qos
from bifr_msgs.msg import BenchState, CycleKinematics, MeanThrust

pytestmark = pytest.mark.slow

MODEL = 'A'
IDS = [101, 102, 103, 104, 105, 106]


def _tracker() -> MocapModel:
    """The tracker model with the configuration's marker placement (as the mocap node)."""
    path = bench_config_path(MODEL)
    defaults = {p.name: p.default for p in parameters_of(MocapSettings)}
    settings = from_parameters(MocapSettings, defaults | node_section(path, 'sensors', 'mocap'))
    return MocapModel(settings, load_config(path).bench.rod_length, seed=5)


def _diagnostic(messages: list[DiagnosticArray], node: str, key: str) -> str:
    values = [v.value for m in messages for s in m.status if s.name.endswith(node)
              for v in s.values if v.key == key]
    assert values, f'no diagnostics {key!r} from {node}'
    return values[-1]


def test_natnet_markers_feed_the_estimator(log_dir: Path) -> None:
    tracker = _tracker()
    sampler = TruthSampler(tracker.settings.rate)
    emulator = NatNetEmulator((4, 1))
    nodes = {'pendulum': {}, 'stroboscope': {},
             # The rigid pendulum, bench and estimator alike (the source is what is tested).
             'estimator': {'setup': 'oscillatory', 'mount': 'rigid'},
             'mocap': {'source': 'natnet', 'natnet_command_port': emulator.command_port,
                       'natnet_marker_ids': str(IDS), 'natnet_keepalive_period': 0.2},
             'bench_sim': {'setup': 'oscillatory', 'autostart': False, 'mount': 'rigid'}}
    states: list[BenchState] = []
    sent = [0]

    def bridge(state: BenchState) -> None:
        import time

        states.append(state)
        emulator.serve_requests()
        t0 = to_seconds(state.header.stamp)
        times = t0 + np.arange(len(state.pendulum_angle)) * state.sample_period
        stamps, values = sampler.sample(times, np.column_stack(
            [state.pendulum_angle, state.flapping_angle]))
        positions, visible = tracker.frames(stamps, values[:, 0], values[:, 1])
        for stamp, frame, seen in zip(stamps, positions, visible, strict=True):
            emulator.send_frame(sent[0], IDS, np.nan_to_num(frame), ~seen, float(stamp),
                                time.time())
            sent[0] += 1

    with emulator, GraphProbe() as probe, contextlib.ExitStack() as stack:
        probe.node.create_subscription(BenchState, '/bench/state', bridge, reliable_qos())
        cycles = probe.subscribe('/estimator/cycles', CycleKinematics)
        means = probe.subscribe('/estimator/mean_thrust', MeanThrust)
        diagnostics = probe.subscribe('/diagnostics', DiagnosticArray)
        for name, params in nodes.items():
            stack.enter_context(ManagedProcess(node_command(name, {'robot_model': MODEL,
                                                                   **params}),
                                               log_dir / f'{name}.log'))
        probe.spin_until(lambda: emulator.requests > 0, 60, 'the mocap node connected')
        client = probe.node.create_client(Trigger, '/bench_sim/start_motor')
        probe.spin_until(client.service_is_ready, 30, 'the motor service')
        future = client.call_async(Trigger.Request())
        probe.spin_until(future.done, 30, 'the motor started')
        probe.spin_until(lambda: len(means.messages) >= 12, 120, '12 steady cycles')
        seen = len(diagnostics.messages)
        probe.spin_until(lambda: sum(s.name.endswith('estimator') for m in
                                     diagnostics.messages[seen:] for s in m.status) > 0, 20,
                         "the estimator's next diagnostics")

    mean = means.messages[-1]
    steady = [c for c in cycles.messages if c.steady
              and mean.first_cycle_index <= c.cycle_index <= mean.last_cycle_index]
    start = to_seconds(steady[0].header.stamp)
    end = to_seconds(steady[-1].header.stamp) + steady[-1].period
    times = np.concatenate([to_seconds(m.header.stamp) + np.arange(len(m.thrust))
                            * m.sample_period for m in states])
    thrust = np.concatenate([np.asarray(m.thrust) for m in states])
    delta_v = np.concatenate([np.asarray(m.delta_v) for m in states])
    assert mean.thrust == pytest.approx(float(np.mean(thrust[(times >= start)
                                                             & (times < end)])), rel=0.01)
    for cycle in steady:
        grid = to_seconds(cycle.header.stamp) + np.asarray(cycle.phase) * cycle.period
        true = np.interp(grid, times, delta_v)
        error = np.sqrt(np.mean((np.asarray(cycle.delta_v) - true) ** 2))
        assert error < 0.05 * (true.max() - true.min()) / 2, f'cycle {cycle.cycle_index}'
    # γ from the NatNet markers against the encoder: 0.1 mm noise on markers 0.25 m apart
    # is 0.6 mrad. (With the frames' mid-exposure set to their sending instead, 10–20 ms
    # late, the estimator found no 12 steady cycles within 120 s: checked once by hand.)
    assert float(_diagnostic(diagnostics.messages, 'estimator',
                             'pendulum_angle.disagreement_rms')) < 2e-3
    assert _diagnostic(diagnostics.messages, 'mocap', 'natnet_malformed_packets') == '0'
    assert _diagnostic(diagnostics.messages, 'mocap', 'natnet_latency_corrected') == 'True'
