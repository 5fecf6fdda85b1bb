"""Test support without ROS: a domain of one's own, and node processes that always end.

Tests and benchmarks of the bench start real processes and talk to them over real DDS. This
module keeps that safe to run in parallel, and needs no ROS itself (the root conftest.py
uses it for every test, also those of bifr_model): every process is started in its own
session and ended (SIGINT, then SIGTERM, then SIGKILL) when the test leaves its ``with``
block, its output goes to a log file, and each test reserves a ROS domain no other run on
the machine uses. The in-process probe of the ROS graph is :mod:`bifr_bench.testing`.
"""

from __future__ import annotations

import os
import re
import signal
import subprocess
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from bifr_bench.children import dying_with_parent

# Fast DDS derives its ports from the domain id; ids above 232 overflow the port range.
_DOMAIN_IDS = range(1, 233)


def reserve_domain() -> tuple[int, int]:
    """Reserve a ROS domain id no other test or benchmark on this machine is using.

    The reservation is an exclusive lock on a file in the system's temporary directory,
    held until the returned file descriptor is closed (or the process ends).

    Returns:
        (domain id, file descriptor of the lock).
    """
    import fcntl
    import tempfile

    lock_dir = Path(tempfile.gettempdir()) / 'bifr-ros-domains'
    lock_dir.mkdir(exist_ok=True)
    start = os.getpid() % len(_DOMAIN_IDS)
    for offset in range(len(_DOMAIN_IDS)):
        domain = _DOMAIN_IDS[(start + offset) % len(_DOMAIN_IDS)]
        fd = os.open(lock_dir / f'{domain}.lock', os.O_CREAT | os.O_RDWR, 0o666)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            return domain, fd
        except BlockingIOError:
            os.close(fd)
    raise RuntimeError('every ROS domain id 1..232 is in use by other test runs')


def executable(package: str, name: str) -> str:
    """Return the path of an executable that ``ros2 run package name`` would start."""
    from ament_index_python.packages import get_package_prefix

    path = Path(get_package_prefix(package)) / 'lib' / package / name
    if not path.exists():
        raise FileNotFoundError(f'{package} has no executable {name!r} ({path})')
    return str(path)


def node_command(executable_name: str, parameters: dict[str, Any] | None = None,
                 package: str = 'bifr_bench') -> list[str]:
    """The command line that runs a node with ``-p name:=value`` for each parameter."""
    argv = [executable(package, executable_name)]
    if parameters:
        argv.append('--ros-args')
        for name, value in parameters.items():
            text = str(value).lower() if isinstance(value, bool) else str(value)
            argv += ['-p', f'{name}:={text}']
    return argv


class ManagedProcess:
    """A child process whose output goes to a log file and that always gets ended.

    Use it as a context manager; leaving the block stops the process.
    """

    def __init__(self, argv: Sequence[str], log_path: Path, env: dict[str, str] | None = None):
        self.argv = list(argv)
        self.log_path = Path(log_path)
        self.env = env
        self.process: subprocess.Popen[bytes] | None = None

    def start(self) -> ManagedProcess:
        """Start the process."""
        self.log_path.parent.mkdir(parents=True, exist_ok=True)
        # The child also ends when the test process dies without cleaning up (a killed
        # pytest): it must never linger on a domain the next test reserves.
        with open(self.log_path, 'wb') as log:
            self.process = subprocess.Popen(
                dying_with_parent(self.argv, env=self.env), stdout=log,
                stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, env=self.env,
                start_new_session=True)
        return self

    @property
    def pid(self) -> int:
        assert self.process is not None
        return self.process.pid

    def poll(self) -> int | None:
        """Return the exit code, or None while it runs."""
        assert self.process is not None
        return self.process.poll()

    def output(self) -> str:
        """Return everything the process printed so far."""
        return self.log_path.read_text(errors='replace') if self.log_path.exists() else ''

    def wait_for_output(self, pattern: str, timeout: float) -> re.Match[str]:
        """Wait until the output matches ``pattern``; raise if the process ends first."""
        deadline = time.monotonic() + timeout
        while True:
            match = re.search(pattern, self.output(), re.MULTILINE)
            if match:
                return match
            if self.poll() is not None:
                raise RuntimeError(
                    f'{self.argv[0]} exited with {self.poll()} before printing {pattern!r}:\n'
                    f'{self.output()[-3000:]}')
            if time.monotonic() > deadline:
                raise TimeoutError(
                    f'{self.argv[0]} did not print {pattern!r} within {timeout} s:\n'
                    f'{self.output()[-3000:]}')
            time.sleep(0.05)

    def wait(self, timeout: float) -> int:
        """Wait for the process to end by itself and return its exit code."""
        assert self.process is not None
        return self.process.wait(timeout)

    def signal(self, signum: int) -> None:
        """Send a signal to the process's whole session."""
        assert self.process is not None
        if self.process.poll() is None:
            try:
                os.killpg(self.process.pid, signum)
            except ProcessLookupError:
                pass

    def stop(self, timeout: float = 10.0) -> int:
        """End the process: SIGINT, then SIGTERM, then SIGKILL, each after ``timeout``."""
        assert self.process is not None
        for signum in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
            self.signal(signum)
            try:
                return self.process.wait(timeout)
            except subprocess.TimeoutExpired:
                continue
        return self.process.wait()

    def __enter__(self) -> ManagedProcess:
        return self.start()

    def __exit__(self, *exc_info: Any) -> None:
        self.stop()
