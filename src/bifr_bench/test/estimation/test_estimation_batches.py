"""The estimator's batch methods give the numbers of feeding their samples one by one.

Real streams of the sample bags, with bad samples injected (NaN values and stamps,
duplicated and out-of-order stamps, invisible and non-finite markers, malformed frames, a
stroboscope reading out of range, holes longer than each stream's max_gap), are fed twice in
one sequence: sample by sample (``add_*``), and with every run of one stream's consecutive
samples cut at random into batches (``add_*_batch``). Every output of every poll — Δv,
cycles, means, the whole diagnostics snapshot with its counters — and every accepted flag
must be the same, bit for bit.
"""

from __future__ import annotations

import functools
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from bifr_bench.bag.bulk import read_raw
from bifr_bench.config import bench_config_path, load_model_config
from bifr_bench.estimation import Estimator, EstimatorSettings
from bifr_bench.estimation.offline import _merge
from bifr_bench.ros.estimator_io import (
    INPUT_TOPICS,
    EstimatorIO,
    config_uncertainty,
    estimator_settings,
    joint_angles,
    marker_frames,
)
from bifr_bench.small_batches import decode

BAGS = Path(__file__).resolve().parents[4] / 'bags'
KINDS = ('encoder', 'load_cell', 'markers', 'stroboscope', 'zeros')
BAD_IDS = np.array([1, 1, 3, 4, 5, 6])   # a repeated id: a malformed frame


@functools.cache
def bag_streams(name: str, duration: float, tare_duration: float | None = None
                ) -> tuple[EstimatorSettings, dict[str, Any]]:
    """The settings replay_bag uses (a tare window of ``tare_duration`` s if given) and the
    first ``duration`` s of a sample bag's streams as arrays, on the core's clock (as the
    offline replay converts them)."""
    setup, model = name.split('_')
    path = bench_config_path(model)
    config = load_model_config(path)
    method = config_uncertainty(path, config)
    if tare_duration is not None:
        method['tare_duration'] = tare_duration
    settings = estimator_settings(config, setup, **method)
    raw = read_raw(BAGS / name, ['/' + topic for topic in INPUT_TOPICS])
    io = EstimatorIO(Estimator(settings))
    batches = {topic[1:]: decode(raw.types[topic], raw.data[topic]) for topic in raw.topics}
    first = raw.topics[int(raw.order_topic[0])][1:]
    io.time_array(batches[first].header.stamp_ns[int(raw.order_row[0]):][:1])
    streams: dict[str, Any] = {}
    for topic, batch in batches.items():
        t = io.time_array(batch.header.stamp_ns)
        keep = t < t[0] + duration if topic != 'load_cell/zero' else t < math.inf
        if topic == 'pendulum/joint_states':
            streams['encoder'] = [t[keep], joint_angles(batch, io.joint_name)[keep]]
        elif topic == 'load_cell/wrench':
            streams['load_cell'] = [t[keep], batch.force[:, 0][keep]]
        elif topic == 'mocap/markers':
            positions, visible, _ = marker_frames(batch)
            streams['markers'] = [t[keep], positions[keep], visible[keep]]
        elif topic == 'stroboscope/frequency':
            streams['stroboscope'] = [t[keep], batch.frequency[keep]]
        else:
            streams['zeros'] = [t[keep], batch.residual[keep],
                                batch.zero_standard_uncertainty[keep]]
    return settings, streams


