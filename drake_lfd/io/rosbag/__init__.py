"""ROS bags (ROS1, ROS2 sqlite3/MCAP) read and written with rosbags: topics, messages, checks, info."""
