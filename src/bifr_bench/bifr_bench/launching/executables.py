"""Finding files the way ``ros2 run`` and ``ros2 launch`` do: through the ament index."""

from __future__ import annotations

import os
from pathlib import Path

from ament_index_python.packages import (
    PackageNotFoundError,
    get_package_prefix,
    get_package_share_directory,
)

from bifr_bench.launching.errors import LaunchError


def find_executable(package: str, executable: str) -> Path:
    """The executable ``ros2 run package executable`` starts: ``PREFIX/lib/PACKAGE/EXEC``.

    Raises:
        LaunchError: the package is not installed, or has no such executable.
    """
    try:
        prefix = Path(get_package_prefix(package))
    except (PackageNotFoundError, ValueError) as error:
        raise LaunchError(f"package '{package}' not found (is it built and sourced?)") from error
    path = prefix / 'lib' / package / executable
    if not (path.is_file() and os.access(path, os.X_OK)):
        directory = prefix / 'lib' / package
        found = sorted(p.name for p in directory.iterdir()
                       if p.is_file() and os.access(p, os.X_OK)) if directory.is_dir() else []
        raise LaunchError(f"package '{package}' has no executable '{executable}' "
                          f"(it has: {', '.join(found) or 'none'})")
    return path


def find_launch_file(package: str, file_name: str) -> Path:
    """A launch file of a package, searched in its share directory (``ros2 launch PKG FILE``).

    Raises:
        LaunchError: no such package, or no such file (or several) in its share directory.
    """
    try:
        share = Path(get_package_share_directory(package))
    except (PackageNotFoundError, ValueError) as error:
        raise LaunchError(f"package '{package}' not found (is it built and sourced?)") from error
    matches = sorted(p for p in share.rglob(file_name) if p.is_file())
    if not matches:
        raise LaunchError(f"package '{package}' has no launch file '{file_name}' in {share}")
    if len(matches) > 1:
        raise LaunchError(f"package '{package}' has several files '{file_name}': "
                          + ', '.join(str(m) for m in matches))
    return matches[0]
