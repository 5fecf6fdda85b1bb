"""Looking at the ROS graph from a short-lived command: discovery, and a topic's type and QoS."""

from __future__ import annotations

import time
from dataclasses import dataclass

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import QoSProfile

from bifr_bench.cli.errors import CliError


@dataclass(frozen=True)
class TopicOnGraph:
    """A topic that has publishers: its type and the QoS profiles they offer."""

    name: str
    type_name: str
    offered: tuple[QoSProfile, ...]


def absolute_topic(topic: str) -> str:
    """``/name`` for ``name``; absolute names unchanged."""
    return topic if topic.startswith('/') else '/' + topic


def wait_for_publishers(node: Node, executor: SingleThreadedExecutor, topic: str,
                        timeout: float, type_name: str | None = None) -> TopicOnGraph:
    """Wait until ``topic`` has a publisher; return its type and offered QoS.

    Args:
        timeout: s to wait; 0 waits forever.
        type_name: the type the user expects; a different type on the graph is an error.

    Raises:
        CliError: no publisher within ``timeout``, or the topic has several types.
    """
    deadline = time.monotonic() + timeout
    while rclpy.ok(context=node.context):
        types = dict(node.get_topic_names_and_types()).get(topic, [])
        publishers = node.get_publishers_info_by_topic(topic)
        if publishers and types:
            if len(types) > 1 and type_name is None:
                raise CliError(f'{topic} has several types ({", ".join(types)}); '
                               'name the one to use')
            if type_name is not None and type_name not in types:
                raise CliError(f'{topic} has type {", ".join(types)}, not {type_name}')
            chosen = type_name or types[0]
            offered = tuple(p.qos_profile for p in publishers if p.topic_type == chosen)
            return TopicOnGraph(topic, chosen, offered)
        if timeout and time.monotonic() > deadline:
            known = sorted(name for name, _ in node.get_topic_names_and_types())
            raise CliError(f'no publisher of {topic} appeared within {timeout:g} s '
                           f'(topics on the graph: {", ".join(known) or "none"})')
        executor.spin_once(timeout_sec=0.05)
    raise KeyboardInterrupt
