"""The lint and type gate: ruff (ruff.toml) and mypy (mypy.ini) find nothing in the tree.

Part of every test run (tools/test.sh, so CI), not a separate step that could be skipped:
a finding fails here with the tools' own report. Both tools come from the pinned
requirements (tools/setup.sh installs them with the rest).
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _run(*command: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=900)


def test_ruff_finds_nothing() -> None:
    ruff = shutil.which('ruff', path=str(Path(sys.executable).parent))
    assert ruff is not None, 'ruff is not installed: run tools/setup.sh'
    result = _run(ruff, 'check', '--no-cache', '--output-format', 'concise', '.')
    assert result.returncode == 0, result.stdout[-5000:] + result.stderr[-2000:]


def test_mypy_finds_nothing() -> None:
    # mypy.ini names the files, strict for the pure layers and default elsewhere; the
    # cache stays in the build tree.
    result = _run(sys.executable, '-m', 'mypy', '--config-file', 'mypy.ini',
                  '--cache-dir', str(ROOT / 'build' / 'mypy-cache'))
    assert result.returncode == 0, result.stdout[-5000:] + result.stderr[-2000:]
    assert 'Success: no issues found' in result.stdout
