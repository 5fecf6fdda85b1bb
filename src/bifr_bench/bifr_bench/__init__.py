"""bifr_bench: the rclpy nodes, launch files and tools of the bifr thrust test bench."""
