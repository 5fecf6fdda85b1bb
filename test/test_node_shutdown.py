"""Ctrl-C ends a busy node cleanly: exit status 0, no traceback, whatever it was doing.

rclpy's default handlers raise KeyboardInterrupt wherever the interpreter is; inside the
executor, taking a message, that surfaced as a RuntimeError and exit status 1, or a node
that could not be destroyed. So copies of the busiest subscriber (the estimator, four sensor
streams) and of the busiest publisher (the virtual bench) are interrupted at random moments
while the graph of an oscillatory test streams at full rate.
"""

from __future__ import annotations

import signal
from contextlib import ExitStack
from pathlib import Path

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray

from bifr_bench.testing import GraphProbe, ManagedProcess, executable, node_command

pytestmark = pytest.mark.slow

ROUNDS = 3
BUSY_VALUES = ('received_messages', 'published_samples')


def _copy_command(kind: str, name: str) -> list[str]:
    if kind == 'estimator':
        # Its inputs are the graph's sensor topics; its outputs go aside.
        argv = node_command('estimator', {'setup': 'oscillatory'}) + ['-r', f'__node:={name}']
        for output in ('delta_v', 'cycles', 'mean_thrust'):
            argv += ['-r', f'estimator/{output}:={name}/{output}']
        return argv
    return node_command('bench_sim', {'setup': 'oscillatory'}) + [
        '-r', f'__node:={name}', '-r', f'__ns:=/{name}']


def _busy(messages: list[DiagnosticArray], names: list[str]) -> bool:
    busy = set()
    for message in messages:
        for status in message.status:
            values = {v.key: v.value for v in status.values}
            if status.hardware_id in names and any(
                    int(values.get(key, 0)) > 0 for key in BUSY_VALUES):
                busy.add(status.hardware_id)
    return busy == set(names)


def test_busy_nodes_end_cleanly_on_ctrl_c(log_dir: Path) -> None:
    graph = [executable('bifr_bench', 'bifr'), 'launch', 'bifr_bench',
             'oscillatory_test.launch.xml']
    rng = np.random.default_rng(7)
    with GraphProbe() as probe, ManagedProcess(graph, log_dir / 'launch.log'):
        diagnostics = probe.subscribe('/diagnostics', DiagnosticArray)
        for round_index in range(ROUNDS):
            names = {f'{kind}_copy_{round_index}_{k}': kind
                     for kind in ('estimator', 'bench_sim') for k in range(2)}
            with ExitStack() as stack:
                copies = {name: stack.enter_context(ManagedProcess(
                    _copy_command(kind, name), log_dir / f'{name}.log'))
                    for name, kind in names.items()}
                probe.spin_until(lambda names=names: _busy(diagnostics.messages, list(names)), 60,
                                 f'round {round_index}: every copy at work')
                for copy in copies.values():
                    probe.spin_for(rng.uniform(0.0, 0.2))
                    copy.signal(signal.SIGINT)
                for name, copy in copies.items():
                    assert copy.wait(timeout=10) == 0, f'{name}:\n{copy.output()[-3000:]}'
                    assert 'Traceback' not in copy.output(), f'{name}:\n{copy.output()}'
