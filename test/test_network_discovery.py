"""The ROS network settings of a bench over several computers, proven on the loopback only.

Every process here runs with ROS_AUTOMATIC_DISCOVERY_RANGE LOCALHOST or OFF: no multicast,
and unicast discovery to 127.0.0.1 alone; nothing is ever sent beyond the loopback
interface (SUBNET, which multicasts on the LAN, is never used).

- Two processes with discovery OFF never meet — with or without ROS_STATIC_PEERS=127.0.0.1
  (Jazzy: static peers are used with LOCALHOST and SUBNET only) — while a pair with
  LOCALHOST and the static peer, started beside them, does: the variables are honoured.
- The oscillatory test's graph with LOCALHOST and ROS_STATIC_PEERS=127.0.0.1 (multicast
  off, the peers listed: the configuration of a lab whose network blocks multicast)
  produces its means, and the estimator's diagnostics report each stream's stamp and
  clock offsets (never negative on one clock).
"""

from __future__ import annotations

import contextlib
import math
import os
import sys
from pathlib import Path

import pytest
from diagnostic_msgs.msg import DiagnosticArray
from std_srvs.srv import Trigger

from bifr_bench.testing import GraphProbe, ManagedProcess, node_command
from bifr_msgs.msg import MeanThrust

pytestmark = pytest.mark.slow

# A talker (publishes until killed) or a listener (prints HEARD once a message came).
_PEER = """
import sys, rclpy
from std_msgs.msg import String
rclpy.init()
node = rclpy.create_node(sys.argv[1])
if sys.argv[1] == 'talker':
    publisher = node.create_publisher(String, 'network_probe', 10)
    node.create_timer(0.05, lambda: publisher.publish(String(data='hello')))
else:
    def heard(message):
        print('HEARD', message.data, flush=True)
    node.create_subscription(String, 'network_probe', heard, 10)
print('READY', flush=True)
rclpy.spin(node)
"""


def _pair(log_dir: Path, name: str, discovery: str, peers: str,
          stack: contextlib.ExitStack) -> ManagedProcess:
    env = {**os.environ, 'ROS_AUTOMATIC_DISCOVERY_RANGE': discovery, 'ROS_STATIC_PEERS': peers}
    for role in ('talker', 'listener'):
        process = stack.enter_context(ManagedProcess(
            [sys.executable, '-c', _PEER, role], log_dir / f'{name}_{role}.log', env))
        process.wait_for_output('READY', 60)
    return process


def test_discovery_off_isolates_processes_even_with_static_peers(log_dir):
    with contextlib.ExitStack() as stack:
        alone = _pair(log_dir, 'off', 'OFF', '', stack)
        alone_with_peer = _pair(log_dir, 'off_peer', 'OFF', '127.0.0.1', stack)
        # The control, started last: when its listener has heard its talker, the pairs
        # above have had at least as long to meet.
        control = _pair(log_dir, 'localhost_peer', 'LOCALHOST', '127.0.0.1', stack)
        control.wait_for_output('HEARD hello', 60)
        # And as long again for the OFF pairs, should discovery have been slow.
        with contextlib.suppress(TimeoutError):
            alone.wait_for_output('HEARD', 10)
        assert 'HEARD' not in alone.output()
        assert 'HEARD' not in alone_with_peer.output()


def _statuses(messages: list[DiagnosticArray], name: str) -> list:
    return [s for m in messages for s in m.status if s.name.endswith(name)]


def test_graph_with_static_peers_on_the_loopback(log_dir, monkeypatch):
    monkeypatch.setenv('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    monkeypatch.setenv('ROS_STATIC_PEERS', '127.0.0.1')
    nodes = {'pendulum': {}, 'mocap': {}, 'stroboscope': {},
             'estimator': {'setup': 'oscillatory', 'mount': 'rigid'},
             'bench_sim': {'setup': 'oscillatory', 'autostart': False, 'mount': 'rigid'}}
    with GraphProbe() as probe, contextlib.ExitStack() as stack:
        means = probe.subscribe('/estimator/mean_thrust', MeanThrust)
        diagnostics = probe.subscribe('/diagnostics', DiagnosticArray)
        for name, params in nodes.items():
            stack.enter_context(ManagedProcess(node_command(name, {'robot_model': 'A',
                                                                   **params}),
                                               log_dir / f'{name}.log'))
        start = probe.node.create_client(Trigger, '/bench_sim/start_motor')
        answer = probe.call(start, Trigger.Request(), 60)
        assert answer.success, answer.message
        probe.spin_until(lambda: len(means.messages) >= 3, 120, '3 steady cycles')
        seen = len(_statuses(diagnostics.messages, 'estimator'))
        probe.spin_until(lambda: len(_statuses(diagnostics.messages, 'estimator')) > seen, 20,
                         "the estimator's next diagnostics")
    mean = means.messages[-1]
    assert math.isfinite(mean.thrust) and mean.thrust_uncertainty > 0
    status = _statuses(diagnostics.messages, 'estimator')[-1]
    values = {v.key: v.value for v in status.values}
    print({k: v for k, v in values.items() if 'offset' in k or 'tolerance' in k},
          status.message)
    assert values['offset_difference_basis'] == 'clock'
    tolerance = float(values['stamp_alignment_tolerance_ms'])
    assert tolerance == pytest.approx(1e3 / (6.0 * 128), rel=0.02)   # 6 Hz, 128 points
    for topic in ('pendulum/joint_states', 'mocap/markers', 'stroboscope/frequency'):
        assert int(values[f'stamp_offset_samples.{topic}']) > 0
        # One computer, one clock: the offsets are delays alone, never negative (the
        # virtual bench sends a sample once its time has come). How small they are is the
        # machine's load, printed above, not judged.
        assert float(values[f'clock_offset_ms.{topic}']) >= 0, topic
        assert float(values[f'stamp_offset_ms.{topic}']) >= 0, topic
    assert math.isfinite(float(values['offset_difference_ms.mocap/markers|pendulum/joint_states']))
    assert 'ahead of this host' not in status.message, status.message
