"""Stamps as nanoseconds or seconds, and back.

Absolute stamps (~1.8e9 s since the epoch) lose precision as float seconds (a float64 step
there is 0.24 µs), so the bench keeps an integer-nanosecond origin and works in float
seconds relative to it.
"""

from builtin_interfaces.msg import Time


def to_nanoseconds(stamp: Time) -> int:
    """Nanoseconds of a ROS stamp."""
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def from_nanoseconds(nanoseconds: int) -> Time:
    """ROS stamp of integer nanoseconds."""
    return Time(sec=nanoseconds // 1_000_000_000, nanosec=nanoseconds % 1_000_000_000)


def to_seconds(stamp: Time) -> float:
    """Seconds of a ROS stamp (float: 0.24 µs steps at today's epoch)."""
    return stamp.sec + stamp.nanosec * 1e-9


def to_stamp(seconds: float, origin_ns: int = 0) -> Time:
    """ROS stamp of ``origin_ns`` plus ``seconds`` (rounded to the nanosecond)."""
    return from_nanoseconds(origin_ns + int(round(seconds * 1e9)))
