"""Bags: rosbag2 (format 9, mcap or sqlite3) recording, playing, reading and recovery.

The offline reading API, without ROS (rosbags' deserializers; the messages have the rclpy
classes' field names)::

    from bifr_bench.bag import decoded_messages
    for topic, timestamp_ns, message in decoded_messages('bags/fixed_A', ['/load_cell/wrench']):
        ...

and, into the rclpy classes themselves (as a live subscription delivers them; needs rclpy):
``from bifr_bench.bag.reader import read_messages``. This package's own namespace imports
no ROS, so that the pure analysis code can read bags.
"""

from bifr_bench.bag.errors import BagError
from bifr_bench.bag.records import BagMessage, decoded_messages, open_bag

__all__ = ['BagError', 'BagMessage', 'decoded_messages', 'open_bag']
