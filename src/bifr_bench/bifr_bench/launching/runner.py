"""Running a launch plan: one process per node, output prefixed, clean shutdown.

Like ``ros2 launch``: every process starts in a session of its own; its stdout and stderr
lines are printed as ``[name-N] line`` (``output="screen"``), or go to the launch log with
only stderr on the screen (``output="log"``, the default), or both. A process that ends is
reported with its exit code. On SIGINT or SIGTERM every process gets SIGINT, then SIGTERM
after ``sigterm_timeout``, then SIGKILL after ``sigkill_timeout``; a second Ctrl-C escalates
at once. The launch ends when every process has ended.
"""

from __future__ import annotations

import os
import shlex
import signal
import subprocess
import sys
import threading
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, TextIO

from bifr_bench.children import dying_with_parent
from bifr_bench.launching.description import ProcessSpec
from bifr_bench.stopping import SIGKILL_TIMEOUT, SIGTERM_TIMEOUT, StopRequest


def _handles_sigint_itself(spec: ProcessSpec) -> bool:
    """A ROS node (its argv holds --ros-args) or one of this package's own programs."""
    return '--ros-args' in spec.argv or Path(spec.argv[0]).parent.name == 'bifr_bench'


# A process younger than this when the shutdown begins may still be starting: its SIGINT is
# repeated every REPEAT_PERIOD until it ends (s).
START_GRACE = 3.0
REPEAT_PERIOD = 1.0


@dataclass
class _Running:
    spec: ProcessSpec
    label: str
    process: subprocess.Popen[bytes]
    readers: list[threading.Thread] = field(default_factory=list)
    reported: bool = False
    started: float = field(default_factory=time.monotonic)


