"""The console scripts' entry points: Ctrl-C while Python still imports is a quiet exit.

A node or ``bifr`` takes about a second to import rclpy, numpy and its own modules before
its ``main`` installs the SIGINT handler (bifr_bench.stopping); a Ctrl-C in that second —
the first moments of a launch — raised KeyboardInterrupt inside some import and printed a
traceback. This module imports nothing heavy: it imports the real ``main`` itself and turns
an interrupt during that import into exit status 130, like an interrupt later.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable

INTERRUPTED = 130


def _entry(module: str) -> Callable[[], int]:
    def main() -> int:
        try:
            run = importlib.import_module(module).main
        except KeyboardInterrupt:
            return INTERRUPTED
        try:
            return run()
        except KeyboardInterrupt:
            return INTERRUPTED
    main.__doc__ = f'Import {module} and run its main (exit 130 on Ctrl-C).'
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
