"""Reading bags offline into rclpy's message classes, as a live subscription receives them.

``read_messages`` yields the same rclpy message objects a node's subscription receives, so
that a test compares what was recorded with what was published, object for object. The
pure analysis code reads bags without ROS instead (:mod:`bifr_bench.bag.records`, whose
names are re-exported here).
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import Any

from rclpy._rclpy_pybind11 import RMWError
from rclpy.serialization import deserialize_message
from rosbags.interfaces import Connection

import bifr_bench.bag.records as records
from bifr_bench.bag.errors import BagError
from bifr_bench.bag.records import BagMessage, checked_messages, decoded_messages, open_bag
from bifr_bench.ros.messages import MessageTypeError, get_message_class

# What a damaged storage file raises in rosbags' reader or in rclpy's deserializer.
DAMAGE: tuple[type[Exception], ...] = (*records.DAMAGE, RMWError)

__all__ = ['DAMAGE', 'BagMessage', 'checked_messages', 'decoded_messages', 'open_bag',
           'read_messages']


def read_messages(bag_path: Path | str, topics: Iterable[str] | None = None,
                  skip_missing: bool = False) -> Iterator[BagMessage]:
    """Yield a bag's messages in timestamp order, deserialized into rclpy message classes.

    Args:
        bag_path: the bag directory.
        topics: only these topics; None: every topic.
        skip_missing: topics of ``topics`` that the bag lacks are skipped, not an error.

    Raises:
        BagError: the bag cannot be read, a topic is not in it, or a type is not installed.
    """
    with open_bag(bag_path) as reader:
        connections = records.connections_of(bag_path, reader, topics, skip_missing)
        if not connections:
            return  # (rosbags reads every topic when given none)
        classes: dict[str, type] = {}
        for connection in connections:
            try:
                classes[connection.msgtype] = get_message_class(connection.msgtype)
            except MessageTypeError as error:
                raise BagError(f'cannot read {connection.topic}: {error}') from error

        def decode(connection: Connection, data: bytes) -> Any:
            return deserialize_message(data, classes[connection.msgtype])

        for connection, timestamp, message in checked_messages(bag_path, reader, connections,
                                                               decode, DAMAGE):
            yield BagMessage(connection.topic, timestamp, message)
