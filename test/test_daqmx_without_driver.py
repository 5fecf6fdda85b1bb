"""Where NI's driver is absent (as here), ``source:=daqmx`` stops the node at start-up with
one line naming what to install and exit status 2 — through the real nidaqmx package.
Where a driver and a device are present, BIFR_DAQMX_DEVICE=Dev1 runs the hardware test."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

from bifr_bench.sources.daqmx_adapter import DaqmxUnavailable, check_driver
from bifr_bench.testing import node_command


def _driver_present() -> bool:
    try:
        check_driver()
    except DaqmxUnavailable:
        return False
    return True


@pytest.mark.skipif(_driver_present(), reason='NI-DAQmx is installed on this machine')
@pytest.mark.parametrize('node', ['load_cell', 'pendulum'])
def test_daqmx_without_the_driver_is_one_line_and_exit_2(node: str) -> None:
    result = subprocess.run(node_command(node, {'source': 'daqmx'}), capture_output=True,
                            text=True, timeout=120)
    lines = result.stderr.strip().splitlines()
    assert result.returncode == 2, result.stderr
    assert len(lines) == 1 and 'Traceback' not in result.stderr
    assert 'NI-DAQmx' in lines[0] and 'install' in lines[0]


def test_a_source_the_node_does_not_have_is_refused() -> None:
    result = subprocess.run(node_command('load_cell', {'source': 'natnet'}),
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 2 and len(result.stderr.strip().splitlines()) == 1
    assert "'natnet' is not a source of load_cell" in result.stderr


@pytest.mark.skipif(not os.environ.get('BIFR_DAQMX_DEVICE'),
                    reason='hardware test: set BIFR_DAQMX_DEVICE (e.g. Dev1) on a DAQ computer')
def test_real_samples_from_a_daq(tmp_path: Path) -> None:
    import numpy as np

    from bifr_bench.sources.daqmx_acquisition import BlockStream, DaqmxLoadCellSettings
    from bifr_bench.sources.daqmx_adapter import load_cell_reader

    settings = DaqmxLoadCellSettings(channel=f'{os.environ["BIFR_DAQMX_DEVICE"]}/ai0')
    reader = load_cell_reader(settings, 1000.0)
    stream = BlockStream(1000.0, settings.max_clock_drift)
    blocks = []
    try:
        import time
        deadline = time.monotonic() + 10
        while len(blocks) < 10 and time.monotonic() < deadline:
            for event in reader.drain():
                out = stream.handle(event.kind, event.values, event.times, event.message)
                if out is not None:
                    blocks.append(out)
            time.sleep(0.05)
    finally:
        reader.close()
    assert len(blocks) == 10 and stream.faults == 0
    stamps = np.concatenate([b[0] for b in blocks])
    assert np.allclose(np.diff(stamps), 1e-3)
