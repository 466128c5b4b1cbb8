"""A pose trajectory through keyframes, stopping at each with a minimum-jerk profile.

Each segment blends position linearly and orientation by slerp with the minimum-jerk
timing s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5: zero velocity and acceleration at every
keyframe, no overshoot between them (a spline through the keyframes would dip below a
pressing height between two knots at that height).
"""

import bisect

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix

from drake_lfd.execution.profiles import minimum_jerk


class KeyframeTrajectory:
    """X(t) through (time, RigidTransform) keyframes, held before the first and after the last."""

    def __init__(self, times, poses):
        if len(times) != len(poses) or len(times) < 2 or np.any(np.diff(times) <= 0):
            raise ValueError("keyframe times must be increasing and match the poses")
        self.times = [float(t) for t in times]
        self.poses = list(poses)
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
        s = minimum_jerk((t - self.times[i]) / (self.times[i + 1] - self.times[i]))
        p = (1 - s) * self.poses[i].translation() + s * self.poses[i + 1].translation()
        q = self._quaternions[i].slerp(s, self._quaternions[i + 1])
        return RigidTransform(RotationMatrix(q), p)
