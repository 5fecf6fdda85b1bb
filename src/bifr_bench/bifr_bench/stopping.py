"""SIGINT and SIGTERM as a request to stop cleanly, for every bifr process.

A node has to destroy itself, a recorder has to close its bag and a launcher has to end its
children when the user presses Ctrl-C or a supervisor sends SIGTERM; both signals then only
set an event that the process's loop watches between callbacks. (rclpy's default handlers
raise KeyboardInterrupt wherever the interpreter is, also inside the executor while it takes
a message, which then fails with a RuntimeError.) A second signal while stopping raises
``KeyboardInterrupt`` (to hurry the stop), unless the process must not be interrupted (a
recorder closing its bag).
"""

from __future__ import annotations

import signal
import threading
from types import FrameType, TracebackType
from typing import Any


class StopRequest:
    """Context manager: while active, SIGINT/SIGTERM set ``event`` instead of killing.

    Args:
        interruptible: whether a second signal raises ``KeyboardInterrupt``; if not, it is
            ignored.

    Attributes:
        event: set when a stop was requested.
        signum: the signal that requested it (None before).
    """

    def __init__(self, interruptible: bool = True) -> None:
        self.interruptible = interruptible
        self.event = threading.Event()
        self.signum: int | None = None
        self._previous: dict[int, Any] = {}

    @property
    def requested(self) -> bool:
        """Whether a stop was requested."""
        return self.event.is_set()

    @property
    def signal_name(self) -> str:
        """``SIGINT`` / ``SIGTERM`` (empty before a request)."""
        return signal.Signals(self.signum).name if self.signum is not None else ''

    def _handle(self, signum: int, frame: FrameType | None) -> None:
        if self.event.is_set():
            if self.interruptible:
                raise KeyboardInterrupt
            return
        self.signum = signum
        self.event.set()

    def __enter__(self) -> StopRequest:
        for signum in (signal.SIGINT, signal.SIGTERM):
            self._previous[signum] = signal.signal(signum, self._handle)
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 traceback: TracebackType | None) -> None:
        for signum, handler in self._previous.items():
            signal.signal(signum, handler)
