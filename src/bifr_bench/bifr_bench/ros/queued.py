"""Taking what a subscription has queued, in one go, past the executor.

The executor hands a callback one message per wake-up, and a wake-up of rclpy's executor
costs far more than the message itself (it rebuilds and waits on the whole wait set). A
node fed thousands of samples a second, which falls behind on a loaded machine, then
never catches up: its queue fills and the oldest samples are dropped. Taking the rest of
the queue inside the callback makes a backlog cheaper to clear the longer it is.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

from rclpy.subscription import Subscription


def queued_messages(subscription: Subscription, limit: int) -> Iterator[Any]:
    """The messages waiting in ``subscription``'s queue, oldest first, at most ``limit``.

    Each is taken as the executor would take it (deserialized, or bytes for a raw
    subscription), so it is never also delivered to the callback.
    """
    with subscription.handle:
        for _ in range(limit):
            taken = subscription.handle.take_message(subscription.msg_type, subscription.raw)
            if taken is None:
                return
            yield taken[0]


def queued_messages_with_info(subscription: Subscription, limit: int
                              ) -> Iterator[tuple[Any, dict[str, Any]]]:
    """As :func:`queued_messages`, each with its message info (the DDS source and
    reception times, ``source_timestamp`` and ``received_timestamp``, ns)."""
    with subscription.handle:
        for _ in range(limit):
            taken = subscription.handle.take_message(subscription.msg_type, subscription.raw)
            if taken is None:
                return
            yield taken[0], taken[1]
