"""The pendulum encoder live on a serial port feeds the estimator as the simulated one does.

The virtual bench runs; a device emulator on a real pseudo-terminal prints the encoder's
counts of the true pendulum angle, one line per 1 kHz sample, each written DEVICE_LATENCY
after the sample was taken (the node is told that latency, as a lab reads it from the
device's manual); the pendulum node reads them with ``source:=serial``, stamping the lines
from the device's 1 kHz clock (``serial_line_rate``). The estimator's
results must stay within test_estimator_graph's bounds for the simulated encoder.
"""

from __future__ import annotations

import contextlib
import queue
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from std_srvs.srv import Trigger

from bifr_bench.ros.time import to_seconds
from bifr_bench.sources.serial_emulator import PtySerialDevice
from bifr_bench.testing import GraphProbe, ManagedProcess, node_command, reliable_qos
from bifr_msgs.msg import BenchState, CycleKinematics, MeanThrust

pytestmark = pytest.mark.slow

MODEL = 'A'
COUNTS = 65536
DEVICE_LATENCY = 0.05      # s from a sample to its line: room for the bench's 10 ms batches
BAUD = 921600


def _diagnostic(messages: list[DiagnosticArray], node: str, key: str) -> str:
    values = [v.value for m in messages for s in m.status if s.name.endswith(node)
              for v in s.values if v.key == key]
    assert values, f'no diagnostics {key!r} from {node}'
    return values[-1]


def test_serial_encoder_feeds_the_estimator(log_dir: Path, tmp_path: Path) -> None:
    link = tmp_path / 'ttyENC'
    pending: queue.SimpleQueue[tuple[float, bytes] | None] = queue.SimpleQueue()
    states: list[BenchState] = []

    def bridge(state: BenchState) -> None:
        states.append(state)
        t0 = to_seconds(state.header.stamp)
        for k, angle in enumerate(state.pendulum_angle):
            counts = int(round(angle / (2 * np.pi / COUNTS)))
            pending.put((t0 + k * state.sample_period, f'{counts}\n'.encode()))

    def device_loop(device: PtySerialDevice) -> None:
        while (item := pending.get()) is not None:
            taken, line = item
            # The line starts DEVICE_LATENCY after the sample: it ends one line-time later.
            due = taken + DEVICE_LATENCY + len(line) * 10 / BAUD
            time.sleep(max(0.0, due - time.time()))
            device.write(line)

    nodes = {'mocap': {}, 'stroboscope': {},
             # The rigid pendulum, bench and estimator alike (the source is what is tested).
             'estimator': {'setup': 'oscillatory', 'mount': 'rigid'},
             'pendulum': {'source': 'serial', 'serial_port': str(link), 'serial_baudrate': BAUD,
                          'serial_device_latency': DEVICE_LATENCY, 'serial_line_rate': 1000.0},
             'bench_sim': {'setup': 'oscillatory', 'autostart': False, 'mount': 'rigid'}}
    with PtySerialDevice(link) as device, GraphProbe() as probe, \
            contextlib.ExitStack() as stack:
        writer = threading.Thread(target=device_loop, args=(device,), daemon=True)
        writer.start()
        stack.callback(writer.join, 5)
        stack.callback(pending.put, None)
        probe.node.create_subscription(BenchState, '/bench/state', bridge, reliable_qos())
        cycles = probe.subscribe('/estimator/cycles', CycleKinematics)
        means = probe.subscribe('/estimator/mean_thrust', MeanThrust)
        diagnostics = probe.subscribe('/diagnostics', DiagnosticArray)
        for name, params in nodes.items():
            stack.enter_context(ManagedProcess(node_command(name, {'robot_model': MODEL,
                                                                   **params}),
                                               log_dir / f'{name}.log'))
        probe.spin_until(lambda: any(v.key == 'serial_connected' and v.value == 'True'
                                     for m in diagnostics.messages for s in m.status
                                     for v in s.values), 60, 'the serial port open')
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
    assert float(_diagnostic(diagnostics.messages, 'estimator',
                             'pendulum_angle.disagreement_rms')) < 2e-3
    assert _diagnostic(diagnostics.messages, 'pendulum', 'serial_malformed_lines') == '0'
