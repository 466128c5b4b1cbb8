"""The measured tool pose X_WT from the arm's joint positions, on the controller's own model."""

from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem

from drake_lfd.robot.robot_model import TOOL_FRAME


class ToolPoseFromState(LeafSystem):
    """Forward kinematics of the scoop tool frame T (what franka_ros does for O_T_EE).

    Input ports:
      panda.state_estimated (14): [q, v] of the arm.
    Output ports:
      X_WT_measured (abstract RigidTransform): the tool pose in the world (= base) frame.
    """

    def __init__(self, robot_model):
        super().__init__()
        self.robot_model = robot_model
        self._plant = robot_model
        self._plant_context = robot_model.CreateDefaultContext()
        self._T = robot_model.GetFrameByName(TOOL_FRAME)
        self._state = self.DeclareVectorInputPort("panda.state_estimated", 14)
        self.DeclareAbstractOutputPort("X_WT_measured", lambda: AbstractValue.Make(RigidTransform()),
                                       self._calc)

    def _calc(self, context, output):
        self._plant.SetPositions(self._plant_context, self._state.Eval(context)[:7])
        output.set_value(self._plant.CalcRelativeTransform(self._plant_context, self._plant.world_frame(), self._T))
