"""The NatNet transport: UDP sockets to a NatNet server, unicast or multicast. No ROS.

Unicast (Motive's "Unicast" transmission type): the client sends NAT_CONNECT to the
server's command port and repeats a keep-alive; the server answers NAT_SERVERINFO and
streams the frames to the address the requests came from (the SDK's client reads frames on
its command socket in this mode). Multicast: the frames go to the group's data port; a
NAT_CONNECT to the command port still brings NAT_SERVERINFO (version, clock frequency).
Every datagram is stamped with the kernel's arrival time (SO_TIMESTAMPNS, CLOCK_REALTIME,
the clock of ROS stamps), so a busy node does not add its own delay to the stamps.
"""

from __future__ import annotations

import socket
import struct
import time

from bifr_bench.sources import natnet
from bifr_bench.sources.natnet_acquisition import NatNetSettings

_TIMESTAMP = struct.Struct('qq')      # struct timespec on 64-bit Linux
# Python names no SO_TIMESTAMPNS; Linux's value (asm-generic/socket.h, x86-64 and arm64).
SO_TIMESTAMPNS = getattr(socket, 'SO_TIMESTAMPNS', 35)
RECEIVE_BUFFER = 64 * 1024


def _stamped_socket() -> socket.socket:
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM, socket.IPPROTO_UDP)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    sock.setsockopt(socket.SOL_SOCKET, SO_TIMESTAMPNS, 1)
    # A loaded 2-core machine may not read for a while: room for about a second of frames.
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4 * 1024 * 1024)
    sock.setblocking(False)
    return sock


class NatNetLink:
    """The sockets of one NatNet client.

    Args:
        settings: addresses and ports.

    Raises:
        OSError: a socket cannot be bound (address not on this computer, port in use).
    """

    def __init__(self, settings: NatNetSettings):
        self.settings = settings
        self.command = _stamped_socket()
        self.command.bind((settings.local_address, 0))
        self.data: socket.socket | None = None
        if settings.multicast:
            self.data = _stamped_socket()
            self.data.bind((settings.multicast_group, settings.data_port))
            self.data.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP,
                                 socket.inet_aton(settings.multicast_group)
                                 + socket.inet_aton(settings.local_address))
        self._last_request = -float('inf')
        self.requests = 0
        self.send_errors = 0

    def request(self, now: float) -> None:
        """Send NAT_CONNECT (and, in unicast, the keep-alive) once per keep-alive period."""
        if now - self._last_request < self.settings.keepalive_period:
            return
        self._last_request = now
        target = (self.settings.server_address, self.settings.command_port)
        try:
            self.command.sendto(natnet.packet(natnet.NAT_CONNECT, b''), target)
            if not self.settings.multicast:
                self.command.sendto(natnet.packet(natnet.NAT_KEEPALIVE, b''), target)
            self.requests += 1
        except OSError:
            # The server's host unreachable (cable out): counted, tried again next period.
            self.send_errors += 1

    def receive(self) -> list[tuple[bytes, float]]:
        """Every datagram waiting, with its arrival time (s, CLOCK_REALTIME)."""
        out = []
        for sock in (self.command, self.data):
            while sock is not None:
                try:
                    data, ancillary, _, _ = sock.recvmsg(RECEIVE_BUFFER, 64)
                except (BlockingIOError, InterruptedError):
                    break
                except OSError:
                    # e.g. ECONNREFUSED after an ICMP "port unreachable": nobody serves yet.
                    break
                arrival = time.time()
                for level, kind, value in ancillary:
                    if level == socket.SOL_SOCKET and kind == SO_TIMESTAMPNS:
                        seconds, nanoseconds = _TIMESTAMP.unpack(value[:_TIMESTAMP.size])
                        arrival = seconds + nanoseconds * 1e-9
                out.append((data, arrival))
        return out

    def close(self) -> None:
        self.command.close()
        if self.data is not None:
            self.data.close()
