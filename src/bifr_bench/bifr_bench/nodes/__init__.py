"""The bench's rclpy nodes, one per file; each only wires ROS to a pure core."""
