"""Stamps as seconds and back (the pure core works in float seconds)."""

from builtin_interfaces.msg import Time


def to_seconds(stamp: Time) -> float:
    """Seconds of a ROS stamp."""
    return stamp.sec + stamp.nanosec * 1e-9


def to_stamp(seconds: float) -> Time:
    """ROS stamp of ``seconds`` (rounded to the nanosecond)."""
    nanoseconds = int(round(seconds * 1e9))
    return Time(sec=nanoseconds // 1_000_000_000, nanosec=nanoseconds % 1_000_000_000)
