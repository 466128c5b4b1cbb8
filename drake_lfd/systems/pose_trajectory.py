"""A desired pose from a time-parametrized PiecewisePose (scripted motions, the teacher)."""

from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem


class PoseTrajectorySource(LeafSystem):
    """Outputs X_WT(t) of a PiecewisePose, held at its end after the last knot.

    Output ports:
      X_WT_desired (abstract RigidTransform): the desired tool pose in the world.
    """

    def __init__(self, trajectory):
        super().__init__()
        self._trajectory = trajectory
        self.DeclareAbstractOutputPort("X_WT_desired", lambda: AbstractValue.Make(RigidTransform()),
                                       self._calc_pose)

    def _calc_pose(self, context, output):
        t = min(context.get_time(), self._trajectory.end_time())
        output.set_value(self._trajectory.GetPose(t))
