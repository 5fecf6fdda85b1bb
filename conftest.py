"""Workspace-wide test settings: every test gets a ROS domain of its own.

The domain id is reserved with a lock file in the system's temporary directory, so that
tests running in parallel — in this run (pytest-xdist) or in another checkout — never share
a domain. Discovery stays on this machine (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST).
"""

from __future__ import annotations

import fcntl
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent
# Fast DDS derives its ports from the domain id; ids above 232 overflow the port range.
_DOMAIN_IDS = range(1, 233)


def _reserve_domain() -> tuple[int, int]:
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


@pytest.fixture(autouse=True)
def ros_domain(monkeypatch: pytest.MonkeyPatch) -> Iterator[int]:
    """Give the test a ROS domain id of its own (inherited by the processes it starts)."""
    domain, fd = _reserve_domain()
    monkeypatch.setenv('ROS_DOMAIN_ID', str(domain))
    monkeypatch.setenv('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    monkeypatch.setenv('ROS_LOG_DIR', str(ROOT / 'build' / 'ros-log'))
    try:
        yield domain
    finally:
        os.close(fd)


@pytest.fixture
def log_dir(request: pytest.FixtureRequest) -> Path:
    """A directory under build/ for the logs of the processes this test starts."""
    name = request.node.nodeid.replace('/', '.').replace('::', '.')
    path = ROOT / 'build' / 'test-logs' / ''.join(c if c.isalnum() or c in '._-[]' else '_'
                                                  for c in name)
    path.mkdir(parents=True, exist_ok=True)
    return path


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Run the real-time tests (marked ``slow``) one after another on a single worker.

    Each starts a whole node graph at kilohertz rates; two at once on a 2-core machine would
    starve each other and measure the machine instead of the bench. The other tests run
    beside them on the other worker (``--dist loadgroup``).
    """
    for item in items:
        if item.get_closest_marker('slow'):
            item.add_marker(pytest.mark.xdist_group('realtime'))
