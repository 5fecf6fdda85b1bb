"""SIGINT and SIGTERM as a request to stop cleanly, for every bifr process.

A node has to destroy itself, a recorder has to close its bag and a launcher has to end its
children when the user presses Ctrl-C or a supervisor sends SIGTERM; both signals then only
set a flag that the process's loop watches between callbacks. (rclpy's default handlers
raise KeyboardInterrupt wherever the interpreter is, also inside the executor while it takes
a message, which then fails with a RuntimeError.) A second signal while stopping raises
``KeyboardInterrupt`` (to hurry the stop), unless the process must not be interrupted (a
recorder closing its bag).
"""

from __future__ import annotations

import signal
import time
from types import FrameType, TracebackType
from typing import Any, Protocol

#: The exit status of a process that a stop request ended, as a shell reports a death by
#: that signal (128 + its number): 130 for SIGINT, 143 for SIGTERM.
STOP_STATUS = {signum: 128 + int(signum) for signum in (signal.SIGINT, signal.SIGTERM)}
#: The exit status after Ctrl-C (SIGINT).
INTERRUPTED = STOP_STATUS[signal.SIGINT]
#: s a launch gives a process between SIGINT and SIGTERM, and between SIGTERM and SIGKILL
#: (``bifr launch --sigterm-timeout/--sigkill-timeout``; upstream launch's defaults too).
SIGTERM_TIMEOUT = 5.0
SIGKILL_TIMEOUT = 5.0


class StopFlag(Protocol):
    """What a loop that can be stopped reads: a StopRequest or a threading.Event."""

    def is_set(self) -> bool: ...

    def wait(self, timeout: float) -> bool: ...


class StopRequest:
    """Context manager: while active, SIGINT/SIGTERM request a stop instead of killing.

    The handler only sets plain attributes: a handler runs in the main thread between any
    two bytecodes, also inside ``threading.Event.wait``'s own locked section, so a handler
    that took a lock (``Event.set``) could wait for itself forever — a launch deaf to
    SIGINT and SIGTERM alike until SIGKILL, seen once in a fresh-clone run. Waiting is
    sleeping (:meth:`wait`), which a signal interrupts to run the handler.

    Args:
        interruptible: whether a second signal raises ``KeyboardInterrupt``; if not, it is
            ignored.

    Attributes:
        signum: the signal that requested it (None before).
    """

    def __init__(self, interruptible: bool = True) -> None:
        self.interruptible = interruptible
        self.signum: int | None = None
        self._requested = False
        self._previous: dict[int, Any] = {}

    @property
    def requested(self) -> bool:
        """Whether a stop was requested."""
        return self._requested

    def is_set(self) -> bool:
        """Whether a stop was requested (as ``threading.Event.is_set``)."""
        return self._requested

    def wait(self, timeout: float) -> bool:
        """Sleep ``timeout`` s unless a stop was requested; whether one is (as
        ``threading.Event.wait``, but a request during the sleep ends it only at its end:
        poll with short timeouts)."""
        if not self._requested:
            time.sleep(timeout)
        return self._requested

    @property
    def signal_name(self) -> str:
        """``SIGINT`` / ``SIGTERM`` (empty before a request)."""
        return signal.Signals(self.signum).name if self.signum is not None else ''

    def _handle(self, signum: int, frame: FrameType | None) -> None:
        if self._requested:
            if self.interruptible:
                raise KeyboardInterrupt
            return
        self.signum = signum
        self._requested = True

    def __enter__(self) -> StopRequest:
        for signum in (signal.SIGINT, signal.SIGTERM):
            self._previous[signum] = signal.signal(signum, self._handle)
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 traceback: TracebackType | None) -> None:
        for signum, handler in self._previous.items():
            signal.signal(signum, handler)
