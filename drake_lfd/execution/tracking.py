"""The diff IK's tracking, for the supervisor's rule 2b (execution/supervision.py): how far its
tool trails the pose it was given, and whether it stalled there. Pure numpy;
`systems.tracking_lag.TrackingLag` is its LeafSystem (the forward kinematics are Drake's)."""

import numpy as np

from drake_lfd.robot.panda_params import V_MAX

# The arm is at speed when a joint moves at least this fraction of its speed limit: the diff IK
# commands at most 0.9 of it, and a move it trails by design (a retry's fastest, 2.8 cm behind at
# 0.9 of the limit) runs there; a stalled IK's arm stands still (0.00 m/s in the wider draws'
# clamp 37).
AT_SPEED_FRACTION = 0.5


def tracking_lag(p_WT_commanded, p_WT_target):
    """|p_WT_commanded - p_WT_target|, m: the tool position the joint command gives against the
    one the diff IK was asked for, both (3,) in W."""
    return float(np.linalg.norm(np.asarray(p_WT_commanded) - np.asarray(p_WT_target)))


def stalled_lag(lag, v, at_speed_fraction=AT_SPEED_FRACTION):
    """The lag (m) when the arm (joint velocities v (7,), rad/s) is not at speed, else 0: a gap
    the IK leaves while it moves at its velocity limit is the plan, slowed; one it leaves standing
    still is a stall, which it would close at full speed once it finds a way."""
    return 0.0 if float(np.max(np.abs(np.asarray(v)[:7]) / V_MAX)) >= at_speed_fraction else lag
