"""The motion capture's live source (``source:=natnet``): NatNet datagrams in, the six
bench markers out, stamped at their capture time. Pure: no sockets, no ROS.

Capture-time stamps. A NatNet 3.x/4.x frame carries, in the tracker host's clock (ticks at
the frequency of NAT_SERVERINFO), the cameras' mid-exposure instant t_exp and the instant
it was sent, t_tx. The host's clock is not ours: with the receive time t_rx (our clock,
the kernel's arrival stamp), each frame gives the offset o = t_rx − t_tx/f = o_true +
transit. The transit is never negative, so the lowest o of the last ``clock_window``
seconds is the offset plus the shortest transit (NTP's minimum-delay filter); the stamp is
t_exp/f + that offset. Its error: stamps are late by the shortest transit of the window
(tens of µs on one switch; ASSUMPTION: below 0.2 ms on the lab's LAN) plus the clocks'
drift over the window (≤ 100 ppm × 5 s = 0.5 ms, ASSUMPTION: quartz clocks; a sliding
window follows the drift). Without a clock frequency (no NAT_SERVERINFO and none
configured) frames are stamped when received, the latency uncorrected, and the
diagnostics say so.
"""

from __future__ import annotations

import ipaddress
from collections import deque
from dataclasses import dataclass

import numpy as np

from bifr_bench.parameters import check_fields, out_of_range, setting
from bifr_bench.sources import natnet

MARKER_COUNT = 6


@dataclass(frozen=True)
class NatNetSettings:
    """How to reach the tracker and which of its markers are the bench's six."""

    server_address: str = setting('127.0.0.1', 'IPv4 address of the tracker host (Motive)')
    local_address: str = setting('127.0.0.1', "IPv4 address of this computer's interface "
                                 'towards the tracker')
    multicast: bool = setting(False, 'receive the multicast stream (true) or ask for a '
                              "unicast one (false), as set in Motive's streaming pane")
    multicast_group: str = setting('239.255.42.99', 'multicast group of the stream')
    command_port: int = setting(1510, "the server's command port", minimum=0, maximum=65535)
    data_port: int = setting(1511, 'the multicast data port', minimum=0, maximum=65535)
    version: float = setting(4.1, 'NatNet stream version (major.minor, 3.0 .. 4.9) assumed '
                             "until the server's NAT_SERVERINFO tells it", minimum=3.0,
                             maximum=4.9)
    clock_frequency: float = setting(0.0, "the tracker host's clock, ticks/s, Hz, until "
                                     'NAT_SERVERINFO tells it (0: unknown)',
                                     minimum=0.0, maximum=1e12)
    marker_ids: list[int] = setting(
        [1, 2, 3, 4, 5, 6], 'labeled-marker ids (model id << 16 | marker id, as NatNet '
        'streams them) of the bench markers 1..6', minimum=0, maximum=2**31 - 1,
        length=MARKER_COUNT)
    length_unit: float = setting(1.0, 'metres per unit of the stream (Motive: 1 m)',
                                 minimum=1e-6, maximum=1e3)
    clock_window: float = setting(5.0, 'window of the clock-offset estimate, s',
                                  minimum=0.1, maximum=600.0)
    keepalive_period: float = setting(1.0, 'period of the connect/keep-alive requests, s',
                                      minimum=0.05, maximum=60.0)

    def __post_init__(self) -> None:
        check_fields(self, out_of_range('natnet'))
        for name in ('server_address', 'local_address', 'multicast_group'):
            try:
                address = ipaddress.IPv4Address(getattr(self, name))
            except ValueError as error:
                raise ValueError(f'natnet {name} = {getattr(self, name)!r} is not an IPv4 '
                                 f'address: allowed dotted quads such as 127.0.0.1') from error
            if name == 'multicast_group' and not address.is_multicast:
                raise ValueError(f'natnet multicast_group = {self.multicast_group!r} is not '
                                 f'a multicast address: allowed 224.0.0.0 .. 239.255.255.255')
        if len(set(self.marker_ids)) != MARKER_COUNT:
            raise ValueError(f'natnet marker_ids = {self.marker_ids!r} repeats an id: allowed '
                             f'six different ids')

    @property
    def major_minor(self) -> tuple[int, int]:
        """The version as (major, minor): 4.1 → (4, 1)."""
        major = int(self.version + 1e-9)
        return major, int(round((self.version - major) * 10))


