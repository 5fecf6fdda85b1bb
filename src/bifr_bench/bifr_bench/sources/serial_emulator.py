"""A line-oriented serial device on a pseudo-terminal, for tests and dry runs: the device
side writes lines into the pty's master; the node opens the slave through a stable link
(as a lab opens /dev/serial/by-id/...), which an unplug removes and a replug points at a
new pty — the device comes back at the same path, on a new terminal, as a USB adapter does.
"""

from __future__ import annotations

import os
from pathlib import Path


class PtySerialDevice:
    """A serial device behind ``link``.

    Args:
        link: the path the node opens (a symbolic link to the pty's slave).
    """

    def __init__(self, link: Path):
        self.link = Path(link)
        self.master: int | None = None
        self.plug()

    def plug(self) -> None:
        """Connect: a new pty, and ``link`` pointing at its slave."""
        master, slave = os.openpty()
        name = os.ttyname(slave)
        # The slave stays closed here: the node's open sets its line discipline (raw).
        os.close(slave)
        temporary = self.link.with_name(self.link.name + '.new')
        temporary.unlink(missing_ok=True)
        temporary.symlink_to(name)
        os.replace(temporary, self.link)
        self.master = master

    def unplug(self) -> None:
        """Disconnect: the node's next read fails (EIO), and the link is gone."""
        if self.master is not None:
            os.close(self.master)
            self.master = None
        self.link.unlink(missing_ok=True)

    def write(self, data: bytes) -> None:
        """Send bytes as the device would."""
        assert self.master is not None, 'the device is unplugged'
        os.write(self.master, data)

    def close(self) -> None:
        self.unplug()

    def __enter__(self) -> PtySerialDevice:
        return self

    def __exit__(self, *exc_info: object) -> None:
        self.close()
