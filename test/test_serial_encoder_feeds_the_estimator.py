"""The pendulum encoder live on a serial port feeds the estimator as the simulated one does.

The virtual bench runs; a device emulator on a real pseudo-terminal prints the encoder's
counts of the true pendulum angle, one line per 1 kHz sample, each written DEVICE_LATENCY
after the sample was taken (the node is told that latency, as a lab reads it from the
device's manual); the pendulum node reads them with ``source:=serial``, stamping the lines
from the device's 1 kHz clock (``serial_line_rate``). The estimator's
results must stay within test_estimator_graph's bounds for the simulated encoder.
"""

from __future__ import annotations

import queue
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from live_source import check_estimates_against_truth, diagnostic, run_bench_with_source

from bifr_bench.ros.time import to_seconds
from bifr_bench.sources.serial_emulator import PtySerialDevice
from bifr_bench.testing import Collector
from bifr_msgs.msg import BenchState

pytestmark = pytest.mark.slow

COUNTS = 65536
DEVICE_LATENCY = 0.05      # s from a sample to its line: room for the bench's 10 ms batches
BAUD = 921600


def _serial_connected(diagnostics: Collector) -> bool:
    return any(v.key == 'serial_connected' and v.value == 'True'
               for m in diagnostics.messages for s in m.status for v in s.values)


def test_serial_encoder_feeds_the_estimator(log_dir: Path, tmp_path: Path) -> None:
    link = tmp_path / 'ttyENC'
    pending: queue.SimpleQueue[tuple[float, bytes] | None] = queue.SimpleQueue()

    def bridge(state: BenchState) -> None:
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

    with PtySerialDevice(link) as device:
        writer = threading.Thread(target=device_loop, args=(device,), daemon=True)
        writer.start()
        try:
            run = run_bench_with_source(
                log_dir, 'pendulum', {'source': 'serial', 'serial_port': str(link),
                                      'serial_baudrate': BAUD,
                                      'serial_device_latency': DEVICE_LATENCY,
                                      'serial_line_rate': 1000.0},
                bridge, _serial_connected, 'the serial port open')
        finally:
            pending.put(None)
            writer.join(5)

    check_estimates_against_truth(run)
    assert diagnostic(run.diagnostics.messages, 'pendulum', 'serial_malformed_lines') == '0'