@dataclass(frozen=True)
class MarkerSample:
    """One frame of the six bench markers.

    Attributes:
        stamp: capture time (mid-exposure), s, in the receive clock.
        positions: (6, 3) m, NaN where not visible.
        visible: (6,) bool.
        latency: receive − capture, s (NaN when uncorrected).
        frame_number: the tracker's frame number.
    """

    stamp: float
    positions: np.ndarray
    visible: np.ndarray
    latency: float
    frame_number: int


class CaptureClock:
    """The tracker clock's offset to ours: the lowest (receive − transmit) of a window."""

    def __init__(self, window: float):
        self.window = window
        self._offsets: deque[tuple[float, float]] = deque()

    def offset(self, transmit: float, receive: float) -> float:
        """Add one frame's (transmit s host clock, receive s our clock); return the offset."""
        here = receive - transmit
        # A monotonic deque: the window's minimum is always at its left end.
        while self._offsets and self._offsets[-1][1] >= here:
            self._offsets.pop()
        self._offsets.append((receive, here))
        while receive - self._offsets[0][0] > self.window:
            self._offsets.popleft()
        return self._offsets[0][1]


class NatNetAcquisition:
    """Datagrams → :class:`MarkerSample`; everything wrong is counted, nothing raises.

    Args:
        settings: the stream's settings.
    """

    def __init__(self, settings: NatNetSettings):
        self.settings = settings
        self.version = settings.major_minor
        self.clock_frequency = settings.clock_frequency
        self.server: natnet.ServerInfo | None = None
        self.clock = CaptureClock(settings.clock_window)
        self.slot = {marker_id: k for k, marker_id in enumerate(settings.marker_ids)}
        self.frames = 0
        self.malformed = 0
        self.dropped_frames = 0
        self.gaps = 0
        self.occluded = np.zeros(MARKER_COUNT, dtype=int)
        self.last_error = ''
        self.last_latency = float('nan')
        self._last_number: int | None = None

    def receive(self, datagram: bytes, receive_time: float) -> MarkerSample | None:
        """Handle one datagram received at ``receive_time`` (s, our clock).

        Returns the frame's sample, or None (server info, other messages, bad packets).
        """
        try:
            message, payload = natnet.split_packet(datagram)
            if message == natnet.NAT_SERVERINFO:
                self._server_info(natnet.parse_server_info(payload))
                return None
            if message != natnet.NAT_FRAMEOFDATA:
                return None
            frame = natnet.parse_frame(payload, self.version)
        except natnet.NatNetError as error:
            self.malformed += 1
            self.last_error = str(error)
            return None
        return self._sample(frame, receive_time)

    def _server_info(self, info: natnet.ServerInfo) -> None:
        major, minor = info.natnet_version[:2]
        if major not in natnet.SUPPORTED_MAJOR_VERSIONS:
            raise natnet.NatNetError(f'the server streams NatNet {major}.{minor}; 3.x and 4.x '
                                     f'are supported')
        self.server = info
        self.version = (major, minor)
        if info.clock_frequency > 0:
            self.clock_frequency = float(info.clock_frequency)

    def _sample(self, frame: natnet.Frame, receive_time: float) -> MarkerSample:
        self.frames += 1
        if self._last_number is not None and frame.number > self._last_number + 1:
            self.dropped_frames += frame.number - self._last_number - 1
            self.gaps += 1
        self._last_number = frame.number
        positions = np.full((MARKER_COUNT, 3), np.nan)
        visible = np.zeros(MARKER_COUNT, dtype=bool)
        for marker_id, xyz, params in zip(frame.labeled_ids, frame.labeled_positions,
                                          frame.labeled_params, strict=True):
            k = self.slot.get(int(marker_id))
            if k is not None and not params & natnet.OCCLUDED and np.all(np.isfinite(xyz)):
                positions[k] = xyz * self.settings.length_unit
                visible[k] = True
        self.occluded += ~visible
        stamp, latency = receive_time, float('nan')
        if self.clock_frequency > 0 and frame.transmit > 0:
            offset = self.clock.offset(frame.transmit / self.clock_frequency, receive_time)
            stamp = frame.mid_exposure / self.clock_frequency + offset
            latency = receive_time - stamp
        self.last_latency = latency
        return MarkerSample(stamp, positions, visible, latency, frame.number)
