"""The diff IK's tracking, for the supervisor's rule 2b (execution/supervision.py): how far its
tool trails the pose it was given, and whether it stalled there. Pure numpy;
`systems.tracking_lag.TrackingLag` is its LeafSystem (the forward kinematics are Drake's)."""

import math

from drake_lfd.robot.panda_params import V_MAX

# The arm is at speed when a joint moves at least this fraction of its speed limit: the diff IK
# commands at most 0.9 of it, and a move it trails by design (a retry's fastest, 2.8 cm behind at
# 0.9 of the limit) runs there; a stalled IK's arm stands still (0.00 m/s in the wider draws'
# clamp 37).
AT_SPEED_FRACTION = 0.5
_V_MAX = tuple(float(v) for v in V_MAX)


def tracking_lag(p_WT_commanded, p_WT_target):
    """|p_WT_commanded - p_WT_target|, m: the tool position the joint command gives against the
    one the diff IK was asked for, both (3,) in W."""
    return math.dist(p_WT_commanded, p_WT_target)


def arm_at_speed(v, at_speed_fraction=AT_SPEED_FRACTION):
    """A joint (velocities v (7,), rad/s) moves at least `at_speed_fraction` of its speed limit (in
    Python floats: it runs every 10 ms in the controller)."""
    return any(abs(speed) >= at_speed_fraction * limit for speed, limit in zip(list(v)[:7], _V_MAX))

