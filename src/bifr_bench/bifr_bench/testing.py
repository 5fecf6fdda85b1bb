"""Test support: real node processes and an in-process probe of the ROS graph.

Tests of the bench start real processes and talk to them over real DDS. This module keeps
that safe to run in parallel: every process is started in its own session and ended (SIGINT,
then SIGTERM, then SIGKILL) when the test leaves its ``with`` block, its output goes to a
log file, and waiting for the graph spins an executor on events, never a bare sleep.
"""

from __future__ import annotations

import os
import re
import signal
import subprocess
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import rclpy
from rclpy.context import Context
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy, HistoryPolicy, DurabilityPolicy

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


def reliable_qos(depth: int = 5000) -> QoSProfile:
    """Reliable, volatile, keep-last QoS deep enough that a test loses nothing."""
    return QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST,
                      depth=depth, durability=DurabilityPolicy.VOLATILE)


@dataclass
class Collector:
    """Messages one probe subscription received, with the count of matched publishers.

    ``receive_times`` are monotonic, ``receive_wall`` system-clock seconds (comparable with
    stamps, which are system time).

    A raw collector keeps the serialized bytes (cheap enough to keep up with kilohertz
    topics); ``decoded()`` deserializes them afterwards.
    """

    topic: str
    message_class: type
    raw: bool = False
    messages: list[Any] = field(default_factory=list)
    receive_times: list[float] = field(default_factory=list)
    receive_wall: list[float] = field(default_factory=list)
    matched: int = 0

    def decoded(self) -> list[Any]:
        """The messages, deserialized."""
        if not self.raw:
            return self.messages
        from rclpy.serialization import deserialize_message

        return [deserialize_message(data, self.message_class) for data in self.messages]


class GraphProbe:
    """An rclpy node of its own context, for a test to subscribe and publish with."""

    def __init__(self, name: str = 'test_probe'):
        self.context = Context()
        rclpy.init(context=self.context)
        self.node = Node(name, context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)

    def subscribe(self, topic: str, message_class: type, qos: QoSProfile | None = None,
                  raw: bool = False) -> Collector:
        """Subscribe to ``topic`` and collect what arrives."""
        collector = Collector(topic, message_class, raw)

        def on_message(message: Any) -> None:
            collector.messages.append(message)
            collector.receive_times.append(time.monotonic())
            collector.receive_wall.append(time.time())

        def on_matched(info: Any) -> None:
            collector.matched = info.current_count

        self.node.create_subscription(
            message_class, topic, on_message, qos or reliable_qos(), raw=raw,
            event_callbacks=SubscriptionEventCallbacks(matched=on_matched))
        return collector

    def spin_until(self, predicate: Callable[[], bool], timeout: float,
                   what: str = 'condition') -> None:
        """Process callbacks until ``predicate()`` holds; raise TimeoutError after ``timeout``."""
        deadline = time.monotonic() + timeout
        while not predicate():
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                raise TimeoutError(f'{what} not reached within {timeout} s')
            self.executor.spin_once(timeout_sec=min(remaining, 0.1))

    def spin_for(self, duration: float) -> None:
        """Process callbacks for ``duration`` seconds (to collect a stream of messages)."""
        deadline = time.monotonic() + duration
        while (remaining := deadline - time.monotonic()) > 0:
            self.executor.spin_once(timeout_sec=min(remaining, 0.1))

    def close(self) -> None:
        """Destroy the node and shut its context down."""
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.shutdown(context=self.context)

    def __enter__(self) -> GraphProbe:
        return self

    def __exit__(self, *exc_info: Any) -> None:
        self.close()
