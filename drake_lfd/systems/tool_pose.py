"""The measured tool pose X_WT from the arm's joint positions, and the tool's spatial velocity
at its centre of mass from its joint velocities, on the controller's own model."""

from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.systems.framework import LeafSystem, ValueProducer

from drake_lfd.robot import rig
from drake_lfd.robot.robot_model import SENSOR_FRAME, TOOL_FRAME


class ToolPoseFromState(LeafSystem):
    """Forward kinematics of the scoop tool frame T (what franka_ros does for O_T_EE).

    The robot model's context lives in a cache entry of this system's context (one per Drake
    context, cloned with it), set to the estimated positions whenever the input changes.

    Input ports:
      panda.state_estimated (14): [q, v] of the arm.
    Output ports:
      X_WT_measured (abstract RigidTransform): the tool pose in the world (= base) frame.
      V_WGcm_measured (6): the tool's spatial velocity at its centre of mass Gcm (rig.p_SGcm_S,
        fixed in the sensor frame S) in W, [w_WS rad/s, v_WGcm m/s]: J(q) v.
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
        self._S = robot_model.GetFrameByName(SENSOR_FRAME)
        self.DeclareVectorOutputPort("V_WGcm_measured", 6, self._calc_com_velocity)

    def _calc_plant_context(self, context, value):
        self._plant.SetPositions(value.get_mutable_value(), self._state.Eval(context)[:7])

    def _calc_com_velocity(self, context, output):
        plant = self._plant
        J = plant.CalcJacobianSpatialVelocity(self._plant_context.Eval(context), JacobianWrtVariable.kV,
                                              self._S, rig.p_SGcm_S, plant.world_frame(), plant.world_frame())
        output.SetFromVector(J @ self._state.Eval(context)[7:])

    def _calc(self, context, output):
        plant_context = self._plant_context.Eval(context)
        output.set_value(self._plant.CalcRelativeTransform(plant_context, self._plant.world_frame(), self._T))
