"""Quality-of-service profiles of the bench's topics."""

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

# Reliable with a deep history: on localhost a reliable writer retransmits what a reader
# missed, and 1000 samples (1 s at the sensors' top rate) absorb a reader's stall, so a
# recorder or the estimator loses nothing. Volatile: late joiners want live data, not a
# replay of old samples.
SENSOR_QOS = QoSProfile(
    reliability=ReliabilityPolicy.RELIABLE,
    history=HistoryPolicy.KEEP_LAST,
    depth=1000,
    durability=DurabilityPolicy.VOLATILE,
)
