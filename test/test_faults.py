"""Faults a real bench lives through, injected into real processes: a stalled estimator
(SIGSTOP, then SIGCONT) and a sensor node killed and started again."""

from __future__ import annotations

import contextlib
import signal
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from diagnostic_msgs.msg import DiagnosticArray

from bifr_bench.ros.time import to_seconds
from bifr_bench.testing import GraphProbe, ManagedProcess, node_command, wait_for_the_cycles_of
from bifr_msgs.msg import CycleKinematics, MeanThrust

pytestmark = pytest.mark.slow

_NODES = ('bench_sim', 'pendulum', 'mocap', 'stroboscope', 'estimator')


def _estimator_reports(messages: list[DiagnosticArray]) -> list[dict[str, str]]:
    return [{v.key: v.value for v in s.values} for m in messages for s in m.status
            if s.name.endswith('estimator') and s.values and 'encoder.gaps' in
            {v.key for v in s.values}]


@contextlib.contextmanager
def _oscillatory_graph(log_dir: Path) -> Iterator[dict[str, ManagedProcess]]:
    # The rigid pendulum (`mount:=rigid`, bench and estimator alike): the faults' handling
    # does not depend on the mount, and the rigid bench's numbers are the ones pinned here.
    params = {'bench_sim': {'setup': 'oscillatory', 'start_delay': 0.0, 'mount': 'rigid'},
              'estimator': {'setup': 'oscillatory', 'mount': 'rigid'}}
    with contextlib.ExitStack() as stack:
        yield {name: stack.enter_context(ManagedProcess(
            node_command(name, {'robot_model': 'A', **params.get(name, {})}),
            log_dir / f'{name}.log')) for name in _NODES}


def _state(cycles: list[CycleKinematics], diagnostics: list[DiagnosticArray],
           since: float) -> str:
    """What the estimator said since ``since`` (wall s): its cycles and last report."""
    after = [(c.cycle_index, round(to_seconds(c.header.stamp) - since, 3), c.steady)
             for c in cycles if to_seconds(c.header.stamp) > since - 2.0]
    reports = _estimator_reports(diagnostics)
    messages = [s.message for m in diagnostics[-5:] for s in m.status
                if s.name.endswith('estimator')]
    return (f'cycles (index, s after, steady): {after[:40]} … {after[-10:]}; '
            f'{len(cycles)} cycles in all; last messages {messages}; '
            f'last report {reports[-1] if reports else None}')


def _steady_cycle_after(cycles: list[CycleKinematics], wall: float) -> bool:
    return any(c.steady and to_seconds(c.header.stamp) > wall for c in cycles)


