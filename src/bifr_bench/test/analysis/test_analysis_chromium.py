"""The report page in a real browser: headless Chromium opens it and shows the figures.

Needs ``chromium`` on PATH (Debian: ``apt-get install chromium``); skipped without it.
"""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np
import pytest
from matplotlib.image import imread

from analysis_bags import SAMPLE_BAGS
from bifr_bench.analysis.report import build_report

WIDTH, HEIGHT = 1200, 2000


def test_the_page_renders_with_its_figures(tmp_path: Path, log_dir: Path) -> None:
    browser = shutil.which('chromium') or shutil.which('chromium-browser')
    if browser is None:
        pytest.skip('chromium is not on PATH (apt-get install chromium); the HTML page was '
                    'not rendered in a browser')
    report = build_report([SAMPLE_BAGS / n for n in ('fixed_A', 'oscillatory_A')], tmp_path)
    screenshot = tmp_path / 'screenshot.png'
    with tempfile.TemporaryDirectory() as profile:
        completed = subprocess.run(
            [browser, '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic',
             '--no-first-run', '--disable-background-networking',
             '--disable-component-update', '--disable-sync', f'--user-data-dir={profile}',
             '--enable-logging=stderr', '--v=0',
             f'--screenshot={screenshot}', f'--window-size={WIDTH},{HEIGHT}',
             report.html.resolve().as_uri()],
            capture_output=True, text=True, timeout=120, stdin=subprocess.DEVNULL)
    (log_dir / 'chromium.log').write_text(completed.stdout + completed.stderr)
    assert completed.returncode == 0, completed.stderr[-2000:]
    # The page has no script: any console line (a script error, a blocked resource) is an
    # error of the page (checked: a page that throws logs `INFO:CONSOLE ... Uncaught`).
    for sign in (':CONSOLE', 'Uncaught', 'Failed to load resource', 'Not allowed to load'):
        assert sign not in completed.stderr, completed.stderr[-2000:]
    image = imread(screenshot)
    assert image.shape[:2] == (HEIGHT, WIDTH)
    rgb = image[..., :3]
    # Non-blank: far from a white page, and the figures' blue and red curves are there.
    assert np.mean(np.all(rgb > 0.97, axis=-1)) < 0.97
    blue = np.all(np.abs(rgb - np.array([0.12, 0.47, 0.71])) < 0.06, axis=-1)
    red = np.all(np.abs(rgb - np.array([0.84, 0.15, 0.16])) < 0.06, axis=-1)
    assert blue.sum() > 500 and red.sum() > 500, (blue.sum(), red.sum())
    shutil.copy(screenshot, log_dir / 'screenshot.png')
