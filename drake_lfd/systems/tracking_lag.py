"""How far the diff IK's tool trails the pose it was given (the supervisor's rule 2b,
execution/supervision.py), on the controller's own model."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem, ValueProducer

from drake_lfd.robot.robot_model import TOOL_FRAME


def tracking_lag(X_WT_commanded, X_WT_target):
    """|p_WT_commanded - p_WT_target|, m: the tool position the joint command gives against the
    one the diff IK was asked for."""
    return float(np.linalg.norm(X_WT_commanded.translation() - X_WT_target.translation()))


class TrackingLag(LeafSystem):
    """`tracking_lag` of the tool pose at the diff IK's joint positions (forward kinematics of T)
    against the pose the diff IK solved for. Evaluated where it is read (the supervisor, every
    10 ms): it has no state and no events.

    Input ports:
      joint_positions (7): the diff IK's (its integrated command), rad.
      X_WT_target (abstract RigidTransform): the pose the diff IK solved for (its input).
    Output port:
      lag (1): m.
    """

    def __init__(self, robot_model):
        super().__init__()
        self._plant = robot_model
        self._T = robot_model.GetFrameByName(TOOL_FRAME)
        self._q = self.DeclareVectorInputPort("joint_positions", 7)
        self._target = self.DeclareAbstractInputPort("X_WT_target", AbstractValue.Make(RigidTransform()))
        self._plant_context = self.DeclareCacheEntry(
            "robot model context at the commanded positions",
            ValueProducer(allocate=lambda: AbstractValue.Make(robot_model.CreateDefaultContext()),
                          calc=self._calc_plant_context),
            prerequisites_of_calc={self._q.ticket()})
        self.DeclareVectorOutputPort("lag", 1, self._calc)

    def _calc_plant_context(self, context, value):
        self._plant.SetPositions(value.get_mutable_value(), self._q.Eval(context))

    def _calc(self, context, output):
        X_WT = self._plant.CalcRelativeTransform(self._plant_context.Eval(context), self._plant.world_frame(), self._T)
        output.SetAtIndex(0, tracking_lag(X_WT, self._target.Eval(context)))
