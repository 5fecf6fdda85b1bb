"""StopRequest's signal handler never waits for a lock its own thread holds.

A handler runs in the main thread between any two bytecodes, also inside the locked part
of ``threading.Event.wait``; a handler that called ``Event.set`` then waited for itself
forever (measured with the old handler and ``stop.event.wait(0)``: 19 of 30 processes
hung in this loop). A process that polls its StopRequest as fast as it can must end at
every SIGINT."""

from __future__ import annotations

import signal
import subprocess
import sys

CHILD = """
import sys
from bifr_bench.stopping import StopRequest
with StopRequest() as stop:
    print('ready', flush=True)
    while not stop.wait(0):
        pass
sys.exit(0)
"""
RUNS = 30


def test_a_stop_polled_as_fast_as_possible_ends_at_every_sigint() -> None:
    hung = 0
    for _ in range(RUNS):
        child = subprocess.Popen([sys.executable, '-c', CHILD], stdout=subprocess.PIPE,
                                 text=True)
        assert child.stdout is not None and child.stdout.readline() == 'ready\n'
        child.send_signal(signal.SIGINT)
        try:
            assert child.wait(timeout=30) == 0
        except subprocess.TimeoutExpired:
            hung += 1
            child.kill()
            child.wait()
    assert hung == 0, f'{hung} of {RUNS} processes did not end at SIGINT'
