"""Raw subscriptions that a node takes from on its own schedule, not one wake-up per message.

rclpy's executor wakes a node for every message that arrives and rebuilds its whole wait
set to do so; at thousands of messages a second that is most of a node's CPU. A node whose
work is done on a timer anyway (the estimator publishes at its poll; the stroboscope reads
a few times a second) can instead take everything that arrived since the last time, in one
go. The subscriptions live on a hidden node (name starting with ``_``, as ROS hides them)
that no executor spins, so their messages wake nobody. Their lost-sample events are read at
each take too: an executor waiting on them would wake whenever data sits unread in the
reader (Fast DDS signals both on one status condition), i.e. spin hot between takes.
Topic names are resolved by the owner (its namespace and remappings); the hidden node
takes no command-line arguments.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.qos import QoSProfile

from bifr_bench.ros.queued import queued_messages, queued_messages_with_info


def _never_called(_: bytes) -> None:
    """The callback of an intake subscription: no executor spins the intake node."""


class PolledIntake:
    """Raw subscriptions of ``owner``'s topics, taken with :meth:`take`.

    Args:
        owner: the node the topics belong to (resolves the names, handles the events).
        name: the hidden node's name (a leading ``_`` is added).
    """

    def __init__(self, owner: Node, name: str):
        self.owner = owner
        self.node = Node(name if name.startswith('_') else f'_{name}', context=owner.context,
                         use_global_arguments=False, start_parameter_services=False,
                         enable_rosout=False)
        self.subscriptions: dict[str, Any] = {}
        self._on_lost: dict[str, Callable[[Any], None] | None] = {}

    def subscribe(self, topic: str, message_class: type, qos: QoSProfile,
                  on_lost: Callable[[Any], None] | None = None) -> None:
        """Subscribe to ``topic`` (relative to the owner) raw, reporting lost samples to
        ``on_lost`` (at each :meth:`take`, before the messages)."""
        callbacks = SubscriptionEventCallbacks(message_lost=on_lost,
                                               use_default_callbacks=False)
        subscription = self.node.create_subscription(
            message_class, self.owner.resolve_topic_name(topic), _never_called, qos, raw=True,
            event_callbacks=callbacks)
        self.subscriptions[topic] = subscription
        self._on_lost[topic] = on_lost

    def take(self, topic: str, limit: int) -> list[bytes]:
        """The serialized messages of ``topic`` that arrived since the last take, oldest
        first, at most ``limit``; reports the samples DDS lost since the last take to the
        topic's ``on_lost`` first."""
        subscription, on_lost = self.subscriptions[topic], self._on_lost[topic]
        if on_lost is not None:
            for handler in subscription.event_handlers:
                # rclpy reads an event only for an executor's wait set; its handle is the
                # same take_event any executor calls (rclpy 7, Jazzy).
                event = handler._EventHandler__event
                with event:
                    info = event.take_event()
                if info is not None and getattr(info, 'total_count_change', None):
                    on_lost(info)
        return list(queued_messages(subscription, limit))

    def take_with_info(self, topic: str, limit: int
                       ) -> tuple[list[bytes], list[dict[str, Any]]]:
        """As :meth:`take`, with each message's info (its DDS source and reception times,
        ``source_timestamp`` and ``received_timestamp``, ns)."""
        raw = self.take(topic, 0)   # the lost-sample events only
        taken = list(queued_messages_with_info(self.subscriptions[topic], limit))
        return raw + [message for message, _ in taken], [info for _, info in taken]

    def destroy(self) -> None:
        """Destroy the hidden node and its subscriptions."""
        self.node.destroy_node()
