"""The live view: the graph's topics served to Foxglove over its WebSocket protocol.

Each topic the recorder's discovery finds becomes a channel of a Foxglove SDK WebSocket
server, with the message definition as a ``ros2msg`` schema (the concatenated form rosbag2
puts in mcap files, from the bench's rosbags type store) and the raw CDR bytes of the
subscription as payloads, stamped with their receive time: nothing is deserialized, as in a
recording. Foxglove's app decodes them as it decodes a ROS 2 bag, so its plots show C_T, T̄,
Δv, φ and the load cell while a test runs (docs/foxglove_layout.json).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import foxglove
from rosbags.typesys.store import Typestore

from bifr_bench.bag.typestore import ensure_type

# Foxglove's default port for its WebSocket protocol (the app's "Open connection" default).
DEFAULT_PORT = 8765


class FoxgloveSink:
    """A ``RawSink`` that turns topics into channels of a Foxglove WebSocket server.

    Args:
        typestore: where message definitions and type hashes come from.
        context: the Foxglove context the server was started with (one per view).
    """

    def __init__(self, typestore: Typestore, context: foxglove.Context):
        self.typestore = typestore
        self.context = context
        self.channels: dict[str, foxglove.Channel] = {}

    def add_topic(self, topic: str, type_name: str, offered: Sequence[Any]) -> foxglove.Channel:
        """A channel for ``topic``: schema ``type_name`` in ros2msg, CDR messages.

        Raises:
            UnknownTypeError: the type's definition is not installed.
        """
        ensure_type(self.typestore, type_name)
        definition, _ = self.typestore.generate_msgdef(type_name, ros_version=2)
        channel = foxglove.Channel(
            topic, message_encoding='cdr', context=self.context,
            schema=foxglove.Schema(name=type_name, encoding='ros2msg',
                                   data=definition.encode()),
            metadata={'topic_type_hash': self.typestore.hash_rihs01(type_name)})
        self.channels[topic] = channel
        return channel

    def write(self, connection: foxglove.Channel, timestamp: int,
              data: bytes | memoryview) -> None:
        """Send one CDR message to the clients subscribed to its channel (none: no cost)."""
        if connection.has_sinks():
            connection.log(bytes(data), log_time=timestamp)

    def flush(self) -> None:
        """Nothing to keep: a live view sends as it receives."""

    def close(self) -> None:
        """Unadvertise every channel."""
        for channel in self.channels.values():
            channel.close()
        self.channels.clear()


def start_server(host: str, port: int) -> tuple[foxglove.WebSocketServer, foxglove.Context]:
    """A Foxglove WebSocket server of its own context on ``host:port`` (0: any free port)."""
    context = foxglove.Context()
    server = foxglove.start_server(name='bifr', host=host, port=port, context=context)
    return server, context
