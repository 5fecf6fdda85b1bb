"""The pendulum and stroboscope nodes on their live sources: a serial encoder and a serial
tachometer emulated on real pseudo-terminals (unplugged and plugged in again, malformed
lines among the good ones), and the operator's stroboscope reading entered with
``bifr strobe``."""

from __future__ import annotations

import subprocess
import time
from pathlib import Path

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from sensor_msgs.msg import JointState

from bifr_bench.sources.serial_emulator import PtySerialDevice
from bifr_bench.testing import GraphProbe, ManagedProcess, executable, node_command
from bifr_msgs.msg import StroboscopeFrequency

pytestmark = pytest.mark.slow

COUNTS_PER_REVOLUTION = 4096


def _statuses(messages: list[DiagnosticArray], name: str) -> list[DiagnosticStatus]:
    return [s for m in messages for s in m.status if s.hardware_id == name]


def _value(status: DiagnosticStatus, key: str) -> str:
    return {v.key: v.value for v in status.values}.get(key, '')


def _seen(messages: list[DiagnosticArray], name: str, key: str, value: str) -> bool:
    return any(_value(s, key) == value for s in _statuses(messages, name))


def test_serial_encoder_unplugged_and_plugged_in_again(log_dir: Path, tmp_path: Path) -> None:
    link = tmp_path / 'ttyENC'
    parameters = {'source': 'serial', 'serial_port': str(link), 'serial_baudrate': 115200,
                  'serial_pattern': r'C:(?P<value>[-+]?\d+)',
                  'counts_per_revolution': COUNTS_PER_REVOLUTION,
                  'serial_reconnect_period': 0.05, 'rate': 100.0}
    sent = list(range(-30, 30)) + list(range(100, 160))
    with PtySerialDevice(link) as device, GraphProbe() as probe, ManagedProcess(
            node_command('pendulum', parameters), log_dir / 'pendulum.log') as node:
        states = probe.subscribe('/pendulum/joint_states', JointState)
        diagnostics = probe.subscribe('/diagnostics', DiagnosticArray)
        probe.spin_until(lambda: node.poll() is not None or (
            states.matched > 0 and _seen(diagnostics.messages, 'pendulum',
                                         'serial_connected', 'True')), 60, 'the port open')
        assert node.poll() is None, node.output()
        for k, counts in enumerate(sent[:60]):
            device.write(f'C:{counts:+07d}\r\n'.encode())
            if k % 20 == 10:
                device.write(b'C:??\r\n')                    # malformed: counted
            probe.spin_for(0.01)
        probe.spin_until(lambda: len(states.messages) >= 60, 30, 'the first 60 angles')
        device.unplug()
        probe.spin_until(lambda: _seen(diagnostics.messages, 'pendulum',
                                       'serial_disconnections', '1'), 30, 'the unplug seen')
        device.plug()
        probe.spin_until(lambda: _seen(diagnostics.messages, 'pendulum', 'serial_connected',
                                       'True') and _statuses(diagnostics.messages, 'pendulum')[
            -1].level != DiagnosticStatus.ERROR, 30, 'the port open again')
        for counts in sent[60:]:
            device.write(f'C:{counts:+07d}\n'.encode())
            probe.spin_for(0.01)
        probe.spin_until(lambda: len(states.messages) >= len(sent), 30, 'every angle')
        probe.spin_until(lambda: _seen(diagnostics.messages, 'pendulum', 'serial_lines',
                                       str(len(sent) + 3)), 30, 'the final diagnostics')
        assert node.poll() is None, node.output()

    angles = [m.position[0] for m in states.messages]
    np.testing.assert_allclose(angles, np.array(sent) * 2 * np.pi / COUNTS_PER_REVOLUTION,
                               rtol=0, atol=1e-12)
    stamps = [m.header.stamp.sec + m.header.stamp.nanosec * 1e-9 for m in states.messages]
    assert np.all(np.diff(stamps) > 0)
    last = _statuses(diagnostics.messages, 'pendulum')[-1]
    assert _value(last, 'serial_malformed_lines') == '3'
    assert _value(last, 'serial_disconnections') == '1'
    levels = [s.level for s in _statuses(diagnostics.messages, 'pendulum')]
    assert DiagnosticStatus.ERROR in levels and 'Traceback' not in node.output()


def _strobe(*words: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([executable('bifr_bench', 'bifr'), 'strobe', *words],
                          capture_output=True, text=True, timeout=60)


def test_the_operators_reading_entered_with_bifr_strobe(log_dir: Path) -> None:
    parameters = {'source': 'manual', 'rate': 10.0, 'resolution': 0.01}
    with GraphProbe() as probe, ManagedProcess(
            node_command('stroboscope', parameters), log_dir / 'stroboscope.log') as node:
        readings = probe.subscribe('/stroboscope/frequency', StroboscopeFrequency)
        probe.spin_until(lambda: readings.matched > 0, 60, 'the node up')
        entered = _strobe('6.02')
        assert entered.returncode == 0, entered.stderr
        assert 'publishing f = 6.02 Hz' in entered.stdout
        probe.spin_until(lambda: len(readings.messages) >= 5, 30, 'five publications')
        refused = _strobe('--', '-3')
        assert refused.returncode == 1 and len(refused.stderr.strip().splitlines()) == 1
        assert 'refused' in refused.stderr and '(0, 1000] Hz' in refused.stderr
        garbage = _strobe('six')
        assert garbage.returncode == 2 and len(garbage.stderr.strip().splitlines()) == 1
        before = len(readings.messages)
        assert _strobe('6.5').returncode == 0
        probe.spin_until(lambda: readings.messages[-1].frequency == pytest.approx(6.5), 30,
                         'the new reading published')
        assert node.poll() is None, node.output()
    frequencies = [m.frequency for m in readings.messages]
    first_new = next(k for k, f in enumerate(frequencies) if f != pytest.approx(6.02))
    assert first_new >= before
    assert all(f == pytest.approx(6.02) for f in frequencies[:first_new])
    assert all(f == pytest.approx(6.5) for f in frequencies[first_new:])
    assert all(m.resolution == 0.01 for m in readings.messages)


def test_serial_tachometer_in_rpm(log_dir: Path, tmp_path: Path) -> None:
    link = tmp_path / 'ttyTACH'
    parameters = {'source': 'serial', 'serial_port': str(link), 'serial_baudrate': 9600,
                  'serial_quantity': 'rpm', 'resolution': 0.01, 'rate': 2.0}
    with PtySerialDevice(link) as device, GraphProbe() as probe, ManagedProcess(
            node_command('stroboscope', parameters), log_dir / 'stroboscope.log') as node:
        readings = probe.subscribe('/stroboscope/frequency', StroboscopeFrequency)
        diagnostics = probe.subscribe('/diagnostics', DiagnosticArray)
        # pyserial empties the input when it opens the port: write once it is open.
        probe.spin_until(lambda: readings.matched > 0 and _seen(
            diagnostics.messages, 'stroboscope', 'serial_connected', 'True'), 60, 'the port open')
        start = time.time()
        for rpm in (361.2, 360.0, 390.6):
            device.write(f'{rpm:.1f} RPM\r\n'.encode())
            probe.spin_for(0.05)
        probe.spin_until(lambda: len(readings.messages) >= 3, 30, 'three readings')
        assert node.poll() is None, node.output()
    assert [m.frequency for m in readings.messages] == pytest.approx([6.02, 6.0, 6.51])
    stamps = [m.header.stamp.sec + m.header.stamp.nanosec * 1e-9 for m in readings.messages]
    assert all(s > start - 0.1 for s in stamps)
