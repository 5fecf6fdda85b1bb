"""Looking at the ROS graph from a short-lived command: discovery, and a topic's type and QoS."""

from __future__ import annotations

import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import QoSProfile
from rclpy.signals import SignalHandlerOptions

from bifr_bench.cli.errors import CliError
from bifr_bench.stopping import StopRequest

# s bifr gives a publisher to appear: it has no graph daemon that knows the topic already.
DEFAULT_SPIN_TIME = 10.0


@dataclass(frozen=True)
class CommandNode:
    """The node of a short-lived command, its executor, and the user's request to stop."""

    node: Node
    executor: SingleThreadedExecutor
    stop: StopRequest

    def running(self) -> bool:
        """Whether neither Ctrl-C/SIGTERM nor an rclpy shutdown ended the command."""
        return not self.stop.requested and rclpy.ok(context=self.node.context)


@contextmanager
def command_node(name: str, args: list[str] | None = None) -> Iterator[CommandNode]:
    """Start rclpy and a node for one command; destroy both on the way out.

    ``args`` may hold ROS arguments (``--ros-args -r __node:=...``).

    Ctrl-C and SIGTERM only set ``stop`` (see bifr_bench.stopping).
    """
    with StopRequest() as stop:
        rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
        node = Node(name)
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        try:
            yield CommandNode(node, executor, stop)
        finally:
            executor.shutdown()
            node.destroy_node()
            rclpy.try_shutdown()


class NoPublisher(CliError):
    """No publisher of a topic appeared within the time given."""


@dataclass(frozen=True)
class TopicOnGraph:
    """A topic that has publishers: its type and the QoS profiles they offer."""

    name: str
    type_name: str
    offered: tuple[QoSProfile, ...]


def wait_for_publishers(command: CommandNode, topic: str, timeout: float,
                        type_name: str | None = None) -> TopicOnGraph | None:
    """Wait until ``topic`` has a publisher; return its type and offered QoS.

    Args:
        timeout: s to wait; 0 waits forever.
        type_name: the type the user expects; a different type on the graph is an error.

    Returns:
        the topic, or None when the command was stopped before a publisher appeared.

    Raises:
        NoPublisher: no publisher within ``timeout``.
        CliError: the topic has several types.
    """
    node = command.node
    deadline = time.monotonic() + timeout
    while command.running():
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
            raise NoPublisher(f'no publisher of {topic} appeared within {timeout:g} s '
                           f'(topics on the graph: {", ".join(known) or "none"})')
        command.executor.spin_once(timeout_sec=0.05)
    return None
