"""bifr_model: the numerics of the bifr thrust bench (numpy and scipy only, no ROS)."""
