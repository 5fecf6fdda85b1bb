"""Test support: real node processes and an in-process probe of the ROS graph.

The processes and the domain reservation need no ROS and live in
:mod:`bifr_bench.processes` (re-exported here); this module adds the probe, an rclpy node of
a context of its own that waits for the graph by spinning an executor on events, never a
bare sleep.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import rclpy
from rclpy.client import Client
from rclpy.context import Context
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import QoSProfile

from bifr_bench.processes import ManagedProcess, executable, node_command, reserve_domain
from bifr_bench.ros.qos import reliable_qos
from bifr_bench.ros.service_call import ServiceCall

__all__ = ['Collector', 'GraphProbe', 'ManagedProcess', 'executable', 'node_command',
           'reliable_qos', 'reserve_domain', 'wait_for_the_cycles_of']


@dataclass
class Collector:
    """Messages one probe subscription received, with the count of matched publishers.

    ``receive_times`` are monotonic, ``receive_wall`` system-clock seconds (comparable with
    stamps, which are system time).

    A raw collector keeps the serialized bytes (cheap enough to keep up with kilohertz
    topics); ``decoded()`` deserializes them afterwards.
    """

    topic: str
    message_class: type
    raw: bool = False
    messages: list[Any] = field(default_factory=list)
    receive_times: list[float] = field(default_factory=list)
    receive_wall: list[float] = field(default_factory=list)
    matched: int = 0

    def decoded(self) -> list[Any]:
        """The messages, deserialized."""
        if not self.raw:
            return self.messages
        from rclpy.serialization import deserialize_message

        return [deserialize_message(data, self.message_class) for data in self.messages]


class GraphProbe:
    """An rclpy node of its own context, for a test to subscribe and publish with."""

    def __init__(self, name: str = 'test_probe'):
        self.context = Context()
        rclpy.init(context=self.context)
        self.node = Node(name, context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)

    def subscribe(self, topic: str, message_class: type, qos: QoSProfile | None = None,
                  raw: bool = False) -> Collector:
        """Subscribe to ``topic`` and collect what arrives."""
        collector = Collector(topic, message_class, raw)

        def on_message(message: Any) -> None:
            collector.messages.append(message)
            collector.receive_times.append(time.monotonic())
            collector.receive_wall.append(time.time())

        def on_matched(info: Any) -> None:
            collector.matched = info.current_count

        self.node.create_subscription(
            message_class, topic, on_message, qos or reliable_qos(), raw=raw,
            event_callbacks=SubscriptionEventCallbacks(matched=on_matched))
        return collector

    def spin_until(self, predicate: Callable[[], bool], timeout: float,
                   what: str = 'condition') -> None:
        """Process callbacks until ``predicate()`` holds; raise TimeoutError after ``timeout``."""
        deadline = time.monotonic() + timeout
        while not predicate():
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                raise TimeoutError(f'{what} not reached within {timeout} s')
            self.executor.spin_once(timeout_sec=min(remaining, 0.1))

    def call(self, client: Client, request: Any, timeout: float) -> Any:
        """Call ``client``'s service once a server is there and return its answer.

        The request is sent again while no answer comes (:class:`ServiceCall`: an answer can
        be lost while the graph starts). TimeoutError when there is no server within
        ``timeout`` s, or then no answer within ``timeout`` s.
        """
        self.spin_until(client.service_is_ready, timeout, f'a server of {client.srv_name}')
        call = ServiceCall(client, request)
        self.spin_until(call.done, timeout, f'the answer of {client.srv_name}')
        return call.result()

    def spin_for(self, duration: float) -> None:
        """Process callbacks for ``duration`` seconds (to collect a stream of messages)."""
        deadline = time.monotonic() + duration
        while (remaining := deadline - time.monotonic()) > 0:
            self.executor.spin_once(timeout_sec=min(remaining, 0.1))

    def close(self) -> None:
        """Destroy the node and shut its context down."""
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.shutdown(context=self.context)

    def __enter__(self) -> GraphProbe:
        return self

    def __exit__(self, *exc_info: Any) -> None:
        self.close()


def wait_for_the_cycles_of(probe: GraphProbe, mean: Any, cycles: Collector,
                           timeout: float = 10.0) -> None:
    """Spin until ``cycles`` (/estimator/cycles) holds every cycle that ``mean`` (a
    /estimator/mean_thrust) counts.

    Each topic arrives in order, but not in order with the other: the mean of a cycle can
    come before the cycle.
    """
    probe.spin_until(lambda: any(c.cycle_index >= mean.last_cycle_index
                                 for c in cycles.messages), timeout,
                     f'cycle {mean.last_cycle_index}, the last one of the last mean')
