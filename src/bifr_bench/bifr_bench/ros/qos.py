"""Quality-of-service profiles of the bench's topics."""

from __future__ import annotations

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

# Reliable with a deep history: on localhost a reliable writer retransmits what a reader
# missed, and 5000 samples (5 s at the sensors' top rate of 1 kHz) absorb a reader's stall —
# a recorder flushing to disk, a busy estimator, a loaded machine — so nothing is lost
# (1000 was measured to lose samples under load). Keep-last, not keep-all: a stalled reader
# must never block a sensor driver. Volatile: late joiners want live data, not old samples.
SENSOR_DEPTH = 5000
SENSOR_QOS = QoSProfile(
    reliability=ReliabilityPolicy.RELIABLE,
    history=HistoryPolicy.KEEP_LAST,
    depth=SENSOR_DEPTH,
    durability=DurabilityPolicy.VOLATILE,
)


def reliable_qos(depth: int = SENSOR_DEPTH) -> QoSProfile:
    """Reliable, volatile, keep-last QoS deep enough that a probe (a test, msg_probe) loses
    nothing."""
    return QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST,
                      depth=depth, durability=DurabilityPolicy.VOLATILE)
