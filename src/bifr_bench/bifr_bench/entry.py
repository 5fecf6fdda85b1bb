"""The console scripts' entry points: Ctrl-C while Python still imports is a quiet exit.

A node or ``bifr`` takes about a second to import rclpy, numpy and its own modules before
its ``main`` installs the SIGINT handler (bifr_bench.stopping); a Ctrl-C in that second —
the first moments of a launch — raised KeyboardInterrupt inside some import and printed a
traceback (inside a C extension's initialization even as an ImportError). This module
imports nothing heavy: while it imports the real ``main``, SIGINT and SIGTERM only note the
request; after the import a noted request ends the process at once (status 130 for SIGINT,
143 for SIGTERM, as a shell reports them), otherwise ``main`` runs with the default handlers.
"""

from __future__ import annotations

import importlib
import signal
from collections.abc import Callable
from types import FrameType

from bifr_bench.stopping import INTERRUPTED, STOP_STATUS


def _entry(module: str) -> Callable[[], int]:
    def main() -> int:
        requested: list[int] = []

        def note(signum: int, frame: FrameType | None) -> None:
            requested.append(signum)

        previous = {signum: signal.signal(signum, note) for signum in STOP_STATUS}
        try:
            run = importlib.import_module(module).main
        finally:
            for signum, handler in previous.items():
                signal.signal(signum, handler)
        if requested:
            return STOP_STATUS[signal.Signals(requested[0])]
        try:
            return run()
        except KeyboardInterrupt:  # between the import and main's own handler
            return INTERRUPTED
    main.__doc__ = f'Import {module} and run its main (a stop during the import: exit 130/143).'
    return main


bifr = _entry('bifr_bench.cli.main')
msg_probe = _entry('bifr_bench.tools.msg_probe')
bench_sim = _entry('bifr_bench.nodes.bench_sim')
load_cell = _entry('bifr_bench.nodes.load_cell')
pendulum = _entry('bifr_bench.nodes.pendulum')
mocap = _entry('bifr_bench.nodes.mocap')
stroboscope = _entry('bifr_bench.nodes.stroboscope')
estimator = _entry('bifr_bench.nodes.estimator')
model = _entry('bifr_bench.nodes.model')
