"""Bags: rosbag2 (format 9, mcap or sqlite3) recording, playing, reading and recovery.

The offline reading API::

    from bifr_bench.bag import read_messages
    for topic, timestamp_ns, message in read_messages('bags/fixed_a', ['/load_cell/wrench']):
        ...  # message: the rclpy class of its type, as a live subscription delivers it
"""

from bifr_bench.bag.errors import BagError
from bifr_bench.bag.reader import BagMessage, read_messages

__all__ = ['BagError', 'BagMessage', 'read_messages']
