"""What the tests of a live instrument source feeding the estimator share.

Each such test (test_natnet_feeds_the_estimator, test_serial_encoder_feeds_the_estimator)
runs the virtual bench, the estimator and the sensor nodes on the rigid pendulum, with one
sensor node reading a real transport instead of simulating; a bridge of the test turns the
bench's ground truth into what that instrument sends. :func:`run_bench_with_source` runs the
graph until 12 steady cycles and the estimator's next diagnostics;
:func:`check_estimates_against_truth` checks the estimator's results with
test_estimator_graph's bounds for the simulated sensors: T̄ on the truth within 1 %, Δv
within 5 % of its amplitude in every steady cycle, and γ from the markers agreeing with the
encoder within the sensors' noise.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from std_srvs.srv import Trigger

from bifr_bench.ros.time import to_seconds
from bifr_bench.testing import (
    Collector,
    GraphProbe,
    ManagedProcess,
    node_command,
    reliable_qos,
    wait_for_the_cycles_of,
)
from bifr_msgs.msg import BenchState, CycleKinematics, MeanThrust

MODEL = 'A'
STEADY_MEANS = 12   # running means to wait for (the estimator's K steady cycles and more)


@dataclass(frozen=True)
class SourceRun:
    """What the probe received from a run with a live source.

    Attributes:
        states: every /bench/state (the ground truth), in arrival order.
        cycles: /estimator/cycles.
        means: /estimator/mean_thrust.
        diagnostics: /diagnostics.
        last_mean: the last mean received, with every cycle it counts in ``cycles``.
    """

    states: list[BenchState]
    cycles: Collector
    means: Collector
    diagnostics: Collector
    last_mean: MeanThrust


def diagnostic(messages: list[DiagnosticArray], node: str, key: str) -> str:
    """The last value of the diagnostics ``key`` of the node whose status name ends ``node``."""
    values = [v.value for m in messages for s in m.status if s.name.endswith(node)
              for v in s.values if v.key == key]
    assert values, f'no diagnostics {key!r} from {node}'
    return values[-1]


def run_bench_with_source(log_dir: Path, source: str, source_parameters: Mapping[str, Any],
                          bridge: Callable[[BenchState], None],
                          connected: Callable[[Collector], bool], what: str) -> SourceRun:
    """Run the rigid oscillatory bench with ``source`` reading its live transport.

    Args:
        log_dir: where the nodes' logs go.
        source: the sensor node that reads the live transport ('mocap', 'pendulum').
        source_parameters: its parameters (the transport); the other sensor nodes simulate.
        bridge: called with every /bench/state: feeds the instrument's emulator.
        connected: on the /diagnostics collector: the source node is connected (the
            motor starts only then).
        what: the connection, for the time-out's message.
    """
    # The rigid pendulum, bench and estimator alike (the source is what is tested).
    nodes: dict[str, dict[str, Any]] = {
        'mocap': {}, 'pendulum': {}, 'stroboscope': {},
        'estimator': {'setup': 'oscillatory', 'mount': 'rigid'},
        'bench_sim': {'setup': 'oscillatory', 'autostart': False, 'mount': 'rigid'}}
    nodes[source] = dict(source_parameters)
    states: list[BenchState] = []

    def on_state(state: BenchState) -> None:
        states.append(state)
        bridge(state)

    with GraphProbe() as probe, contextlib.ExitStack() as stack:
        probe.node.create_subscription(BenchState, '/bench/state', on_state, reliable_qos())
        cycles = probe.subscribe('/estimator/cycles', CycleKinematics)
        means = probe.subscribe('/estimator/mean_thrust', MeanThrust)
        diagnostics = probe.subscribe('/diagnostics', DiagnosticArray)
        for name, params in nodes.items():
            stack.enter_context(ManagedProcess(node_command(name, {'robot_model': MODEL,
                                                                   **params}),
                                               log_dir / f'{name}.log'))
        probe.spin_until(lambda: connected(diagnostics), 60, what)
        client = probe.node.create_client(Trigger, '/bench_sim/start_motor')
        answer = probe.call(client, Trigger.Request(), 30)
        assert answer.success, answer.message
        probe.spin_until(lambda: len(means.messages) >= STEADY_MEANS, 120,
                         f'{STEADY_MEANS} steady cycles')
        seen = len(diagnostics.messages)
        probe.spin_until(lambda: sum(s.name.endswith('estimator') for m in
                                     diagnostics.messages[seen:] for s in m.status) > 0, 20,
                         "the estimator's next diagnostics")
        last_mean = means.messages[-1]
        wait_for_the_cycles_of(probe, last_mean, cycles)
    return SourceRun(states, cycles, means, diagnostics, last_mean)


def check_estimates_against_truth(run: SourceRun) -> None:
    """The last mean's T̄ and every steady cycle's Δv against the bench's truth, and γ from
    the markers against the encoder (test_estimator_graph's bounds)."""
    mean = run.last_mean
    steady = [c for c in run.cycles.messages if c.steady
              and mean.first_cycle_index <= c.cycle_index <= mean.last_cycle_index]
    start = to_seconds(steady[0].header.stamp)
    end = to_seconds(steady[-1].header.stamp) + steady[-1].period
    times = np.concatenate([to_seconds(m.header.stamp) + np.arange(len(m.thrust))
                            * m.sample_period for m in run.states])
    thrust = np.concatenate([np.asarray(m.thrust) for m in run.states])
    delta_v = np.concatenate([np.asarray(m.delta_v) for m in run.states])
    assert mean.thrust == pytest.approx(float(np.mean(thrust[(times >= start)
                                                             & (times < end)])), rel=0.01)
    for cycle in steady:
        grid = to_seconds(cycle.header.stamp) + np.asarray(cycle.phase) * cycle.period
        true = np.interp(grid, times, delta_v)
        error = np.sqrt(np.mean((np.asarray(cycle.delta_v) - true) ** 2))
        assert error < 0.05 * (true.max() - true.min()) / 2, f'cycle {cycle.cycle_index}'
    # γ from the markers against the encoder: 0.1 mm noise on markers 0.25 m apart is
    # 0.6 mrad.
    assert float(diagnostic(run.diagnostics.messages, 'estimator',
                            'pendulum_angle.disagreement_rms')) < 2e-3
