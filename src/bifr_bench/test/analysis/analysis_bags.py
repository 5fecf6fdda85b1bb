"""Small bags for the analysis tests, written from rclpy messages."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from rclpy.serialization import serialize_message

from bifr_bench.bag.reader import read_messages
from bifr_bench.bag.typestore import bench_typestore
from bifr_bench.bag.writer import BagWriter

ROOT = Path(__file__).resolve().parents[4]
SAMPLE_BAGS = ROOT / 'bags'


def write_bag(path: Path, topics: Mapping[str, tuple[str, Iterable[Any]]]) -> Path:
    """A bag with the given topics: {topic: (type name, messages)}; a topic may be empty."""
    writer = BagWriter(path, 'mcap', bench_typestore())
    try:
        for number, (topic, (type_name, messages)) in enumerate(topics.items()):
            connection = writer.add_topic(topic, type_name, [])
            for index, message in enumerate(messages):
                writer.write(connection, 1_000_000_000 * (index + 1) + number,
                             serialize_message(message))
    finally:
        writer.close()
    return path


def sample_messages(bag: str, topic: str) -> list[Any]:
    """Every message of ``topic`` in the sample bag ``bag`` (e.g. ``fixed_A``)."""
    return [m.message for m in read_messages(SAMPLE_BAGS / bag, [topic])]
