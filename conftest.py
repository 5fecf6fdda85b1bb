"""Workspace-wide test settings: every test gets a ROS domain of its own.

The domain id is reserved with a lock file (``bifr_bench.processes.reserve_domain``), so that
tests running in parallel — in this run (pytest-xdist), in another checkout, or a benchmark
— never share a domain. Discovery stays on this machine
(ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST). Nothing here imports ROS: a test that needs
rclpy imports it itself, and bifr_model's tests (src/bifr_model/test/conftest.py) do not
even reserve a domain.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent


@pytest.fixture(autouse=True)
def ros_domain(monkeypatch: pytest.MonkeyPatch) -> Iterator[int]:
    """Give the test a ROS domain id of its own (inherited by the processes it starts)."""
    from bifr_bench.processes import reserve_domain

    domain, fd = reserve_domain()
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
    """Keep the real-time tests (marked ``slow``) on one worker under ``-n N --dist loadgroup``.

    Each starts a whole node graph at kilohertz rates; two at once on a 2-core machine would
    starve each other and measure the machine instead of the bench. (tools/test.sh runs them
    in a phase of their own, one at a time.)
    """
    for item in items:
        if item.get_closest_marker('slow'):
            item.add_marker(pytest.mark.xdist_group('realtime'))
