"""The motion capture live over NatNet feeds the estimator as the simulated tracker does.

The virtual bench runs; a bridge in this test turns its ground truth into the tracker's
frames (the mocap sensor model, as ``source:=sim`` would) and streams them from the NatNet
emulator over loopback UDP, each with its capture time as the mid-exposure and sent when the
truth arrives (10–20 ms later); the mocap node reads them with ``source:=natnet``. The
estimator's results must be those the oscillatory test gives with the simulated tracker
(test_estimator_graph's bounds): T̄ on the truth within 1 %, Δv within 5 % of its amplitude,
and γ from the markers agreeing with the encoder within the sensors' noise.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest
from bifr_model.config import load_config
from live_source import MODEL, check_estimates_against_truth, diagnostic, run_bench_with_source

from bifr_bench.config import bench_config_path, node_section
from bifr_bench.parameters import from_parameters, parameters_of
from bifr_bench.ros.time import to_seconds
from bifr_bench.sensors.mocap import MocapModel, MocapSettings
from bifr_bench.sensors.sampling import TruthSampler
from bifr_bench.sources.natnet_emulator import NatNetEmulator
from bifr_msgs.msg import BenchState

pytestmark = pytest.mark.slow

IDS = [101, 102, 103, 104, 105, 106]


def _tracker() -> MocapModel:
    """The tracker model with the configuration's marker placement (as the mocap node)."""
    path = bench_config_path(MODEL)
    defaults = {p.name: p.default for p in parameters_of(MocapSettings)}
    settings = from_parameters(MocapSettings, defaults | node_section(path, 'sensors', 'mocap'))
    return MocapModel(settings, load_config(path).bench.rod_length, seed=5)


def test_natnet_markers_feed_the_estimator(log_dir: Path) -> None:
    tracker = _tracker()
    sampler = TruthSampler(tracker.settings.rate)
    emulator = NatNetEmulator((4, 1))
    sent = [0]

    def bridge(state: BenchState) -> None:
        emulator.serve_requests()
        t0 = to_seconds(state.header.stamp)
        times = t0 + np.arange(len(state.pendulum_angle)) * state.sample_period
        stamps, values = sampler.sample(times, np.column_stack(
            [state.pendulum_angle, state.flapping_angle]))
        positions, visible = tracker.frames(stamps, values[:, 0], values[:, 1])
        for stamp, frame, seen in zip(stamps, positions, visible, strict=True):
            emulator.send_frame(sent[0], IDS, np.nan_to_num(frame), ~seen, float(stamp),
                                time.time())
            sent[0] += 1

    with emulator:
        run = run_bench_with_source(
            log_dir, 'mocap', {'source': 'natnet', 'natnet_command_port': emulator.command_port,
                               'natnet_marker_ids': str(IDS), 'natnet_keepalive_period': 0.2},
            bridge, lambda _: emulator.requests > 0, 'the mocap node connected')

    # (With the frames' mid-exposure set to their sending instead, 10–20 ms late, the
    # estimator found no 12 steady cycles within 120 s: checked once by hand.)
    check_estimates_against_truth(run)
    assert diagnostic(run.diagnostics.messages, 'mocap', 'natnet_malformed_packets') == '0'
    assert diagnostic(run.diagnostics.messages, 'mocap', 'natnet_latency_corrected') == 'True'
