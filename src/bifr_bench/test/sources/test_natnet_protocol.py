"""NatNet decoding against frames built byte by byte from the documented layout (the SDK's
NatNetTypes.h and PythonClient), and the acquisition core's stamps, mapping and counts."""

import struct

import numpy as np
import pytest

from bifr_bench.sources import natnet
from bifr_bench.sources.natnet_acquisition import CaptureClock, NatNetAcquisition, NatNetSettings


def _section(count: int, body: bytes, sized: bool) -> bytes:
    return struct.pack('<i', count) + (struct.pack('<i', len(body)) if sized else b'') + body


def _hand_built_frame(major: int, minor: int) -> bytes:
    """Every section filled, in the SDK's order, with struct alone (not bifr's encoder)."""
    sized = (major, minor) >= (4, 1)
    rigid_body = struct.pack('<i3f4ffh', 7, 1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 1.0, 0.001, 1)
    body = struct.pack('<i', 4242)
    body += _section(1, b'robot\0' + struct.pack('<i', 2) + struct.pack('<6f', *range(6)), sized)
    body += _section(1, struct.pack('<3f', 9.0, 9.0, 9.0), sized)           # other markers
    body += _section(1, rigid_body, sized)
    body += _section(1, struct.pack('<ii', 3, 2) + rigid_body + rigid_body, sized)  # skeleton
    if sized:
        asset = struct.pack('<ii', 11, 0) + struct.pack('<i', 0)   # id, no bodies, no markers
        body += _section(1, asset, sized)
    labeled = b''.join(struct.pack('<i3ffhf', marker_id, x, 0.5, -0.25, 0.01, params, 2e-4)
                       for marker_id, x, params in ((1, 0.1, 0), (2, 0.2, natnet.OCCLUDED),
                                                    ((1 << 16) | 3, 0.3, 0)))
    body += _section(3, labeled, sized)
    plate = struct.pack('<ii', 1, 2) + struct.pack('<i2f', 2, 1.0, 2.0) + struct.pack('<i', 0)
    body += _section(1, plate, sized)
    device = struct.pack('<ii', 5, 1) + struct.pack('<i3f', 3, 1.0, 2.0, 3.0)
    body += _section(1, device, sized)
    body += struct.pack('<IIdQQQ', 1, 2, 12.5, 1000, 1100, 1500)
    if major >= 4:
        body += struct.pack('<II', 0, 0)
    body += struct.pack('<h', 0)
    return struct.pack('<HH', natnet.NAT_FRAMEOFDATA, len(body)) + body


@pytest.mark.parametrize('version', [(3, 0), (3, 1), (4, 0), (4, 1)])
def test_a_hand_built_frame_of_every_section_decodes(version: tuple[int, int]) -> None:
    message, payload = natnet.split_packet(_hand_built_frame(*version))
    assert message == natnet.NAT_FRAMEOFDATA
    frame = natnet.parse_frame(payload, version)
    assert frame.number == 4242
    np.testing.assert_array_equal(frame.marker_sets['robot'], [[0, 1, 2], [3, 4, 5]])
    assert frame.labeled_ids.tolist() == [1, 2, (1 << 16) | 3]
    np.testing.assert_allclose(frame.labeled_positions[:, 0], [0.1, 0.2, 0.3], rtol=1e-6)
    assert frame.labeled_params.tolist() == [0, natnet.OCCLUDED, 0]
    assert (frame.timestamp, frame.mid_exposure, frame.transmit) == (12.5, 1000, 1500)


@pytest.mark.parametrize('version', [(3, 0), (4, 0), (4, 1)])
def test_every_truncation_and_garbage_is_a_natnet_error(version: tuple[int, int]) -> None:
    datagram = _hand_built_frame(*version)
    for cut in range(len(datagram)):
        with pytest.raises(natnet.NatNetError, match='truncated'):
            natnet.split_packet(datagram[:cut])
    _, payload = natnet.split_packet(datagram)
    for cut in range(len(payload)):
        # the header rewritten to match: the layout itself must notice the missing bytes
        with pytest.raises(natnet.NatNetError):
            natnet.parse_frame(payload[:cut], version)
    rng = np.random.default_rng(1)
    for _ in range(200):
        garbage = rng.integers(0, 256, int(rng.integers(0, 300)), dtype=np.uint8).tobytes()
        try:
            natnet.parse_frame(garbage, version)
        except natnet.NatNetError:
            pass


