"""The offline path: a recorded bag through the estimator and model cores, without DDS.

The messages of the sensor topics are fed in the order they were recorded through the same
conversion the estimator node uses (:class:`bifr_bench.ros.estimator_io.EstimatorIO`), and
every cycle through the same ``predict_cycle`` call as the model node, so the per-cycle
numbers equal those the live nodes published on the same samples.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from bifr_model.config import BenchModelConfig
from bifr_model.errors import BifrModelError

from bifr_bench.bag.bulk import read_raw
from bifr_bench.bag.errors import BagError
from bifr_bench.bag.reader import read_messages
from bifr_bench.bag.records import decoded_messages
from bifr_bench.estimation import Estimator
from bifr_bench.message_batches import CdrError
from bifr_bench.ros.estimator_io import (
    FEED_ORDER,
    INPUT_TOPICS,
    EstimatorIO,
    config_uncertainty,
    estimator_settings,
)
from bifr_bench.ros.model_io import prediction_message
from bifr_bench.ros.time import to_nanoseconds
from bifr_bench.small_batches import decode
from bifr_bench.topics import (
    ESTIMATOR_CYCLES,
    ESTIMATOR_MEAN_THRUST,
    LOAD_CELL_ZERO,
    MODEL_PREDICTION,
    absolute,
)
from bifr_msgs.msg import CycleKinematics, CyclePrediction, MeanThrust


@dataclass
class OfflineRun:
    """What the cores computed from a bag, as the messages the nodes would have published."""

    cycles: list[CycleKinematics] = field(default_factory=list)
    mean_thrust: list[MeanThrust] = field(default_factory=list)
    predictions: list[CyclePrediction] = field(default_factory=list)
    rejected_predictions: int = 0


# s of stamp time between two polls of a replay. The numbers do not depend on it (tested on
# the sample bags against the node's 0.02 s); each poll costs a diagnostics snapshot and a
# batch per stream, most of an oscillatory replay's time at 0.02 s (66x real time; 0.1 s:
# 108x, CPU time, bench/bench_offline.py).
REPLAY_POLL_PERIOD = 0.1


def replay_bag(bag: Path | str, config: BenchModelConfig, setup: str,
               namespace: str = '', max_harmonic: int = 10,
               poll_period: float = REPLAY_POLL_PERIOD,
               config_file: Path | str | None = None, bulk: bool = True,
               **method: Any) -> OfflineRun:
    """Run the estimator and the model on the sensor topics of a bag.

    Args:
        bag: the recording.
        config: the robot and bench (and the model's coefficients).
        setup: ``'fixed'`` or ``'oscillatory'``, the test recorded.
        namespace: the namespace the sensor topics were recorded under ('' for '/').
        max_harmonic: as the model node's parameter.
        poll_period: s of stamp time between polls (changes no number: the node polls every
            0.02 s of its clock; fewer polls cost less).
        config_file: the configuration file ``config`` was read from, for its
            uncertainty section, as the node reads it (None: the robot's installed file).
        bulk: decode each topic in bulk from the bag's raw records (``message_batches``)
            and feed the samples in the recorded order; False: deserialize and feed one
            message object at a time (the reference the bulk path equals bit for bit).
        method: further estimator settings, as the node's parameters.
    """
    from bifr_bench.config import bench_config_path

    path = config_file if config_file is not None else bench_config_path(config.robot.model)
    method = {**config_uncertainty(path, config), **method}
    prefix = '/' + namespace.strip('/') + '/' if namespace.strip('/') else '/'
    io = EstimatorIO(Estimator(estimator_settings(config, setup, **method)))
    run = OfflineRun()
    if bulk:
        _replay_bulk(bag, prefix, io, run, config, max_harmonic, poll_period)
        return run
    last_poll: float | None = None
    for topic, message in _sensor_messages(bag, [prefix + t for t in INPUT_TOPICS]):
        io.feed(topic[len(prefix):], message)
        now = (to_nanoseconds(message.header.stamp) - (io.origin_ns or 0)) * 1e-9
        if last_poll is None:
            last_poll = now
        if now - last_poll >= poll_period:
            _collect(io, io.estimator.poll(), run, config, max_harmonic)
            last_poll = now
    if io.origin_ns is not None:
        _collect(io, io.estimator.finish(), run, config, max_harmonic)
    return run


def _replay_bulk(bag: Path | str, prefix: str, io: EstimatorIO, run: OfflineRun,
                 config: BenchModelConfig, max_harmonic: int, poll_period: float) -> None:
    """replay_bag's loop on bulk-decoded topics: the same samples, times and polls, each
    topic's samples between two polls fed as one batch (as the node feeds what it took)."""
    raw = read_raw(bag, [prefix + t for t in INPUT_TOPICS])
    if not raw.order_topic.size:
        return
    feeders, times = {}, {}
    for topic in raw.topics:
        try:
            batch = decode(raw.types[topic], raw.data[topic])
        except CdrError as error:
            raise BagError(f'{bag} is damaged: {topic}: {error}') from error
        topic_stamps, feeders[topic] = io.batch_feeder(topic[len(prefix):], batch)
        times[topic] = topic_stamps
    first = times[raw.topics[int(raw.order_topic[0])]][int(raw.order_row[0])]
    io.times(np.array([first]))   # the first record sets the origin, as in feed
    for topic in raw.topics:
        times[topic] = io.time_array(times[topic])
    kinds = raw.order_topic
    offsets = np.cumsum([0, *(times[t].size for t in raw.topics)])
    now = np.concatenate([times[t] for t in raw.topics])[offsets[kinds] + raw.order_row]
    # Rows of each topic among the first p records: counts[topic][p].
    counts = {t: [0, *np.cumsum(kinds == k).tolist()] for k, t in enumerate(raw.topics)}
    order = [prefix + t for t in FEED_ORDER if prefix + t in raw.topics]
    zeros = kinds == (raw.topics.index(prefix + LOAD_CELL_ZERO)
                      if prefix + LOAD_CELL_ZERO in raw.topics else -1)

    def feed(start: int, stop: int) -> None:
        """Records [start, stop): each topic's as one batch, in FEED_ORDER — a zero, the
        last of its records, after the others as in the recorded order."""
        for topic in order:
            a, b = counts[topic][start], counts[topic][stop]
            if b > a:
                feeders[topic](a, b, times[topic][a:b])

    start = 0
    poll = io.estimator.poll
    for position, polled in _breaks(now, zeros, poll_period):
        feed(start, position + 1)
        if polled:
            _collect(io, poll(), run, config, max_harmonic)
        start = position + 1
    feed(start, kinds.size)
    _collect(io, io.estimator.finish(), run, config, max_harmonic)


def _breaks(now: np.ndarray, zeros: np.ndarray, poll_period: float
            ) -> list[tuple[int, bool]]:
    """The records after which the node would poll (``poll_period`` s of stamps since the
    last poll, the first record starting the count), and the zeros: (position, polled)."""
    breaks: list[tuple[int, bool]] = []
    last_poll: float | None = None
    for position, (time, is_zero) in enumerate(zip(now.tolist(), zeros.tolist(),
                                                   strict=True)):
        if last_poll is None:
            last_poll = time
        polled = time - last_poll >= poll_period
        if polled:
            last_poll = time
        if polled or is_zero:
            breaks.append((position, polled))
    return breaks


def _sensor_messages(bag: Path | str, topics: list[str]) -> Iterator[tuple[str, Any]]:
    """The bag's messages on ``topics`` in timestamp order, deserialized by rosbags.

    rosbags' generated deserializers take half the time of rclpy's, and their messages have
    the same field names, which is all EstimatorIO.feed reads.
    """
    for item in decoded_messages(bag, topics, skip_missing=True):
        yield item.topic, item.message


def _collect(io: EstimatorIO, output: Any, run: OfflineRun, config: BenchModelConfig,
             max_harmonic: int) -> None:
    for cycle in output.cycles:
        message = io.cycle_message(cycle)
        run.cycles.append(message)
        try:
            run.predictions.append(prediction_message(config, message, max_harmonic))
        except BifrModelError:
            run.rejected_predictions += 1
    run.mean_thrust.extend(io.mean_thrust_message(m) for m in output.mean_thrust)


def recorded_outputs(bag: Path | str, namespace: str = '') -> OfflineRun:
    """The estimator's and the model's outputs as recorded live in a bag."""
    run = OfflineRun()
    lists: dict[str, list[Any]] = {absolute(ESTIMATOR_CYCLES, namespace): run.cycles,
                                   absolute(ESTIMATOR_MEAN_THRUST, namespace): run.mean_thrust,
                                   absolute(MODEL_PREDICTION, namespace): run.predictions}
    for item in read_messages(bag, list(lists), skip_missing=True):
        lists[item.topic].append(item.message)
    return run


def by_start(messages: Iterable[Any]) -> dict[int, Any]:
    """Messages keyed by their stamp in ns (a cycle's start)."""
    return {to_nanoseconds(m.header.stamp): m for m in messages}
