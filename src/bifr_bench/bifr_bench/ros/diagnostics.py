"""Per-node health on /diagnostics, once a second, as diagnostic_updater would publish it."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.node import Node

from bifr_bench.ros.qos import SENSOR_QOS
from bifr_bench.topics import DIAGNOSTICS

OK = DiagnosticStatus.OK
WARN = DiagnosticStatus.WARN
ERROR = DiagnosticStatus.ERROR
STALE = DiagnosticStatus.STALE


@dataclass
class Status:
    """One status line: level, message and key/value details."""

    level: bytes = OK
    message: str = 'ok'
    values: dict[str, object] = field(default_factory=dict)


class RateCounter:
    """Counts events and reports their rate over the interval since the last report."""

    def __init__(self) -> None:
        self.total = 0
        self._at_last_report = 0

    def add(self, count: int = 1) -> None:
        """Count ``count`` events."""
        self.total += count

    def rate(self, interval: float) -> float:
        """Events per second since the previous call, which was ``interval`` seconds ago.

        ``interval`` must be the time that really elapsed, not a timer's nominal period: a
        tick that fires late holds more events, and divided by the nominal period it would
        read as a higher rate.
        """
        count = self.total - self._at_last_report
        self._at_last_report = self.total
        return count / interval if interval > 0 else 0.0


class DiagnosticsPublisher:
    """Publishes the node's status on /diagnostics at a fixed period.

    Args:
        node: the node.
        status: called once a period with the seconds that elapsed since the previous call
            (by the node's clock, which drives the timer; a late tick gets its true length);
            returns the status.
        period: nominal seconds between two publications.
    """

    def __init__(self, node: Node, status: Callable[[float], Status], period: float = 1.0):
        self._node = node
        self._status = status
        self._publisher = node.create_publisher(DiagnosticArray, DIAGNOSTICS, SENSOR_QOS)
        self._last_ns = node.get_clock().now().nanoseconds
        self._timer = node.create_timer(period, self._publish)

    def _publish(self) -> None:
        now_ns = self._node.get_clock().now().nanoseconds
        elapsed, self._last_ns = (now_ns - self._last_ns) * 1e-9, now_ns
        status = self._status(elapsed)
        message = DiagnosticArray()
        message.header.stamp = self._node.get_clock().now().to_msg()
        message.status = [DiagnosticStatus(
            level=status.level, name=self._node.get_fully_qualified_name(),
            message=status.message, hardware_id=self._node.get_name(),
            values=[KeyValue(key=key, value=_format(value))
                    for key, value in status.values.items()])]
        self._publisher.publish(message)


def _format(value: object) -> str:
    if isinstance(value, float):
        return f'{value:.6g}'
    return str(value)