def test_server_info_round_trip() -> None:
    datagram = natnet.encode_server_info((4, 1, 0, 0), 10_000_000, 1511, True, '239.255.42.99')
    message, payload = natnet.split_packet(datagram)
    info = natnet.parse_server_info(payload)
    assert message == natnet.NAT_SERVERINFO and len(payload) == 256 + 8 + 8 + 2 + 1 + 4
    assert info.natnet_version == (4, 1, 0, 0) and info.clock_frequency == 10_000_000
    assert info.multicast and info.multicast_group == '239.255.42.99'


def test_capture_clock_takes_the_window_minimum_and_forgets_old_offsets() -> None:
    clock = CaptureClock(window=1.0)
    assert clock.offset(0.0, 10.003) == pytest.approx(10.003)
    assert clock.offset(0.1, 10.101) == pytest.approx(10.001)
    assert clock.offset(0.2, 10.205) == pytest.approx(10.001)
    # 1 s later the 10.001 has left the window.
    assert clock.offset(1.2, 11.204) == pytest.approx(10.004)


def test_acquisition_maps_ids_stamps_at_exposure_and_counts_faults() -> None:
    ids = [101, 102, 103, 104, 105, 106]
    acquisition = NatNetAcquisition(NatNetSettings(marker_ids=ids, length_unit=1e-3))
    frequency, origin = 1e7, 5000.0
    acquisition.receive(natnet.encode_server_info((3, 1, 0, 0), int(frequency), 1511, False,
                                                  '239.255.42.99'), 0.0)
    assert acquisition.version == (3, 1)
    truth = []
    for number in (1, 2, 5):                      # frames 3 and 4 lost
        capture = 100.0 + number / 200
        positions = np.arange(18, dtype=float).reshape(6, 3) + number
        frame = natnet.Frame(number=number, labeled_ids=np.array(ids[::-1]),
                             labeled_positions=positions[::-1],
                             labeled_params=np.array([0, 0, 0, 0, natnet.OCCLUDED, 0]),
                             mid_exposure=int((capture + origin) * frequency),
                             transmit=int((capture + 0.004 + origin) * frequency))
        transit = 0.0002 if number == 1 else 0.001
        sample = acquisition.receive(natnet.encode_frame(frame, (3, 1)), capture + 0.004 + transit)
        truth.append((sample, capture, positions))
    for sample, capture, positions in truth:
        # stamps late by the shortest transit so far (0.2 ms), not by the latency (4 ms)
        assert sample.stamp == pytest.approx(capture + 0.0002, abs=1e-6)
        assert sample.visible.tolist() == [True, False, True, True, True, True]
        np.testing.assert_allclose(sample.positions[0], positions[0] * 1e-3, rtol=1e-6)
        assert np.all(np.isnan(sample.positions[1]))
    assert (acquisition.frames, acquisition.dropped_frames, acquisition.gaps) == (3, 2, 1)
    assert acquisition.receive(b'\x07\x00\xff\x00garbage', 1.0) is None
    assert acquisition.receive(b'\x07', 1.0) is None
    assert acquisition.malformed == 2 and 'truncated' in acquisition.last_error


def test_settings_are_refused_in_one_line() -> None:
    for bad, word in (({'server_address': '10.0.0'}, 'server_address'),
                      ({'multicast_group': '127.0.0.1'}, 'multicast_group'),
                      ({'marker_ids': [1, 1, 2, 3, 4, 5]}, 'marker_ids'),
                      ({'marker_ids': [1, 2, 3]}, 'marker_ids'),
                      ({'version': 2.9}, 'version')):
        with pytest.raises(ValueError, match=word) as caught:
            NatNetSettings(**bad)
        assert '\n' not in str(caught.value)
