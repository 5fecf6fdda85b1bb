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

from rclpy.executors import Executor
from rclpy.node import Node
from rclpy.qos import QoSProfile
from rclpy.subscription import Subscription
from rclpy.topic_or_service_is_hidden import topic_or_service_is_hidden

from bifr_bench.bag.errors import BagError, UnknownTypeError
from bifr_bench.bag.qos import subscription_qos, to_bag_qos
from bifr_bench.ros.messages import MessageTypeError, get_message_class

# Messages a subscription callback takes beyond the one it was called with, at most: a bound
# that keeps the other topics and the timers served during a burst.
_MAX_TAKES_PER_CALLBACK = 200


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

    Args:
        node: the node to subscribe with; the caller spins it.
        writer: the open bag, or another sink.
        selection: the topics.
        discovery_period: s between two looks at the graph for new topics.
        flush_period: s between two flushes to disk (what a kill can lose at most).
    """

    def __init__(self, node: Node, writer: RawSink, selection: TopicSelection,
                 discovery_period: float = 0.5, flush_period: float = 1.0):
        self.node = node
        self.writer = writer
        self.selection = selection
        self.error: BagError | None = None
        self._subscriptions: dict[str, Subscription] = {}
        self._skipped: set[str] = set()
        # After stop(): the moment (receive clock, ns) and the topics that have delivered a
        # message received later, i.e. whose queue holds nothing from before the stop.
        self._stopped_at: int | None = None
        self._caught_up: set[str] = set()
        self._taken = 0
        self._logger = node.get_logger()
        self.discover()
        self._discovery_timer = node.create_timer(discovery_period, self.discover)
        self._flush_timer = node.create_timer(flush_period, self.flush)

    @property
    def topics(self) -> list[str]:
        """The topics subscribed so far."""
        return sorted(self._subscriptions)

    def discover(self) -> None:
        """Subscribe to every selected topic of the graph not subscribed yet."""
        for topic, types in self.node.get_topic_names_and_types():
            if topic in self._subscriptions or topic in self._skipped:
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
        write = self.writer.write
        taken: list[Subscription] = []

        def keep(data: bytes, info: dict[str, Any]) -> bool:
            """Write one message unless it arrived after stop(); whether to take more."""
            received = info.get('received_timestamp') or time.time_ns()
            if self._stopped_at is not None and received > self._stopped_at:
                self._caught_up.add(topic)
                return False
            write(connection, received, data)
            self._taken += 1
            return True

        def on_message(data: bytes, info: dict[str, Any]) -> None:
            if self.error is not None or topic in self._caught_up:
                return
            try:
                if not keep(data, info):
                    return
                # Take what else is waiting in the same callback: one executor round per
                # burst instead of per message, which is most of a message's cost in rclpy.
                handle = taken[0].handle
                for _ in range(_MAX_TAKES_PER_CALLBACK):
                    with handle:
                        more = handle.take_message(message_class, True)
                    if more is None or not keep(*more):
                        break
            except BagError as error:
                self._fail(error)

        subscription = self.node.create_subscription(
            # rclpy also calls a callback of two parameters (message, message info); its
            # annotation names only the one-parameter form.
            message_class, topic, on_message, subscription_qos(offered),  # type: ignore[arg-type]
            raw=True)
        taken.append(subscription)
        self._subscriptions[topic] = subscription
        self._logger.info(f"Subscribed to topic '{topic}' ({type_name})")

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
        """Stop discovering and flushing; from now on only what was received before this
        moment is written (the caller then drains and closes the writer)."""
        self._discovery_timer.cancel()
        self._flush_timer.cancel()
        self._stopped_at = time.time_ns()

    def drain(self, executor: Executor, limit: float = 5.0) -> None:
        """Write what the subscriptions had received before stop(), and nothing after.

        Nothing received is lost, yet the recording ends at the stop even while the
        publishers go on (``ros2 bag record`` likewise ends at the signal): a topic is done
        at its first message received after the stop, and its subscription is destroyed so
        that it stops waking the executor; the drain ends when no subscription holds
        anything, or after ``limit`` s.

        Args:
            executor: the executor that spins the recorder's node.
            limit: s, the longest the drain may take.
        """
        if self._stopped_at is None:
            raise RuntimeError('drain() before stop()')
        deadline = time.monotonic() + limit
        quiet = 0
        while quiet < 2 and self.error is None and time.monotonic() < deadline:
            before = (self._taken, len(self._caught_up))
            executor.spin_once(timeout_sec=0.05)
            for topic in self._caught_up & self._subscriptions.keys():
                self.node.destroy_subscription(self._subscriptions.pop(topic))
            quiet = quiet + 1 if (self._taken, len(self._caught_up)) == before else 0
