"""What a launch file describes once evaluated: the processes to start and the arguments."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

OUTPUTS = ('screen', 'log', 'both')


@dataclass(frozen=True)
class ProcessSpec:
    """One process to start.

    Attributes:
        name: the label of its output (``[name-1] ...``): the node name, or the executable's.
        argv: the command line; a node's ends in its ``--ros-args``.
        env: variables added to the environment.
        cwd: working directory; None: the launcher's.
        output: ``screen`` (prefixed on the launcher's stdout), ``log`` (a log file) or both.
        shutdown_on_exit: when it exits, the whole launch shuts down (``on_exit="shutdown"``).
        source: ``file:line`` of the tag it comes from.
    """

    name: str
    argv: tuple[str, ...]
    env: tuple[tuple[str, str], ...] = ()
    cwd: Path | None = None
    output: str = 'log'
    shutdown_on_exit: bool = False
    source: str = ''


@dataclass(frozen=True)
class ArgumentSpec:
    """A declared ``<arg>``: what ``--show-args`` prints."""

    name: str
    default: str | None
    description: str
    choices: tuple[str, ...] = ()
    source: str = ''


@dataclass
class LaunchPlan:
    """A launch file's processes, in start order, and the arguments it declares."""

    processes: list[ProcessSpec] = field(default_factory=list)
    arguments: list[ArgumentSpec] = field(default_factory=list)
