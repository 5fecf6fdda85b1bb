"""``bifr launch``: the ROS 2 XML launch format (a documented subset), without ``launch``."""
