"""bifr_model's tests need no ROS: no domain to reserve, nothing of bifr_bench imported.

The workspace's conftest.py gives every test a ROS domain of its own (an autouse fixture
that imports bifr_bench). This package is the numerics only, so that fixture is replaced
here by one that does nothing: these tests run where neither ROS nor bifr_bench can be
imported (test/test_layers.py checks it in such an interpreter).
"""

from __future__ import annotations

import pytest


@pytest.fixture(autouse=True)
def ros_domain() -> None:
    """No ROS domain: the numerics never open one."""
