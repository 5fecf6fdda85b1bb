"""A NatNet server on this computer's loopback interface, for tests and dry runs of the lab
launch files: it answers NAT_CONNECT with NAT_SERVERINFO and streams NAT_FRAMEOFDATA frames
in the documented byte layout (bifr_bench.sources.natnet), unicast to the clients that
connected or multicast (TTL 0: the frames never leave the computer).

    python -m bifr_bench.sources.natnet_emulator --command-port 1510 --version 4.1

streams the virtual bench's markers (the mocap sensor model) at 200 Hz until Ctrl-C.
"""

from __future__ import annotations

import argparse
import socket
import time

import numpy as np
from bifr_model.config import MODELS

from bifr_bench.sources import natnet

LOOPBACK = '127.0.0.1'
# The host clock of the emulator: 10 MHz (Windows' QueryPerformanceFrequency on most
# machines Motive runs on), counting from an arbitrary origin as a real host's does.
CLOCK_FREQUENCY = 10_000_000


class NatNetEmulator:
    """A NatNet server bound to the loopback interface.

    Args:
        version: (major, minor) of the stream.
        command_port: its command port (0: any free port; see ``command_port``).
        multicast: stream to ``group``:``data_port`` instead of to the connected clients.
        group: the multicast group.
        data_port: the multicast data port.
        clock_origin: the host clock's reading at time.time() = 0, s (arbitrary).
    """

    def __init__(self, version: tuple[int, int] = (4, 1), command_port: int = 0,
                 multicast: bool = False, group: str = '239.255.42.99',
                 data_port: int = 1511, clock_origin: float = -1.7e9 + 12345.678):
        self.version = version
        self.multicast = multicast
        self.group = group
        self.data_port = data_port
        self.clock_origin = clock_origin
        self.socket = socket.socket(socket.AF_INET, socket.SOCK_DGRAM, socket.IPPROTO_UDP)
        self.socket.bind((LOOPBACK, command_port))
        self.socket.setblocking(False)
        if multicast:
            self.socket.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_IF,
                                   socket.inet_aton(LOOPBACK))
            self.socket.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 0)
        self.command_port = self.socket.getsockname()[1]
        self.clients: set[tuple[str, int]] = set()
        self.sent = 0
        self.requests = 0

    def ticks(self, wall_time: float) -> int:
        """The host clock's reading at ``wall_time`` (s, time.time())."""
        return int(round((wall_time + self.clock_origin) * CLOCK_FREQUENCY))

    def serve_requests(self) -> None:
        """Answer the NAT_CONNECTs that arrived; remember the clients (unicast)."""
        while True:
            try:
                data, address = self.socket.recvfrom(65536)
            except (BlockingIOError, InterruptedError, ConnectionRefusedError):
                return
            message = int.from_bytes(data[:2], 'little') if len(data) >= 2 else -1
            if message == natnet.NAT_CONNECT:
                self.requests += 1
                self.socket.sendto(natnet.encode_server_info(
                    (*self.version, 0, 0), CLOCK_FREQUENCY, self.data_port, self.multicast,
                    self.group), address)
            if message in (natnet.NAT_CONNECT, natnet.NAT_KEEPALIVE):
                self.clients.add(address)

    def send_datagram(self, datagram: bytes) -> None:
        """Send raw bytes to every receiver (for garbage and truncated packets too)."""
        targets = [(self.group, self.data_port)] if self.multicast else sorted(self.clients)
        for target in targets:
            try:
                self.socket.sendto(datagram, target)
            except OSError:
                self.clients.discard(target)

    def send_frame(self, number: int, marker_ids: list[int], positions: np.ndarray,
                   occluded: np.ndarray, capture_time: float, transmit_time: float) -> None:
        """Stream one frame: labeled markers at ``positions`` (k, 3) (stream units),
        exposed at ``capture_time`` and sent at ``transmit_time`` (both s, time.time())."""
        frame = natnet.Frame(
            number=number, marker_sets={'bench': np.asarray(positions, dtype=float)},
            labeled_ids=np.asarray(marker_ids), labeled_positions=np.asarray(positions),
            labeled_params=np.where(occluded, natnet.OCCLUDED, 0),
            timestamp=number / 200.0, mid_exposure=self.ticks(capture_time),
            transmit=self.ticks(transmit_time))
        self.send_datagram(natnet.encode_frame(frame, self.version))
        self.sent += 1

    def close(self) -> None:
        self.socket.close()

    def __enter__(self) -> NatNetEmulator:
        return self

    def __exit__(self, *exc_info: object) -> None:
        self.close()


def main(args: list[str] | None = None) -> int:
    from bifr_model.bench_physics import Bench
    from bifr_model.config import default_config

    from bifr_bench.sensors.mocap import MocapModel, MocapSettings

    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--command-port', type=int, default=1510)
    parser.add_argument('--version', default='4.1', choices=('3.0', '3.1', '4.0', '4.1'))
    parser.add_argument('--multicast', action='store_true')
    parser.add_argument('--model', default='A', choices=MODELS)
    parser.add_argument('--latency', type=float, default=0.005,
                        help='exposure to transmit, s')
    parsed = parser.parse_args(args)
    major, minor = map(int, parsed.version.split('.'))
    emulator = NatNetEmulator((major, minor), parsed.command_port, parsed.multicast)
    config = default_config(parsed.model)
    rate = 200.0
    bench = Bench(config, 'oscillatory', dt=1 / rate)
    model = MocapModel(MocapSettings(), config.bench.rod_length)
    print(f'NatNet {parsed.version} emulator on {LOOPBACK}:{emulator.command_port}', flush=True)
    number = 0
    start: float | None = None
    try:
        while True:
            emulator.serve_requests()
            state = bench.advance(1)
            positions, visible = model.frames(state.time[-1:], state.pendulum_angle[-1:],
                                              state.flapping_angle[-1:])
            # The clock starts with the first frame computed (the physics' set-up is slow).
            start = time.time() if start is None else start
            capture = start + number / rate
            time.sleep(max(0.0, capture + parsed.latency - time.time()))
            emulator.send_frame(number, [1, 2, 3, 4, 5, 6], np.nan_to_num(positions[0]),
                                ~visible[0], capture, time.time())
            number += 1
    except KeyboardInterrupt:
        pass
    finally:
        emulator.close()
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
