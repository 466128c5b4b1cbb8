"""The hardware station: the station contract over LCM (Panda driver, F/T sensor, gripper), limits, watchdog."""
