"""A pose trajectory through keyframes, stopping at each with a minimum-jerk profile.

Each segment blends position linearly and orientation by slerp with the minimum-jerk
timing s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5: zero velocity and acceleration at every
keyframe, no overshoot between them (a spline through the keyframes would dip below a
pressing height between two knots at that height). A segment may be warped (a hand's stroke
whose speed varies within it: demos/human_hand.warped), and a function of time may add small
offsets (the hand's tremor and press wander).
"""

import bisect

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix

from drake_lfd.execution.profiles import minimum_jerk
from drake_lfd.preprocess.orientation import rotation_matrix


class KeyframeTrajectory:
    """X(t) through (time, RigidTransform) keyframes, held before the first and after the last;
    warps: per segment, the warp amplitude of its minimum-jerk phase (None: none); offsets:
    t -> (dp_W (3,) m, drot_W (3,) rad rotation vector), added to the pose (None: none)."""

    def __init__(self, times, poses, warps=None, offsets=None):
        if len(times) != len(poses) or len(times) < 2 or np.any(np.diff(times) <= 0):
            raise ValueError("keyframe times must be increasing and match the poses")
        if warps is not None and (len(warps) != len(times) - 1 or np.any(np.abs(warps) >= 1.0)):
            raise ValueError("one warp per segment, each within (-1, 1)")
        self.times = [float(t) for t in times]
        self.poses = list(poses)
        self.warps = None if warps is None else [float(a) for a in warps]
        self.offsets = offsets
        self._quaternions = [X.rotation().ToQuaternion() for X in poses]

    def start_time(self):
        return self.times[0]

    def end_time(self):
        return self.times[-1]

    def GetPose(self, t):
        if t <= self.times[0]:
            return self.poses[0]
        if t >= self.times[-1]:
            return self.poses[-1]
        i = bisect.bisect_right(self.times, t) - 1
        tau = (t - self.times[i]) / (self.times[i + 1] - self.times[i])
        if self.warps is not None and self.warps[i]:
            tau += self.warps[i] * np.sin(2.0 * np.pi * tau) / (2.0 * np.pi)
        s = minimum_jerk(tau)
        p = (1 - s) * self.poses[i].translation() + s * self.poses[i + 1].translation()
        q = self._quaternions[i].slerp(s, self._quaternions[i + 1])
        X = RigidTransform(RotationMatrix(q), p)
        if self.offsets is None:
            return X
        dp, drot = self.offsets(t)
        return RigidTransform(RotationMatrix(rotation_matrix(drot, "rotvec")) @ X.rotation(), X.translation() + dp)
