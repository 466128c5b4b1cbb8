"""The diff IK's tracking (execution/tracking.py) from forward kinematics on the controller's own
model: the supervisor's rule 2b reads it."""

from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem

from drake_lfd.execution.tracking import arm_at_speed, tracking_lag
from drake_lfd.robot.robot_model import TOOL_FRAME


class TrackingLag(LeafSystem):
    """`tracking_lag` of the tool pose at the diff IK's joint positions (forward kinematics of T)
    against the pose the diff IK solved for, and that lag while the arm is not `arm_at_speed` (a
    stall: a gap the IK leaves while it moves at its velocity limit is the plan, slowed; one it
    leaves standing still it would close at full speed once it finds a way).

    `lag` is computed where it is read (the run's logger). The stall's lag is sampled every
    `period` s (first at `offset`: a millisecond between the diff IK's solve and the supervisor's
    read, where neither of its inputs changes, so the sample equals the lag at the read; the
    kinematics then run in a millisecond of the controller's cycle that has no other Python step).
    Forced discrete updates sample it too.

    Input ports:
      joint_positions (7): the diff IK's (its integrated command), rad.
      X_WT_target (abstract RigidTransform): the pose the diff IK solved for (its input).
      panda.state_estimated (14): [q, v] of the arm.
    Output ports:
      lag (1): m.
      stalled_lag (1): the last sampled lag while the arm is not at speed (now), else 0, m.
    """

    def __init__(self, robot_model, period=0.01, offset=0.0):
        super().__init__()
        self._plant = robot_model
        self._T, self._W = robot_model.GetFrameByName(TOOL_FRAME), robot_model.world_frame()
        # A scratch context for the forward kinematics, overwritten at every use (the lag is a
        # function of the inputs alone): a cache entry holding a plant context cost three times
        # the kinematics in Python calls.
        self._scratch = robot_model.CreateDefaultContext()
        self._q = self.DeclareVectorInputPort("joint_positions", 7)
        self._target = self.DeclareAbstractInputPort("X_WT_target", AbstractValue.Make(RigidTransform()))
        self._state = self.DeclareVectorInputPort("panda.state_estimated", 14)
        self._sampled = self.DeclareDiscreteState(1)
        self.DeclarePeriodicDiscreteUpdateEvent(period, offset, self._sample)
        self.DeclareForcedDiscreteUpdateEvent(self._sample)
        self.DeclareVectorOutputPort("lag", 1, lambda context, output: output.SetAtIndex(0, self._lag(context)),
                                     prerequisites_of_calc={self._q.ticket(), self._target.ticket()})
        self.DeclareVectorOutputPort("stalled_lag", 1, self._calc_stalled)

    def _lag(self, context):
        self._plant.SetPositions(self._scratch, self._q.Eval(context))
        X_WT = self._plant.CalcRelativeTransform(self._scratch, self._W, self._T)
        return tracking_lag(X_WT.translation(), self._target.Eval(context).translation())

    def _sample(self, context, discrete_state):
        discrete_state.set_value(self._sampled, [self._lag(context)])

    def _calc_stalled(self, context, output):
        v = self._state.Eval(context)[7:]
        output.SetAtIndex(0, 0.0 if arm_at_speed(v) else context.get_discrete_state(self._sampled).GetAtIndex(0))
