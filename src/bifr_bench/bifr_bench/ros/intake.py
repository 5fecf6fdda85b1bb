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

A stream can go deaf: after the process was stopped for a few seconds (SIGSTOP, a swapped
or starved machine), a reader of a topic whose publisher goes on sometimes never receives
again — seen in 3 of 16 stalled-estimator tests, after 3, 8 and 15 s stalls, on Fast DDS's
shared memory and on UDP alike, for one or two of the four topics each time. A topic
subscribed with ``revive_after`` that received before, then nothing for that long while
the process ran (its own pauses do not count), and that still has a publisher, is
subscribed anew: the intake moves, with all its topics, to a DDS participant of its own,
new at each revival — a new reader on the same participant stayed as deaf (six revivals
in a row without a sample, measured). Each revival is logged and counted (``revived``);
a publisher alive but silent (a bench at rest) is asked ever more seldom.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from rclpy.context import Context
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.qos import QoSProfile

from bifr_bench.ros.queued import queued_messages, queued_messages_with_info

# The longest step between two takes that counts as silence, s: a longer one is the
# process's own pause (stopped, starved), in which the stream may well have gone on.
_MAX_SILENT_STEP = 0.1
# The longest wait between two revivals of a silent topic, in units of its revive_after.
_MAX_BACKOFF = 64.0


def _never_called(_: bytes) -> None:
    """The callback of an intake subscription: no executor spins the intake node."""


@dataclass
class _Intake:
    """One topic's subscription and what re-creating it needs."""

    message_class: type
    qos: QoSProfile
    on_lost: Callable[[Any], None] | None
    revive_after: float | None
    subscription: Any = None
    silent: float = 0.0           # s of the process's running time without a message
    last_take: float | None = None  # monotonic s
    patience: float = 0.0         # s of silence before the next revival (backs off)
    heard: bool = False           # a message came once (a stream not yet begun is no deaf one)


class PolledIntake:
    """Raw subscriptions of ``owner``'s topics, taken with :meth:`take`.

    Args:
        owner: the node the topics belong to (resolves the names, handles the events).
        name: the hidden node's name (a leading ``_`` is added).
    """

    def __init__(self, owner: Node, name: str):
        self.owner = owner
        self.name = name if name.startswith('_') else f'_{name}'
        self._context: Context | None = None   # its own, after a revival
        self.node = self._new_node(owner.context)
        self._topics: dict[str, _Intake] = {}
        self.revived: dict[str, int] = {}

    def _new_node(self, context: Context) -> Node:
        return Node(self.name, context=context, use_global_arguments=False,
                    start_parameter_services=False, enable_rosout=False)

    def subscribe(self, topic: str, message_class: type, qos: QoSProfile,
                  on_lost: Callable[[Any], None] | None = None,
                  revive_after: float | None = None) -> None:
        """Subscribe to ``topic`` (relative to the owner) raw, reporting lost samples to
        ``on_lost`` (at each :meth:`take`, before the messages), and subscribing anew
        after ``revive_after`` s of silence while it has a publisher (None: never)."""
        intake = _Intake(message_class, qos, on_lost, revive_after,
                         patience=revive_after or 0.0)
        self._topics[topic] = intake
        self.revived[topic] = 0
        self._create(topic, intake)

    def _create(self, topic: str, intake: _Intake) -> None:
        callbacks = SubscriptionEventCallbacks(message_lost=intake.on_lost,
                                               use_default_callbacks=False)
        intake.subscription = self.node.create_subscription(
            intake.message_class, self.owner.resolve_topic_name(topic), _never_called,
            intake.qos, raw=True, event_callbacks=callbacks)

    def take(self, topic: str, limit: int) -> list[bytes]:
        """The serialized messages of ``topic`` that arrived since the last take, oldest
        first, at most ``limit``; reports the samples DDS lost since the last take to the
        topic's ``on_lost`` first."""
        intake = self._topics[topic]
        self._report_lost(intake)
        messages = list(queued_messages(intake.subscription, limit))
        self._watch(topic, intake, bool(messages))
        return messages

    @staticmethod
    def _report_lost(intake: _Intake) -> None:
        if intake.on_lost is None:
            return
        for handler in intake.subscription.event_handlers:
            # rclpy reads an event only for an executor's wait set; its handle is the same
            # take_event any executor calls (rclpy 7, Jazzy).
            event = handler._EventHandler__event
            with event:
                info = event.take_event()
            if info is not None and getattr(info, 'total_count_change', None):
                intake.on_lost(info)

    def _watch(self, topic: str, intake: _Intake, received: bool) -> None:
        now = time.monotonic()
        step = 0.0 if intake.last_take is None else min(now - intake.last_take,
                                                        _MAX_SILENT_STEP)
        intake.last_take = now
        if intake.revive_after is None:
            return
        if received:
            intake.silent, intake.patience, intake.heard = 0.0, intake.revive_after, True
            return
        if not intake.heard:
            return
        intake.silent += step
        if intake.silent <= intake.patience:
            return
        silent, intake.silent = intake.silent, 0.0
        name = self.owner.resolve_topic_name(topic)
        if not self.owner.count_publishers(name):
            return   # nobody publishes it: silence is the truth
        # A publisher that is alive but silent (a bench at rest, a run that ended) is
        # asked again ever more seldom: the patience doubles up to 64 × revive_after.
        intake.patience = min(2.0 * intake.patience, _MAX_BACKOFF * intake.revive_after)
        self._move_to_new_participant()
        self.revived[topic] += 1
        self.owner.get_logger().warning(
            f'{name}: nothing received for {silent:.1f} s although it has a publisher: '
            f'subscribed anew on a new participant (revival {self.revived[topic]})')

    def _move_to_new_participant(self) -> None:
        """Every subscription anew, on a DDS participant of the intake's own."""
        self.destroy()
        self._context = Context()
        self._context.init(args=[], initialize_logging=False)
        self.node = self._new_node(self._context)
        for topic, intake in self._topics.items():
            # Each topic's silence counts anew (the new participant's discovery included),
            # from the next take on: the move's own time is no silence of the stream.
            intake.silent, intake.last_take = 0.0, None
            self._create(topic, intake)

    def take_with_info(self, topic: str, limit: int
                       ) -> tuple[list[bytes], list[dict[str, Any]]]:
        """As :meth:`take`, with each message's info (its DDS source and reception times,
        ``source_timestamp`` and ``received_timestamp``, ns)."""
        intake = self._topics[topic]
        self._report_lost(intake)
        taken = list(queued_messages_with_info(intake.subscription, limit))
        self._watch(topic, intake, bool(taken))
        return [message for message, _ in taken], [info for _, info in taken]

    def destroy(self) -> None:
        """Destroy the hidden node and its subscriptions (and its own participant)."""
        self.node.destroy_node()
        if self._context is not None:
            self._context.try_shutdown()
            self._context = None