@pytest.mark.parametrize('stall', [3.0, 8.0, 15.0])
def test_a_stalled_estimator_catches_up_or_counts_what_it_lost(log_dir: Path,
                                                               stall: float) -> None:
    """The publishers keep 5 s (depth 5000 at 1 kHz), the transport's buffers 0–6 s more
    (measured): a 3 s stall loses nothing, an 8 s stall up to 3 s of encoder samples, a
    15 s one 4–10 s; the estimator's own stamps say how many, and the node lives on and
    publishes steady cycles and means again (subscribing anew to a topic that went deaf
    in the stall, ros/intake.py)."""
    with GraphProbe() as probe, _oscillatory_graph(log_dir) as nodes:
        cycles = probe.subscribe('/estimator/cycles', CycleKinematics)
        means = probe.subscribe('/estimator/mean_thrust', MeanThrust)
        diagnostics = probe.subscribe('/diagnostics', DiagnosticArray)
        probe.spin_until(lambda: len(means.messages) >= 3, 90, 'steady means')
        estimator = nodes['estimator']
        estimator.signal(signal.SIGSTOP)
        stopped_at = time.time()
        probe.spin_for(stall)   # the fault's length, not a wait for the graph
        estimator.signal(signal.SIGCONT)
        resumed_at = time.time()
        try:
            probe.spin_until(lambda: _steady_cycle_after(cycles.messages, resumed_at + 2.0),
                             90, 'a steady cycle after the stall')
        except TimeoutError as error:
            raise AssertionError(_state(cycles.messages, diagnostics.messages,
                                        resumed_at)) from error
        seen = len(_estimator_reports(diagnostics.messages))
        probe.spin_until(lambda: len(_estimator_reports(diagnostics.messages)) > seen + 1,
                         10, "the estimator's diagnostics after it")
        assert estimator.poll() is None, estimator.output()[-3000:]
    report = _estimator_reports(diagnostics.messages)[-1]
    lost = int(report['lost_in_transport.pendulum/joint_states'])
    gaps = int(report['encoder.gaps'])
    hole = float(report['encoder.gap_time'])
    revived = {k: v for k, v in report.items() if k.startswith('revived.') and v != '0'}
    print(f'stall {stall:g} s: encoder gaps {gaps}, hole {hole:.3f} s, DDS lost {lost}, '
          f'revived {revived}')
    # Samples missing by the stamps: a gap of L s at 1 kHz is L × 1000 − 1 samples.
    missing = round(hole * 1000) - gaps
    if revived:
        # A topic deaf after the stall: every topic subscribed anew, on a new participant
        # (ros/intake.py); what the encoder missed meanwhile is counted like any hole.
        assert 0 <= lost <= missing + 5, report
    elif stall < 5.0 or gaps == 0:
        assert stall < 5.0 + 6.0 and (lost, gaps) == (0, 0), report
    else:
        # What the writers no longer keep is gone, and it shows in the stamps.
        assert hole < stall - 5.0 + 1.0, report
        # DDS counts a part of it: a reliable reader counts a sample lost when the writer's
        # heartbeat says it is gone, not when a GAP answers its request for it first
        # (Fast DDS's SampleLostStatus), nor what its own history (depth 5000) dropped
        # while the catch-up burst came faster than the estimator's takes. Never more than
        # the stamps show (but for its edges: up to 2 over, measured).
        assert 0 <= lost <= missing + 5, report
    # The cycles that span the stall's hole are not steady; the mean resumes after it.
    spanning = [c for c in cycles.messages
                if stopped_at - 1 < to_seconds(c.header.stamp) < resumed_at]
    assert spanning, 'the estimator closed the cycles of the stall after it'
    assert means.messages[-1].last_cycle_index > max(c.cycle_index for c in spanning)


def test_a_sensor_killed_and_restarted_is_a_reported_gap(log_dir: Path) -> None:
    """SIGKILL of the encoder's node, a new one 2 s later: the estimator says the stream
    went stale and had a gap, the cycles across the hole are not steady, the running mean
    does not join the cycles before and after it, and steady cycles resume."""
    with GraphProbe() as probe, _oscillatory_graph(log_dir) as nodes:
        cycles = probe.subscribe('/estimator/cycles', CycleKinematics)
        means = probe.subscribe('/estimator/mean_thrust', MeanThrust)
        diagnostics = probe.subscribe('/diagnostics', DiagnosticArray)
        probe.spin_until(lambda: len(means.messages) >= 3, 90, 'steady means')
        nodes['pendulum'].signal(signal.SIGKILL)
        nodes['pendulum'].wait(timeout=10)
        killed_at = time.time()
        probe.spin_for(2.0)   # the fault's length
        with ManagedProcess(node_command('pendulum', {'robot_model': 'A'}),
                            log_dir / 'pendulum_restarted.log'):
            restarted_at = time.time()
            probe.spin_until(lambda: _steady_cycle_after(cycles.messages, restarted_at), 90,
                             'a steady cycle after the restart')
            before = len(means.messages)
            probe.spin_until(lambda: len(means.messages) > before + 2, 30, 'means after it')
            # A status published after those (its diagnostics come once a second).
            seen = len(_estimator_reports(diagnostics.messages))
            probe.spin_until(lambda: len(_estimator_reports(diagnostics.messages)) > seen + 1,
                             20, "the estimator's diagnostics after them")
            assert nodes['estimator'].poll() is None, nodes['estimator'].output()[-3000:]
            last = means.messages[-1]
            wait_for_the_cycles_of(probe, last, cycles)
    report = _estimator_reports(diagnostics.messages)[-1]
    assert int(report['encoder.gaps']) >= 1, report
    assert any('encoder' in s.message and 'stale' in s.message for m in diagnostics.messages
               for s in m.status if s.name.endswith('estimator')), 'the stale encoder'
    hole = [c for c in cycles.messages if killed_at <= to_seconds(c.header.stamp) + c.period
            and to_seconds(c.header.stamp) < restarted_at]
    assert hole and not any(c.steady for c in hole)
    # The last mean counts only steady cycles after the hole.
    after = [c for c in cycles.messages if c.steady and to_seconds(c.header.stamp) > killed_at
             and c.cycle_index <= last.last_cycle_index]
    assert last.cycle_count <= len(after), (last.cycle_count, len(after))
