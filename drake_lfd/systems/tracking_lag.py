"""How far the diff IK's tool trails the pose it was given, and whether it stalled there (the
supervisor's rule 2b, execution/supervision.py), on the controller's own model."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem, ValueProducer

from drake_lfd.robot.panda_params import V_MAX
from drake_lfd.robot.robot_model import TOOL_FRAME

# The arm is at speed when a joint moves at least this fraction of its speed limit: the diff IK
# commands at most 0.9 of it, and a move it trails by design (a retry's fastest, 2.8 cm behind at
# 0.9 of the limit) runs there; a stuck IK's arm stands still (0.00 m/s in the wider draws'
# clamp 37).
AT_SPEED_FRACTION = 0.5


def tracking_lag(X_WT_commanded, X_WT_target):
    """|p_WT_commanded - p_WT_target|, m: the tool position the joint command gives against the
    one the diff IK was asked for."""
    return float(np.linalg.norm(X_WT_commanded.translation() - X_WT_target.translation()))


def stalled_lag(lag, v, at_speed_fraction=AT_SPEED_FRACTION):
    """The lag (m) when the arm (joint velocities v (7,), rad/s) is not at speed, else 0: a gap
    the IK leaves while it moves at its velocity limit is the plan, slowed; one it leaves standing
    still is a stall, which it would close at full speed once it finds a way."""
    return 0.0 if float(np.max(np.abs(np.asarray(v)[:7]) / V_MAX)) >= at_speed_fraction else lag


class TrackingLag(LeafSystem):
    """`tracking_lag` of the tool pose at the diff IK's joint positions (forward kinematics of T)
    against the pose the diff IK solved for, and its `stalled_lag`. Evaluated where it is read
    (the supervisor, every 10 ms; the run's logger): it has no state and no events.

    Input ports:
      joint_positions (7): the diff IK's (its integrated command), rad.
      X_WT_target (abstract RigidTransform): the pose the diff IK solved for (its input).
      panda.state_estimated (14): [q, v] of the arm.
    Output ports:
      lag (1): m.
      stalled_lag (1): the lag while the arm is not at speed, else 0, m.
    """

    def __init__(self, robot_model):
        super().__init__()
        self._plant = robot_model
        self._T = robot_model.GetFrameByName(TOOL_FRAME)
        self._q = self.DeclareVectorInputPort("joint_positions", 7)
        self._target = self.DeclareAbstractInputPort("X_WT_target", AbstractValue.Make(RigidTransform()))
        self._state = self.DeclareVectorInputPort("panda.state_estimated", 14)
        self._plant_context = self.DeclareCacheEntry(
            "robot model context at the commanded positions",
            ValueProducer(allocate=lambda: AbstractValue.Make(robot_model.CreateDefaultContext()),
                          calc=self._calc_plant_context),
            prerequisites_of_calc={self._q.ticket()})
        self.DeclareVectorOutputPort("lag", 1, self._calc,
                                     prerequisites_of_calc={self._q.ticket(), self._target.ticket()})
        self.DeclareVectorOutputPort("stalled_lag", 1, self._calc_stalled)

    def _calc_plant_context(self, context, value):
        self._plant.SetPositions(value.get_mutable_value(), self._q.Eval(context))

    def _lag(self, context):
        X_WT = self._plant.CalcRelativeTransform(self._plant_context.Eval(context), self._plant.world_frame(), self._T)
        return tracking_lag(X_WT, self._target.Eval(context))

    def _calc(self, context, output):
        output.SetAtIndex(0, self._lag(context))

    def _calc_stalled(self, context, output):
        output.SetAtIndex(0, stalled_lag(self.GetOutputPort("lag").Eval(context)[0], self._state.Eval(context)[7:]))
