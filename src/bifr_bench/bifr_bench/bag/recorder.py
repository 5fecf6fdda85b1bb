"""The recorder: subscribes to topics as they appear on the graph and writes raw CDR to a bag.

Like ``ros2 bag record``: the graph is polled for new topics, each topic is subscribed with
the QoS that matches its publishers, messages are stored without deserialization, stamped
with their receive time, and the publishers' offered QoS profiles go into the bag's metadata.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Protocol

from rclpy.node import Node
from rclpy.qos import QoSProfile
from rclpy.topic_or_service_is_hidden import topic_or_service_is_hidden

from bifr_bench.bag.errors import BagError, UnknownTypeError
from bifr_bench.bag.qos import subscription_qos, to_bag_qos
from bifr_bench.ros.intake import PolledIntake
from bifr_bench.ros.messages import MessageTypeError, get_message_class
from bifr_bench.ros.qos import SENSOR_DEPTH

# s between two takes of what the subscriptions received: at 1 kHz, 50 messages of a queue
# as deep as the sensors' history (SENSOR_DEPTH, 5 s at 1 kHz): a recorder starved for that
# long loses nothing.
TAKE_PERIOD = 0.05


class RawSink(Protocol):
    """Where a Recorder puts raw messages: a bag (BagWriter), or a live view (FoxgloveSink)."""

    def add_topic(self, topic: str, type_name: str, offered: Sequence[Any]) -> Any:
        """Declare a topic; return the handle ``write`` takes. Raises UnknownTypeError,
        BagError."""

    def write(self, connection: Any, timestamp: int, data: bytes | memoryview) -> None:
        """Take one serialized message received at ``timestamp`` (ns since the epoch)."""

    def flush(self) -> None:
        """Put what was taken so far in safety."""


@dataclass(frozen=True)
class TopicSelection:
    """Which topics a recording takes.

    Attributes:
        topics: absolute topic names to record; empty with ``all_topics``.
        all_topics: record every topic that appears (hidden ones only on request).
        include_hidden: with ``all_topics``, also record hidden topics (``/_name``).
    """

    topics: tuple[str, ...] = ()
    all_topics: bool = False
    include_hidden: bool = False

    def wants(self, topic: str) -> bool:
        """Whether ``topic`` is to be recorded."""
        if self.all_topics:
            return self.include_hidden or not topic_or_service_is_hidden(topic)
        return topic in self.topics


class Recorder:
    """Records the selected topics of the graph a node sees into a ``BagWriter`` (or any
    ``RawSink``: the live view reuses the recorder's discovery and raw subscriptions).

    The messages are taken on a timer, every ``take_period``, from raw subscriptions that
    wake no executor (``PolledIntake``): an executor wake-up per message was most of the
    recorder's CPU. Each queue is as deep as the sensors' history (``SENSOR_DEPTH``).

    Args:
        node: the node to subscribe with; the caller spins it.
        writer: the open bag, or another sink.
        selection: the topics.
        discovery_period: s between two looks at the graph for new topics.
        flush_period: s between two flushes to disk (what a kill can lose at most).
        take_period: s between two takes of what arrived.
    """

    def __init__(self, node: Node, writer: RawSink, selection: TopicSelection,
                 discovery_period: float = 0.5, flush_period: float = 1.0,
                 take_period: float = TAKE_PERIOD):
        self.node = node
        self.writer = writer
        self.selection = selection
        self.error: BagError | None = None
        self._intake = PolledIntake(node, f'{node.get_name()}_intake')
        self._connections: dict[str, Any] = {}
        self._skipped: set[str] = set()
        # After stop(): the moment (receive clock, ns) and the topics that have delivered a
        # message received later, i.e. whose queue holds nothing from before the stop.
        self._stopped_at: int | None = None
        self._caught_up: set[str] = set()
        self._logger = node.get_logger()
        self.discover()
        self._timers = [node.create_timer(discovery_period, self.discover),
                        node.create_timer(flush_period, self.flush),
                        node.create_timer(take_period, self.take)]

    @property
    def topics(self) -> list[str]:
        """The topics subscribed so far."""
        return sorted(self._connections)

    def discover(self) -> None:
        """Subscribe to every selected topic of the graph not subscribed yet."""
        for topic, types in self.node.get_topic_names_and_types():
            if topic in self._connections or topic in self._skipped:
                continue
            if not self.selection.wants(topic):
                continue
            if len(types) != 1:
                self._skip(topic, f'it has {len(types)} types ({", ".join(types)})')
                continue
            offered = [info.qos_profile
                       for info in self.node.get_publishers_info_by_topic(topic)]
            if not offered:
                continue  # only subscribers so far: wait for a publisher to learn its QoS
            self._subscribe(topic, types[0], offered)

    def _skip(self, topic: str, reason: str) -> None:
        self._skipped.add(topic)
        self._logger.warning(f"Not recording topic '{topic}': {reason}")

    def _subscribe(self, topic: str, type_name: str, offered: Sequence[QoSProfile]) -> None:
        try:
            message_class = get_message_class(type_name)
            connection = self.writer.add_topic(topic, type_name,
                                               [to_bag_qos(p) for p in offered])
        except (MessageTypeError, UnknownTypeError) as error:
            self._skip(topic, str(error))
            return
        except BagError as error:
            self._fail(error)
            return
        self._intake.subscribe(topic, message_class, subscription_qos(offered, SENSOR_DEPTH))
        self._connections[topic] = connection
        self._logger.info(f"Subscribed to topic '{topic}' ({type_name})")

    def take(self) -> int:
        """Write what every topic received since the last take (after :meth:`stop`: only
        what was received before it); the number of messages written."""
        written = 0
        if self.error is not None:
            return written
        write = self.writer.write
        try:
            for topic, connection in self._connections.items():
                if topic in self._caught_up:
                    continue
                # One take empties the queue: it holds at most SENSOR_DEPTH.
                messages, infos = self._intake.take_with_info(topic, SENSOR_DEPTH)
                for data, info in zip(messages, infos, strict=True):
                    received = info.get('received_timestamp') or time.time_ns()
                    if self._stopped_at is not None and received > self._stopped_at:
                        self._caught_up.add(topic)
                        break
                    write(connection, received, data)
                    written += 1
        except BagError as error:
            self._fail(error)
        return written

    def flush(self) -> None:
        """Put what was recorded so far on disk."""
        if self.error is not None:
            return
        try:
            self.writer.flush()
        except BagError as error:
            self._fail(error)

    def _fail(self, error: BagError) -> None:
        self.error = error

    def stop(self) -> None:
        """Stop discovering, taking and flushing; from now on only what was received before
        this moment is written (the caller then drains and closes the writer)."""
        for timer in self._timers:
            timer.cancel()
        self._stopped_at = time.time_ns()

    def drain(self, limit: float = 5.0) -> None:
        """Write what the subscriptions had received before stop(), and nothing after.

        Nothing received is lost, yet the recording ends at the stop even while the
        publishers go on (``ros2 bag record`` likewise ends at the signal): a topic is done
        at its first message received after the stop; the drain ends when every topic is
        done or two takes in a row found nothing, or after ``limit`` s.

        Args:
            limit: s, the longest the drain may take.
        """
        if self._stopped_at is None:
            raise RuntimeError('drain() before stop()')
        deadline = time.monotonic() + limit
        quiet = 0
        while quiet < 2 and self.error is None and time.monotonic() < deadline:
            quiet = 0 if self.take() else quiet + 1
            if self._caught_up >= self._connections.keys():
                return
            time.sleep(TAKE_PERIOD)

    def destroy(self) -> None:
        """Destroy the subscriptions (the recorder's hidden intake node)."""
        for timer in self._timers:
            self.node.destroy_timer(timer)
        self._intake.destroy()