def corrupted(settings: EstimatorSettings, clean: dict[str, Any], rng: np.random.Generator
              ) -> tuple[dict[str, Any], np.ndarray]:
    """The streams with bad samples injected; and which marker frames are malformed."""
    streams = {kind: [np.array(a, copy=True) for a in arrays] for kind, arrays in clean.items()}
    holes = {'encoder': 4 * settings.encoder_max_gap, 'load_cell': 4 * settings.load_cell_max_gap,
             'markers': 4 * settings.marker_max_gap}
    for kind, hole in holes.items():
        if kind not in streams:
            continue
        arrays = streams[kind]
        t = arrays[0]
        n = t.size
        # A hole longer than max_gap: the stream stops and restarts.
        start = t[0] + rng.uniform(0.3, 0.7) * (t[-1] - t[0])
        keep = (t < start) | (t >= start + hole)
        arrays[:] = [a[keep] for a in arrays]
        t = arrays[0]
        n = t.size
        picks = rng.choice(np.arange(5, n), size=(6, max(1, n // 300)), replace=False)
        t[picks[0]] = np.nan                       # a NaN stamp
        t[picks[1]] = t[picks[1] - 1]              # a duplicated stamp
        t[picks[2]] = t[picks[2] - 3]              # an out-of-order stamp
        if kind == 'markers':
            arrays[2][picks[3], rng.integers(0, 6, picks[3].size)] = False   # occluded
            arrays[1][picks[4], rng.integers(0, 6, picks[4].size)] = np.nan  # non-finite
        else:
            arrays[1][picks[3]] = np.nan           # a NaN value
    main = streams['encoder' if 'encoder' in streams else 'load_cell']
    t = main[0]
    # The fast stream stalls for longer than the staleness timeout while the markers go on
    # (cycles close without it, frames waiting for it are forgotten) ...
    start = t[0] + rng.uniform(0.15, 0.25) * (t[-1] - t[0])
    keep = (t < start) | (t >= start + settings.staleness_timeout + 0.2)
    main[:] = [a[keep] for a in main]
    # ... and its clock goes back for a burst of samples (out of order, one after another).
    t = main[0]
    burst = int(rng.integers(t.size // 2, t.size - 40))
    t[burst:burst + 30] -= 1.0
    malformed = np.zeros(streams['markers'][0].size, dtype=bool) if 'markers' in streams \
        else np.zeros(0, dtype=bool)
    malformed[rng.choice(malformed.size, size=3, replace=False)] = True
    if 'stroboscope' in streams and streams['stroboscope'][0].size > 3:
        streams['stroboscope'][1][1] = -1.0        # out of range
        streams['stroboscope'][1][2] = np.nan
    return streams, malformed


def feed_sequence(streams: dict[str, Any], rng: np.random.Generator
                  ) -> list[list[tuple[int, int]]]:
    """The samples as segments between polls, each a list of (stream index, row): the
    merged order, or each stream's samples grouped in a random order of the streams."""
    kind, row, _ = _merge([streams[k][0] if k in streams else None for k in KINDS])
    segments, start = [], 0
    while start < kind.size:
        # Mostly short (a live poll's worth), now and then longer than the staleness
        # timeout (a stream's samples then overtake another's by that much).
        stop = min(kind.size, start + int(rng.integers(1, 400) if rng.random() < 0.9
                                          else rng.integers(2000, 4000)))
        items = list(zip(kind[start:stop].tolist(), row[start:stop].tolist(), strict=True))
        if rng.random() < 0.5:
            order = rng.permutation(len(KINDS)).tolist()
            items.sort(key=lambda item: order.index(item[0]))   # (stable: rows stay in order)
        segments.append(items)
        start = stop
    return segments


def one_by_one(estimator: Estimator, streams: dict[str, Any], malformed: np.ndarray,
               kind: int, row: int) -> bool:
    arrays = streams[KINDS[kind]]
    values = [a[row] for a in arrays]
    if kind == 0:
        return estimator.add_encoder(*values)
    if kind == 1:
        return estimator.add_load_cell(*values)
    if kind == 2:
        return estimator.add_markers(values[0], BAD_IDS if malformed[row] else None, values[1],
                                     values[2])
    if kind == 3:
        return estimator.add_stroboscope(*values)
    return estimator.add_load_cell_zero(*values)


def in_batches(estimator: Estimator, streams: dict[str, Any], malformed: np.ndarray,
               kind: int, rows: slice) -> list[bool]:
    arrays = [a[rows] for a in streams[KINDS[kind]]]
    if kind == 0:
        return estimator.add_encoder_batch(*arrays).tolist()
    if kind == 1:
        return estimator.add_load_cell_batch(*arrays).tolist()
    if kind == 2:
        return estimator.add_markers_batch(*arrays, malformed=malformed[rows]).tolist()
    if kind == 3:
        return estimator.add_stroboscope_batch(*arrays).tolist()
    return [estimator.add_load_cell_zero(*values) for values in zip(*arrays, strict=True)]


def exact(value: Any) -> Any:
    """A value as nested tuples in which equal means bit for bit (floats by their hex, the
    sign of a zero and the order of a dict's keys included)."""
    if hasattr(value, '__dataclass_fields__'):
        return (type(value).__name__,) + tuple((name, exact(getattr(value, name)))
                                               for name in value.__dataclass_fields__)
    if isinstance(value, np.ndarray):
        return (str(value.dtype), value.shape, tuple(exact(v) for v in value.ravel().tolist()))
    if isinstance(value, float):
        return value.hex() if math.isfinite(value) else repr(value)
    if isinstance(value, dict):
        return ('dict',) + tuple((key, exact(item)) for key, item in value.items())
    if isinstance(value, (list, tuple)):
        return (type(value).__name__,) + tuple(exact(item) for item in value)
    return (type(value).__name__, repr(value))


def run(settings: EstimatorSettings, streams: dict[str, Any], malformed: np.ndarray,
        segments: list[list[tuple[int, int]]], rng: np.random.Generator | None
        ) -> tuple[list[Any], list[bool]]:
    """Feed the segments one by one (rng None) or in random batches; poll after each."""
    estimator = Estimator(settings)
    outputs, accepted = [], []
    for segment in segments:
        if rng is None:
            accepted.extend(one_by_one(estimator, streams, malformed, kind, row)
                            for kind, row in segment)
        else:
            start = 0
            while start < len(segment):
                kind = segment[start][0]
                stop = start
                while stop < len(segment) and segment[stop][0] == kind:
                    stop += 1
                # The run's rows are consecutive (each stream keeps its order): cut it.
                first = segment[start][1]
                cuts = np.sort(rng.choice(np.arange(1, stop - start + 1),
                                          size=min(stop - start, int(rng.integers(1, 4))),
                                          replace=False)).tolist()
                if cuts[-1] != stop - start:
                    cuts.append(stop - start)
                previous = 0
                for cut in cuts:
                    accepted.extend(in_batches(estimator, streams, malformed, kind,
                                               slice(first + previous, first + cut)))
                    previous = cut
                start = stop
        stamps = [streams[KINDS[kind]][0][row] for kind, row in segment]
        finite = [t for t in stamps if math.isfinite(t)]
        outputs.append(exact(estimator.poll(max(finite) if finite else None)))
    outputs.append(exact(estimator.finish()))
    return outputs, accepted


@pytest.mark.parametrize(('bag', 'duration', 'seed', 'tare_duration'), [
    ('oscillatory_A', 5.0, 1, None), ('oscillatory_B', 5.0, 2, None),
    # A tare window that a batch completes while the cycles close.
    ('fixed_A', 12.0, 3, 9.5)])
def test_batches_give_the_numbers_of_one_by_one(bag: str, duration: float, seed: int,
                                                tare_duration: float | None) -> None:
    settings, clean = bag_streams(bag, duration, tare_duration)
    rng = np.random.default_rng(seed)
    streams, malformed = corrupted(settings, clean, rng)
    segments = feed_sequence(streams, rng)
    reference, reference_accepted = run(settings, streams, malformed, segments, None)
    final = reference[-1]
    # The run must have something to compare: cycles closed, drops of every kind counted.
    assert 'Cycle' in repr(final) or any('Cycle' in repr(o) for o in reference)
    text = repr(reference)
    for reason in ('nan', 'duplicate_stamp', 'out_of_order', 'occluded', 'malformed'):
        assert f"'{reason}'" in text, reason
    assert not all(reference_accepted) and any(reference_accepted)
    for trial in range(2):
        outputs, accepted = run(settings, streams, malformed, segments,
                                np.random.default_rng(100 * seed + trial))
        assert accepted == reference_accepted
        assert len(outputs) == len(reference)
        for i, (ours, theirs) in enumerate(zip(outputs, reference, strict=True)):
            assert ours == theirs, f'poll {i} of {len(reference)} differs'


@pytest.mark.parametrize('seed', range(4))
def test_a_cross_check_of_an_encoder_batch_is_that_of_its_samples(seed: int) -> None:
    """Marker γ waiting for the encoder, which comes in batches that lag the other streams
    by more or less than the staleness timeout: the frames compared and those forgotten are
    those of the samples fed one by one (CrossChecks.encoder_advanced)."""
    from bifr_bench.estimation.cross_checks import CrossChecks
    from bifr_bench.estimation.signals import SampleBuffer

    settings, _ = bag_streams('oscillatory_A', 5.0)
    rng = np.random.default_rng(seed)
    timeout = settings.staleness_timeout
    frames = np.sort(rng.uniform(0.0, 10 * timeout, 300))
    encoder = np.sort(rng.uniform(0.0, 10 * timeout, 2000))
    encoder = encoder[(encoder < 3 * timeout) | (encoder > 4.5 * timeout)]
    angle = rng.normal(size=encoder.size)
    # The other streams' newest stamp before each encoder batch: up to twice the timeout
    # ahead of the encoder.
    ahead = rng.uniform(0.0, 2 * timeout, encoder.size)
    chunks = np.unique(np.concatenate(([0, encoder.size],
                                       rng.integers(0, encoder.size, 6)))).tolist()
    results = []
    for batched in (False, True):
        checks, buffer = CrossChecks(settings), SampleBuffer()
        fed_frames = 0
        for start, stop in zip(chunks[:-1], chunks[1:], strict=True):
            # Between two chunks of encoder samples, the frames up to the other streams'
            # newest stamp arrive; within a chunk, only the encoder moves.
            data_time = float(encoder[start] + ahead[start])
            arrived = int(np.searchsorted(frames, data_time, side='right'))
            if arrived > fed_frames:
                checks.add_marker_angles(buffer, frames[fed_frames:arrived],
                                         np.zeros(arrived - fed_frames), data_time)
                fed_frames = arrived
            cuts = (sorted({start, stop, *rng.integers(start, stop, 1).tolist()}) if batched
                    else list(range(start, stop + 1)))
            for first, last in zip(cuts[:-1], cuts[1:], strict=True):
                buffer.extend(encoder[first:last], angle[first:last])
                checks.encoder_advanced(buffer, encoder[first:last],
                                        np.maximum(data_time, encoder[first:last]))
        results.append((exact(list(checks._disagreements)), checks.waiting))
    assert results[0] == results[1]
    assert 0 < len(results[0][0]) < 300   # some compared, some forgotten
