"""Layer 1: the Panda's parameters, the rig (flange -> sensor -> tool) and the controller's robot model."""
