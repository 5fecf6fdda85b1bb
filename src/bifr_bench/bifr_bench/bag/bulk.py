"""A bag's topics as raw CDR bytes, per topic, with the order they were recorded in.

The offline path decodes each topic in bulk (``bifr_bench.message_batches``) and then feeds
the samples in the bag's own order; ``read_raw`` gives both without building a message
object per record (the records straight from the MCAP chunks: :mod:`bifr_bench.bag.chunks`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from bifr_bench.bag.chunks import raw_messages
from bifr_bench.bag.errors import BagError
from bifr_bench.bag.records import checked_messages, open_bag


@dataclass(frozen=True)
class RawTopics:
    """The records of some topics of a bag.

    Attributes:
        types: message type of each topic (``pkg/msg/Type``), by topic.
        data: the serialized messages of each topic, in recorded order.
        order_topic: index into ``topics`` of each record, in the bag's order, shape (n,).
        order_row: index of each record within its topic's ``data``, shape (n,).
        topics: the topics present, in the order ``order_topic`` refers to.
    """

    types: dict[str, str]
    data: dict[str, list[bytes]]
    order_topic: NDArray[np.int64]
    order_row: NDArray[np.int64]
    topics: tuple[str, ...]


def read_raw(bag: Path | str, topics: list[str]) -> RawTopics:
    """The records of ``topics`` (those the bag has) in timestamp order, undecoded.

    Raises:
        BagError: the bag cannot be read or is damaged (``checked_messages``), or a topic
            was recorded with two types.
    """
    with open_bag(bag) as reader:
        connections = [c for c in reader.connections if c.topic in topics]
        types: dict[str, str] = {}
        for connection in connections:
            if types.setdefault(connection.topic, connection.msgtype) != connection.msgtype:
                raise BagError(f'{bag}: {connection.topic} was recorded with two types, '
                               f'{types[connection.topic]} and {connection.msgtype}')
        present = tuple(t for t in topics if t in types)
        index = {t: i for i, t in enumerate(present)}
        data: dict[str, list[bytes]] = {t: [] for t in present}
        order_topic: list[int] = []
        order_row: list[int] = []
        if connections:   # (rosbags reads every topic when given none)
            records = raw_messages(reader, connections)
            for connection, _, raw in checked_messages(bag, reader, connections,
                                                       messages=records):
                rows = data[connection.topic]
                order_topic.append(index[connection.topic])
                order_row.append(len(rows))
                rows.append(raw)
    return RawTopics(types, data, np.array(order_topic, dtype=np.int64),
                     np.array(order_row, dtype=np.int64), present)
