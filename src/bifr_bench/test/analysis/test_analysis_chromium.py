"""The report page in a real browser: headless Chromium opens it and shows the figures.

Chromium is driven over the DevTools protocol on a pipe (``--remote-debugging-pipe``: no
port, no network): the test loads the page, fails on any page error, console message or log
entry, checks that every figure decoded (``naturalWidth > 0``, as many as the page embeds),
and takes a screenshot whose pixels must show the figures' curves.

Needs ``chromium`` on PATH (Debian: ``apt-get install chromium``; ``.ci/run`` installs it).
Skipped without it on a developer's machine; in CI (``CI`` set) a missing browser fails.
"""

from __future__ import annotations

import base64
import fcntl
import json
import os
import shutil
import subprocess
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from analysis_bags import SAMPLE_BAGS
from matplotlib.image import imread

from bifr_bench.analysis.report import build_report

WIDTH, HEIGHT = 1200, 2000
# Flags for a closed machine: no sandbox (root in CI), no GPU, no network of its own.
FLAGS = ('--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
         '--disable-background-networking', '--disable-component-update', '--disable-sync')


class DevTools:
    """A Chromium started with ``--remote-debugging-pipe``: JSON messages ending in NUL on
    the child's fds 3 (commands) and 4 (answers and events)."""

    def __init__(self, browser: str, profile: str):
        commands_r, self._commands = os.pipe()
        self._answers, answers_w = os.pipe()
        # The child's ends, above fd 9 so that neither is fd 3 or 4 (one redirection would
        # then overwrite the other), moved to 3 and 4 by bash as it execs Chromium: no
        # preexec_fn, which can deadlock a child forked from a process with threads.
        child_ends = [fcntl.fcntl(end, fcntl.F_DUPFD_CLOEXEC, 10)
                      for end in (commands_r, answers_w)]
        os.close(commands_r)
        os.close(answers_w)
        high_r, high_w = child_ends
        plumb = f'exec "$@" 3<&{high_r} 4>&{high_w} {high_r}<&- {high_w}>&-'
        try:
            self.process = subprocess.Popen(
                ['bash', '-c', plumb, 'bash', browser, *FLAGS, f'--user-data-dir={profile}',
                 '--remote-debugging-pipe', 'about:blank'],
                stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                pass_fds=child_ends)
        finally:
            for end in child_ends:
                os.close(end)
        self._buffer = b''
        self._next_id = 0
        self.events: list[dict[str, Any]] = []

    def call(self, method: str, session: str | None = None, timeout: float = 60,
             **params: Any) -> dict[str, Any]:
        self._next_id += 1
        message: dict[str, Any] = {'id': self._next_id, 'method': method, 'params': params}
        if session:
            message['sessionId'] = session
        os.write(self._commands, json.dumps(message).encode() + b'\0')
        deadline = time.monotonic() + timeout
        while True:
            answer = self._read(deadline)
            if answer.get('id') == self._next_id:
                assert 'error' not in answer, (method, answer['error'])
                return answer.get('result', {})
            self.events.append(answer)

    def wait_for_event(self, method: str, timeout: float = 60) -> dict[str, Any]:
        deadline = time.monotonic() + timeout
        for event in self.events:
            if event.get('method') == method:
                return event
        while True:
            event = self._read(deadline)
            self.events.append(event)
            if event.get('method') == method:
                return event

    def _read(self, deadline: float) -> dict[str, Any]:
        while b'\0' not in self._buffer:
            assert time.monotonic() < deadline, 'Chromium did not answer in time'
            chunk = os.read(self._answers, 1 << 20)
            assert chunk, 'Chromium closed its DevTools pipe'
            self._buffer += chunk
        message, self._buffer = self._buffer.split(b'\0', 1)
        return json.loads(message)

    def close(self) -> str:
        try:
            self.call('Browser.close', timeout=10)
        except AssertionError:
            pass
        try:
            self.process.wait(timeout=20)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
        os.close(self._commands)
        os.close(self._answers)
        return self.process.stdout.read().decode(errors='replace') if self.process.stdout else ''


def test_the_page_renders_with_its_figures(tmp_path: Path, log_dir: Path) -> None:
    browser = shutil.which('chromium') or shutil.which('chromium-browser')
    if browser is None:
        if os.environ.get('CI'):
            pytest.fail('chromium is not on PATH in CI: .ci/run installs it')
        pytest.skip('chromium is not on PATH (apt-get install chromium); the HTML page was '
                    'not rendered in a browser')
    report = build_report([SAMPLE_BAGS / n for n in ('fixed_A', 'oscillatory_A')], tmp_path)
    embedded = report.html.read_text().count('<img src="data:image/png;base64,')
    assert embedded >= 4
    with tempfile.TemporaryDirectory() as profile:
        tools = DevTools(browser, profile)
        try:
            target = tools.call('Target.createTarget', url='about:blank')['targetId']
            session = tools.call('Target.attachToTarget', targetId=target,
                                 flatten=True)['sessionId']
            for domain in ('Page', 'Runtime', 'Log'):
                tools.call(f'{domain}.enable', session)
            tools.call('Emulation.setDeviceMetricsOverride', session, width=WIDTH,
                       height=HEIGHT, deviceScaleFactor=1, mobile=False)
            tools.events.clear()  # what about:blank said before the page is not the page's
            tools.call('Page.navigate', session, url=report.html.resolve().as_uri())
            tools.wait_for_event('Page.loadEventFired')
            images = json.loads(tools.call(
                'Runtime.evaluate', session, returnByValue=True,
                expression='JSON.stringify([...document.images].map('
                           'i => [i.complete, i.naturalWidth, i.alt]))')['result']['value'])
            shot = tools.call('Page.captureScreenshot', session, format='png')['data']
        finally:
            output = tools.close()
    (log_dir / 'chromium.log').write_text(output + '\n'.join(json.dumps(e) for e in tools.events))
    # A page error, a console message or a log entry (a blocked resource, a broken image)
    # is an error of the page: it has no script and loads nothing from outside.
    said = [e for e in tools.events if e.get('method') in (
        'Runtime.exceptionThrown', 'Runtime.consoleAPICalled', 'Log.entryAdded')]
    assert not said, said
    assert len(images) == embedded, images
    missing = [alt for complete, width, alt in images if not complete or width == 0]
    assert not missing, f'figures that did not decode: {missing}'
    screenshot = tmp_path / 'screenshot.png'
    screenshot.write_bytes(base64.b64decode(shot))
    image = imread(screenshot)
    assert image.shape[:2] == (HEIGHT, WIDTH)
    rgb = image[..., :3]
    # Non-blank: far from a white page, and the figures' blue and red curves are there.
    assert np.mean(np.all(rgb > 0.97, axis=-1)) < 0.97
    blue = np.all(np.abs(rgb - np.array([0.12, 0.47, 0.71])) < 0.06, axis=-1)
    red = np.all(np.abs(rgb - np.array([0.84, 0.15, 0.16])) < 0.06, axis=-1)
    assert blue.sum() > 500 and red.sum() > 500, (blue.sum(), red.sum())
    shutil.copy(screenshot, log_dir / 'screenshot.png')
