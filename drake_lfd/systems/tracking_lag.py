"""The diff IK's tracking (execution/tracking.py) from forward kinematics on the controller's own
model: the supervisor's rule 2b reads it."""

from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem, ValueProducer

from drake_lfd.execution.tracking import stalled_lag, tracking_lag
from drake_lfd.robot.robot_model import TOOL_FRAME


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
        return tracking_lag(X_WT.translation(), self._target.Eval(context).translation())

    def _calc(self, context, output):
        output.SetAtIndex(0, self._lag(context))

    def _calc_stalled(self, context, output):
        output.SetAtIndex(0, stalled_lag(self.GetOutputPort("lag").Eval(context)[0], self._state.Eval(context)[7:]))
