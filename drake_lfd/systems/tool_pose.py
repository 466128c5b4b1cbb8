"""The measured tool pose X_WT from the arm's joint positions, on the controller's own model."""

from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem, ValueProducer

from drake_lfd.robot.robot_model import TOOL_FRAME


class ToolPoseFromState(LeafSystem):
    """Forward kinematics of the scoop tool frame T (what franka_ros does for O_T_EE).

    The robot model's context lives in a cache entry of this system's context (one per Drake
    context, cloned with it), set to the estimated positions whenever the input changes.

    Input ports:
      panda.state_estimated (14): [q, v] of the arm.
    Output ports:
      X_WT_measured (abstract RigidTransform): the tool pose in the world (= base) frame.
    """

    def __init__(self, robot_model):
        super().__init__()
        self.robot_model = robot_model
        self._plant = robot_model
        self._T = robot_model.GetFrameByName(TOOL_FRAME)
        self._state = self.DeclareVectorInputPort("panda.state_estimated", 14)
        self._plant_context = self.DeclareCacheEntry(
            "robot model context at the estimated positions",
            ValueProducer(allocate=lambda: AbstractValue.Make(robot_model.CreateDefaultContext()),
                          calc=self._calc_plant_context),
            prerequisites_of_calc={self._state.ticket()})
        self.DeclareAbstractOutputPort("X_WT_measured", lambda: AbstractValue.Make(RigidTransform()),
                                       self._calc)

    def _calc_plant_context(self, context, value):
        self._plant.SetPositions(value.get_mutable_value(), self._state.Eval(context)[:7])

    def _calc(self, context, output):
        plant_context = self._plant_context.Eval(context)
        output.set_value(self._plant.CalcRelativeTransform(plant_context, self._plant.world_frame(), self._T))
