"""Small rclpy helpers shared by the bench's nodes and tools."""
