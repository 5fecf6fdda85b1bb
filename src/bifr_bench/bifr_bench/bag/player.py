"""The player: republishes a bag's raw CDR messages with their recorded timing and QoS.

Like ``ros2 bag play``: messages go out in timestamp order, spaced as recorded (scaled by a
rate factor), each topic with the QoS its publishers offered when it was recorded; on request
``/clock`` (rosgraph_msgs/Clock) carries the bag time for nodes with ``use_sim_time``.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.publisher import Publisher
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rosbags.interfaces import Connection, ConnectionExtRosbag2
from rosgraph_msgs.msg import Clock

from bifr_bench.bag.errors import BagError
from bifr_bench.bag.qos import playback_qos
from bifr_bench.bag.reader import checked_messages, open_bag
from bifr_bench.ros.messages import MessageTypeError, get_message_class
from bifr_bench.stopping import StopFlag
from bifr_bench.topics import CLOCK


@dataclass(frozen=True)
class PlayOptions:
    """How to play a bag.

    Attributes:
        rate: speed factor (2.0 plays twice as fast).
        loop: start over at the end, until stopped.
        topics: topics to play; empty: all.
        clock_hz: publish ``/clock`` at this rate (Hz); None: no clock.
        wait_for_subscribers: before playing, wait until the played topics have this many
            matching subscriptions in all (``ros2 topic pub -w`` for a whole bag).
        wait_timeout: s to wait for them (an error after that).
        remap: (bag topic, topic to publish on) pairs (``--remap old:=new``).
    """

    rate: float = 1.0
    loop: bool = False
    topics: tuple[str, ...] = ()
    clock_hz: float | None = None
    wait_for_subscribers: int = 0
    wait_timeout: float = 30.0
    remap: tuple[tuple[str, str], ...] = ()


class Player:
    """Plays one bag on a node's publishers.

    Args:
        node: the node to publish with. ``play`` spins nothing; publishers need no spinning.
        path: the bag directory.
        options: how to play.

    Raises:
        BagError: the bag cannot be read, a requested topic is not in it, a type is unknown.
    """

    def __init__(self, node: Node, path: Path, options: PlayOptions):
        if options.rate <= 0:
            raise BagError(f'--rate must be positive, not {options.rate}')
        self.node = node
        self.path = Path(path)
        self.options = options
        self.published = 0
        with open_bag(self.path) as reader:
            connections = list(reader.connections)
        in_bag = {c.topic for c in connections}
        missing = [t for t in options.topics if t not in in_bag]
        missing += [old for old, _ in options.remap if old not in in_bag and old not in missing]
        if missing:
            raise BagError(f'{self.path} has no topic {", ".join(missing)} '
                           f'(it has: {", ".join(sorted(in_bag))})')
        self.connections = [c for c in connections
                            if not options.topics or c.topic in options.topics]
        self.publishers: dict[str, Publisher] = {}
        for connection in self.connections:
            if connection.topic in self.publishers:
                continue
            try:
                message_class = get_message_class(connection.msgtype)
            except MessageTypeError as error:
                raise BagError(f'cannot play {connection.topic}: {error}') from error
            ext = connection.ext
            offered = ext.offered_qos_profiles if isinstance(ext, ConnectionExtRosbag2) else []
            self.publishers[connection.topic] = node.create_publisher(
                message_class, dict(options.remap).get(connection.topic, connection.topic),
                playback_qos(offered))
        self.clock: Publisher | None = None
        if options.clock_hz is not None:
            if options.clock_hz <= 0:
                raise BagError(f'--clock must be positive, not {options.clock_hz}')
            self.clock = node.create_publisher(
                Clock, CLOCK, QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                                            reliability=ReliabilityPolicy.RELIABLE,
                                            durability=DurabilityPolicy.VOLATILE))

    def wait_for_subscribers(self, stop: StopFlag) -> None:
        """Wait until the publishers have ``options.wait_for_subscribers`` subscriptions in all.

        Raises:
            BagError: they did not come within ``options.wait_timeout``.
        """
        wanted = self.options.wait_for_subscribers
        deadline = time.monotonic() + self.options.wait_timeout
        while not stop.is_set():
            counts = {t: p.get_subscription_count() for t, p in self.publishers.items()}
            if sum(counts.values()) >= wanted:
                return
            if time.monotonic() > deadline:
                have = ', '.join(f'{t}: {n}' for t, n in sorted(counts.items()) if n) or 'none'
                raise BagError(f'the played topics did not get {wanted} subscription(s) within '
                               f'{self.options.wait_timeout:g} s (they have {have})')
            stop.wait(0.02)

    def play(self, stop: StopFlag,
             on_start: Callable[[], None] | None = None) -> int:
        """Play until the end (or forever with ``loop``) or until ``stop`` is set.

        Returns:
            The number of messages published.
        """
        if self.options.wait_for_subscribers > 0:
            self.wait_for_subscribers(stop)
        if stop.is_set():
            return self.published
        if on_start is not None:
            on_start()
        while not stop.is_set():
            published = self.published
            self._play_once(stop)
            # (a loop over a bag without messages of the played topics would spin)
            if not self.options.loop or self.published == published:
                break
        self._wait_for_acks(stop)
        return self.published

    def _play_once(self, stop: StopFlag) -> None:
        rate = self.options.rate
        clock_period = 1.0 / self.options.clock_hz if self.options.clock_hz else None
        start_wall: float | None = None
        start_bag = 0
        next_clock = 0.0
        for connection, timestamp, data in self._messages():
            if start_wall is None:
                start_wall, start_bag, next_clock = time.monotonic(), timestamp, 0.0
            due = start_wall + (timestamp - start_bag) / 1e9 / rate
            while True:
                if stop.is_set():
                    return
                now = time.monotonic()
                if clock_period is not None and start_wall + next_clock <= min(now, due):
                    self._publish_clock(start_bag + int(next_clock * rate * 1e9))
                    next_clock += clock_period
                    continue
                wake = due if clock_period is None else min(due, start_wall + next_clock)
                if wake <= now:
                    break
                stop.wait(min(wake - now, 0.1))
            self.publishers[connection.topic].publish(data)
            self.published += 1

    def _messages(self) -> Iterator[tuple[Connection, int, bytes]]:
        with open_bag(self.path) as reader:
            wanted = [c for c in reader.connections if c.topic in self.publishers]
            if wanted:  # (rosbags reads every topic when given none)
                yield from checked_messages(self.path, reader, wanted)

    def _publish_clock(self, timestamp: int) -> None:
        assert self.clock is not None
        message = Clock()
        message.clock.sec, message.clock.nanosec = divmod(timestamp, 10**9)
        self.clock.publish(message)

    def _wait_for_acks(self, stop: StopFlag, timeout: float = 10.0) -> None:
        """Give reliable subscribers the time to receive the last messages."""
        deadline = time.monotonic() + timeout
        publishers: Sequence[Publisher] = list(self.publishers.values())
        for publisher in publishers:
            remaining = deadline - time.monotonic()
            if stop.is_set() or remaining <= 0:
                return
            publisher.wait_for_all_acked(Duration(nanoseconds=int(remaining * 1e9)))