class LaunchRunner:
    """Starts a plan's processes and supervises them until they have all ended.

    Args:
        processes: what to start, in order.
        log_path: the launch log (``output="log"``/``"both"`` lines, prefixed).
        sigterm_timeout: s after SIGINT before SIGTERM.
        sigkill_timeout: s after SIGTERM before SIGKILL.
        screen: where screen output goes.
    """

    def __init__(self, processes: list[ProcessSpec], log_path: Path,
                 sigterm_timeout: float = SIGTERM_TIMEOUT,
                 sigkill_timeout: float = SIGKILL_TIMEOUT,
                 screen: TextIO | None = None):
        self.specs = processes
        self.log_path = log_path
        self.sigterm_timeout = sigterm_timeout
        self.sigkill_timeout = sigkill_timeout
        self.screen = screen or sys.stdout
        self._lock = threading.Lock()
        self._log: IO[str] | None = None
        self._running: list[_Running] = []
        self._failed = False

    # Output -------------------------------------------------------------------------------
    def say(self, level: str, who: str, text: str) -> None:
        """Print a line of the launcher's own, like ``[INFO] [talker-1]: ...``."""
        self._write(f'[{level}] [{who}]: {text}', screen=True, log=True)

    def _write(self, line: str, screen: bool, log: bool) -> None:
        with self._lock:
            if screen:
                try:
                    self.screen.write(line + '\n')
                    self.screen.flush()
                except (BrokenPipeError, ValueError):
                    pass
            if log and self._log is not None:
                self._log.write(line + '\n')
                self._log.flush()

    def _pump(self, stream: IO[bytes], label: str, screen: bool, log: bool) -> None:
        for raw in iter(stream.readline, b''):
            self._write(f'[{label}] {raw.decode(errors="replace").rstrip()}', screen, log)
        stream.close()

    # Life cycle ---------------------------------------------------------------------------
    def _start(self, spec: ProcessSpec, label: str) -> _Running | None:
        env = dict(os.environ)
        env.update(spec.env)
        env.setdefault('PYTHONUNBUFFERED', '1')
        try:
            process = subprocess.Popen(
                # A bench process starts with SIGINT ignored: Python installs its
                # KeyboardInterrupt handler at start-up only when SIGINT is not ignored, and
                # the bench's programs install their own as soon as they can
                # (bifr_bench.entry, then bifr_bench.stopping), so a Ctrl-C while the
                # interpreter still starts is dropped instead of printing a traceback from
                # some import; the launcher repeats a SIGINT a young process may have
                # dropped (``_shutdown``).
                dying_with_parent(spec.argv, spec.cwd, env,
                                  ignore_sigint=_handles_sigint_itself(spec)),
                stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                env=env, cwd=spec.cwd, start_new_session=True)
        except OSError as error:
            self.say('ERROR', label, f"failed to start '{shlex.join(spec.argv)}': "
                                     f'{error.strerror} ({spec.source})')
            self._failed = True
            return None
        running = _Running(spec, label, process)
        to_screen = spec.output in ('screen', 'both')
        to_log = spec.output in ('log', 'both')
        assert process.stdout is not None and process.stderr is not None
        for stream, screen in ((process.stdout, to_screen), (process.stderr, True)):
            reader = threading.Thread(target=self._pump, args=(stream, label, screen, to_log),
                                      daemon=True)
            reader.start()
            running.readers.append(reader)
        self.say('INFO', label, f'process started with pid [{process.pid}]')
        return running

    def _report(self, running: _Running, stopping: bool) -> None:
        code = running.process.returncode
        running.reported = True
        for reader in running.readers:
            reader.join(timeout=2.0)
        pid = running.process.pid
        if code == 0:
            self.say('INFO', running.label, f'process has finished cleanly [pid {pid}]')
            return
        detail = f'exit code {code}'
        if code < 0:
            detail += f' ({signal.Signals(-code).name})'
        level = 'INFO' if stopping else 'ERROR'
        self.say(level, running.label, f"process has died [pid {pid}, {detail}, cmd "
                                       f"'{shlex.join(running.spec.argv)}']")
        if not stopping:
            self._failed = True

    def _signal(self, running: _Running, signum: int) -> None:
        try:
            os.killpg(running.process.pid, signum)
        except ProcessLookupError:
            pass

    def _alive(self) -> list[_Running]:
        return [r for r in self._running if r.process.poll() is None]

    def _collect(self, stopping: bool) -> bool:
        """Report processes that ended; return whether one of them asks for shutdown."""
        shutdown = False
        for running in self._running:
            if not running.reported and running.process.poll() is not None:
                self._report(running, stopping)
                shutdown = shutdown or running.spec.shutdown_on_exit
        return shutdown

    def run(self, stop: StopRequest) -> int:
        """Start every process and supervise them; return 0, or 1 when one died or failed."""
        self.log_path.parent.mkdir(parents=True, exist_ok=True)
        with open(self.log_path, 'a', encoding='utf-8') as self._log:
            self.say('INFO', 'launch', f'All log files can be found below {self.log_path.parent}')
            counts: Counter[str] = Counter()
            for spec in self.specs:
                if stop.requested:
                    break
                counts[spec.name] += 1
                running = self._start(spec, f'{spec.name}-{counts[spec.name]}')
                if running is not None:
                    self._running.append(running)
            shutdown_reason = ''
            try:
                while self._alive() and not shutdown_reason:
                    if stop.requested:
                        shutdown_reason = f'user interrupted with ctrl-c ({stop.signal_name})' \
                            if stop.signum == signal.SIGINT else f'received {stop.signal_name}'
                    elif self._collect(stopping=False):
                        shutdown_reason = 'a process with on_exit="shutdown" ended'
                    else:
                        stop.wait(0.05)
            except KeyboardInterrupt:  # a second signal before the shutdown began
                shutdown_reason = 'interrupted twice'
                self.sigterm_timeout = 0.0
            if shutdown_reason:
                self.say('WARNING', 'launch', f'{shutdown_reason}; shutting down')
                self._shutdown(stop)
            self._collect(stopping=bool(shutdown_reason))
            self._log.flush()
        self._log = None
        return 1 if self._failed else 0

    def _shutdown(self, stop: StopRequest) -> None:
        stages = ((signal.SIGINT, self.sigterm_timeout), (signal.SIGTERM, self.sigkill_timeout),
                  (signal.SIGKILL, 5.0))
        previous, timeout_before = '', 0.0
        for signum, timeout in stages:
            alive = self._alive()
            if not alive:
                return
            for running in alive:
                if previous:
                    self.say('ERROR', running.label,
                             f"process[{running.label}] failed to terminate '{timeout_before:g}' "
                             f"seconds after receiving '{previous}', escalating to "
                             f"'{signal.Signals(signum).name}'")
                self._signal(running, signum)
            now = time.monotonic()
            deadline = now + timeout
            young = [r for r in alive if signum == signal.SIGINT
                     and _handles_sigint_itself(r.spec) and now - r.started < START_GRACE]
            repeat = now + REPEAT_PERIOD
            try:
                while self._alive() and time.monotonic() < deadline:
                    self._collect(stopping=True)
                    time.sleep(0.05)
                    if young and time.monotonic() >= repeat:
                        # It may have dropped the first while its interpreter started.
                        for running in young:
                            if running.process.poll() is None and \
                                    time.monotonic() - running.started < START_GRACE + timeout:
                                self._signal(running, signal.SIGINT)
                        repeat += REPEAT_PERIOD
            except KeyboardInterrupt:
                self.say('WARNING', 'launch', 'interrupted again; escalating now')
            previous, timeout_before = signal.Signals(signum).name, timeout
