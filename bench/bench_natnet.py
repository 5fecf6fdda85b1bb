"""How fast the NatNet source decodes frames, and what its stamps do (prints, does not assert).

Run:  source tools/env.sh && python bench/bench_natnet.py

1. Decoding: NAT_FRAMEOFDATA datagrams of the bench (6 labeled markers and a 6-marker set,
   NatNet 3.1 and 4.1) through NatNetAcquisition.receive: frames per second of CPU time.
2. Stamps over real UDP on the loopback: the emulator sends 2000 frames at 200 Hz whose
   mid-exposure is 20 ms before the transmit; the receiver stamps them from the tracker
   clock and the kernel's arrival times: how late the stamps are (the shortest transit of
   the clock window) against the 20 ms an uncorrected stamp would be.
"""

from __future__ import annotations

import time

import numpy as np

from bifr_bench.sources import natnet
from bifr_bench.sources.natnet_acquisition import NatNetAcquisition, NatNetSettings
from bifr_bench.sources.natnet_emulator import NatNetEmulator
from bifr_bench.sources.natnet_link import NatNetLink

IDS = [1, 2, 3, 4, 5, 6]


def decoding(version: tuple[int, int], count: int = 20000) -> float:
    positions = np.random.default_rng(0).normal(size=(6, 3))
    datagrams = [natnet.encode_frame(natnet.Frame(
        number=n, marker_sets={'bench': positions}, labeled_ids=np.array(IDS),
        labeled_positions=positions, labeled_params=np.zeros(6, dtype=int),
        mid_exposure=10_000 * n + 1, transmit=10_000 * n + 200), version) for n in range(count)]
    acquisition = NatNetAcquisition(NatNetSettings(version=version[0] + version[1] / 10,
                                                   clock_frequency=1e7))
    start = time.process_time()
    for n, datagram in enumerate(datagrams):
        acquisition.receive(datagram, n / 200)
    return count / (time.process_time() - start)


def stamps(frames: int = 2000, latency: float = 0.020) -> np.ndarray:
    with NatNetEmulator((4, 1)) as emulator:
        settings = NatNetSettings(command_port=emulator.command_port)
        link = NatNetLink(settings)
        acquisition = NatNetAcquisition(settings)
        link.request(time.monotonic())
        while emulator.requests == 0:
            emulator.serve_requests()
        truth, late = {}, []
        start = time.time()
        for number in range(frames):
            time.sleep(max(0.0, start + number / 200 - time.time()))
            sent = time.time()
            truth[number] = sent - latency
            emulator.send_frame(number, IDS, np.zeros((6, 3)), np.zeros(6, bool),
                                truth[number], sent)
            for data, arrival in link.receive():
                sample = acquisition.receive(data, arrival)
                if sample is not None:
                    late.append(sample.stamp - truth[sample.frame_number])
        link.close()
    return np.array(late)


def main() -> None:
    for version in ((3, 1), (4, 1)):
        print(f'NatNet {version[0]}.{version[1]}: {decoding(version):,.0f} frames/s decoded '
              f'(CPU time, 6 labeled markers + a 6-marker set)')
    late = stamps()
    print(f'stamps over loopback UDP, {len(late)} frames at 200 Hz, 20 ms exposure-to-'
          f'transmit: late by median {np.median(late) * 1e6:.1f} µs, 99th percentile '
          f'{np.percentile(late, 99) * 1e6:.1f} µs, max {late.max() * 1e6:.1f} µs, min '
          f'{late.min() * 1e6:.1f} µs (uncorrected: 20000 µs)')


if __name__ == '__main__':
    main()
