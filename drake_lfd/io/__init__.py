"""Layer 2: the edges (bags, skill files, logs). ROS conventions are converted here only."""
