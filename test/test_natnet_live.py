"""The mocap node with ``source:=natnet`` against a NatNet server emulator on the loopback
interface: real NatNet packets (bifr_bench.sources.natnet's documented layout) over real
UDP, unicast and multicast (TTL 0), into the real node, out on real DDS.

The emulator stamps each frame's mid-exposure 20 ms before it sends it, in a host clock of
its own origin; the node must stamp every frame at its exposure (never before it, and late
by no more than the loopback's shortest transit), map the labeled ids to markers 1..6, flag
occlusions, count lost frames, and count — never die of — garbage and truncated packets.
"""

from __future__ import annotations

import socket
import time
from pathlib import Path

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus

from bifr_bench.sources.natnet_emulator import NatNetEmulator
from bifr_bench.testing import GraphProbe, ManagedProcess, node_command
from bifr_msgs.msg import MarkerFrame

pytestmark = pytest.mark.slow

IDS = [(1 << 16) | 11, (1 << 16) | 12, 2013, 2014, 7, 8]   # model:marker ids and plain ids
LATENCY = 0.020          # exposure to transmit, s
FRAMES = 400
LOST = range(150, 153)   # frame numbers the emulator never sends
BAD_PACKETS = 8          # garbage and truncated datagrams, one every 50 frames
BAD = (b'\x07\x00\xff\x7f' + bytes(10),            # says 32767 bytes, has 10
       b'\x07\x00\x08\x00' + b'\xff' * 8,            # frame -1, marker sets -1
       b'\x07\x00',                                  # half a header
       b'\x07\x00\x06\x00' + bytes(6))               # a frame cut after its number
# Stamps are late by the loopback's shortest transit in the clock window: generous for a
# loaded 2-core machine, and well below the 20 ms an uncorrected latency would leave.
LATE_BY_AT_MOST = 0.005


def _free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe_socket:
        probe_socket.bind(('127.0.0.1', 0))
        return probe_socket.getsockname()[1]


def _positions(number: int) -> np.ndarray:
    """Positions that say their frame: marker k at (number mm + k, k, −k) stream units."""
    return np.array([[number * 1e-3 + k, float(k), -float(k)] for k in range(6)])


def _mocap_status(messages: list[DiagnosticArray]) -> list[DiagnosticStatus]:
    return [s for m in messages for s in m.status if s.hardware_id == 'mocap']


@pytest.mark.parametrize('version, multicast', [((4, 1), False), ((3, 1), True)],
                         ids=['4.1-unicast', '3.1-multicast'])
def test_natnet_stream_into_the_mocap_node(log_dir: Path, version: tuple[int, int],
                                           multicast: bool) -> None:
    data_port = _free_udp_port()
    emulator = NatNetEmulator(version, multicast=multicast, data_port=data_port)
    parameters = {
        'source': 'natnet', 'rate': 100.0, 'natnet_server_address': '127.0.0.1',
        'natnet_command_port': emulator.command_port, 'natnet_multicast': multicast,
        'natnet_data_port': data_port, 'natnet_marker_ids': str(IDS),
        'natnet_version': 4.1 if version == (3, 1) else 3.0,
        'natnet_keepalive_period': 0.2}
    truth: dict[int, float] = {}
    occluded = {n: np.arange(6) == n % 6 for n in range(FRAMES) if n % 10 == 0}
    bad_sent = 0
    with emulator, GraphProbe() as probe, ManagedProcess(
            node_command('mocap', parameters), log_dir / 'mocap.log') as node:
        frames = probe.subscribe('/mocap/markers', MarkerFrame)
        diagnostics = probe.subscribe('/diagnostics', DiagnosticArray)

        def serve(duration: float) -> None:
            end = time.monotonic() + duration
            while time.monotonic() < end:
                emulator.serve_requests()
                probe.spin_for(0.01)

        # Unicast: wait for the node's NAT_CONNECT; multicast: for the server info it asked.
        probe.spin_until(lambda: node.poll() is not None or (
            (emulator.serve_requests() or emulator.requests > 0) and frames.matched > 0),
            60, 'the node connected and subscribed')
        assert node.poll() is None, node.output()
        serve(0.5)   # the server info is in; in multicast the group is joined by now
        for number in range(FRAMES):
            emulator.serve_requests()
            if number in LOST:
                continue
            sent = time.time()
            truth[number] = sent - LATENCY
            emulator.send_frame(number, IDS, _positions(number), occluded.get(
                number, np.zeros(6, dtype=bool)), truth[number], sent)
            if number % 50 == 25:
                emulator.send_datagram(BAD[bad_sent % len(BAD)])
                bad_sent += 1
            probe.spin_for(0.01)
        probe.spin_until(lambda: len(frames.messages) >= len(truth), 30, 'every frame')
        probe.spin_until(lambda: any(
            {v.key: v.value for v in s.values}.get('natnet_frames') == str(len(truth))
            for s in _mocap_status(diagnostics.messages)), 30, 'the final diagnostics')
        assert node.poll() is None, node.output()

    assert bad_sent == BAD_PACKETS and len(frames.messages) == len(truth)
    numbers = []
    for message in frames.messages:
        assert [m.id for m in message.markers] == [1, 2, 3, 4, 5, 6]
        x = np.array([m.position.x for m in message.markers])
        number = int(round(np.nanmax(x - np.arange(6)) * 1e3))
        numbers.append(number)
        expected = _positions(number)
        hidden = occluded.get(number, np.zeros(6, dtype=bool))
        assert [not m.visible for m in message.markers] == hidden.tolist()
        for marker, position, gone in zip(message.markers, expected, hidden, strict=True):
            got = [marker.position.x, marker.position.y, marker.position.z]
            if gone:
                assert np.all(np.isnan(got))
            else:
                np.testing.assert_allclose(got, position, atol=1e-6)   # float32 on the wire
        stamp = message.header.stamp.sec + message.header.stamp.nanosec * 1e-9
        assert -1e-6 <= stamp - truth[number] <= LATE_BY_AT_MOST, (number, stamp - truth[number])
    assert numbers == sorted(truth)
    final = {v.key: v.value for v in _mocap_status(diagnostics.messages)[-1].values}
    assert final['natnet_malformed_packets'] == str(BAD_PACKETS)
    assert final['natnet_lost_frames'] == str(len(LOST)) and final['natnet_gaps'] == '1'
    assert final['natnet_version_parsed'] == f'{version[0]}.{version[1]}'
    assert final['natnet_latency_corrected'] == 'True'
    levels = [s.level for s in _mocap_status(diagnostics.messages)]
    assert DiagnosticStatus.ERROR in levels and 'Traceback' not in node.output()
