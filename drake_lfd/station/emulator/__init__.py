"""The sim station behind the hardware station's LCM protocol (a stand-in for the robot)."""
