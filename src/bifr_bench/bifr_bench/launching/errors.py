"""Errors of ``bifr launch``."""

from __future__ import annotations

from pathlib import Path


class LaunchError(Exception):
    """A launch file bifr cannot run, with where: ``file:line: message``."""

    def __init__(self, message: str, path: Path | None = None, line: int | None = None):
        where = f'{path}:{line}: ' if path is not None and line is not None else (
            f'{path}: ' if path is not None else '')
        super().__init__(where + message)
        self.path = path
        self.line = line
