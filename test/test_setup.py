"""The workspace setup is idempotent: run again with nothing changed, it installs nothing."""

from __future__ import annotations

import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_second_setup_installs_and_builds_nothing() -> None:
    # The test command ran the setup before pytest started; this is the second run.
    # (Judged by what it did, not by the clock: a loaded machine makes any bound flaky.)
    result = subprocess.run([str(ROOT / 'tools' / 'setup.sh')], capture_output=True, text=True,
                            timeout=600)
    assert result.returncode == 0, result.stderr
    assert 'creating' not in result.stderr, result.stderr
    assert 'colcon build' not in result.stderr, result.stderr


def test_requirements_are_pinned() -> None:
    lines = [line.strip() for line in (ROOT / 'requirements.txt').read_text().splitlines()
             if line.strip() and not line.startswith('#')]
    assert lines and all('==' in line for line in lines), [row for row in lines if '==' not in row]
