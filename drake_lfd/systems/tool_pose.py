"""The measured tool pose X_WT from the arm's joint positions, and the tool's spatial velocity
at its centre of mass from its joint velocities, on the controller's own model."""

from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.systems.framework import LeafSystem

from drake_lfd.robot import rig
from drake_lfd.robot.robot_model import SENSOR_FRAME, TOOL_FRAME


class ToolPoseFromState(LeafSystem):
    """Forward kinematics of the scoop tool frame T (what franka_ros does for O_T_EE).

    Each output sets a scratch robot-model context to the estimated positions and reads the
    kinematics from it (the outputs are functions of the input alone; Drake caches them per
    context). A cache entry holding a plant context cost four times the kinematics in Python
    calls, on every millisecond that reads the pose or the velocity (benchmarks/closed_loop.py).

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
        self._T, self._S, self._W = (robot_model.GetFrameByName(TOOL_FRAME), robot_model.GetFrameByName(SENSOR_FRAME),
                                     robot_model.world_frame())
        self._scratch = robot_model.CreateDefaultContext()
        self._state = self.DeclareVectorInputPort("panda.state_estimated", 14)
        self.DeclareAbstractOutputPort("X_WT_measured", lambda: AbstractValue.Make(RigidTransform()),
                                       self._calc)
        self.DeclareVectorOutputPort("V_WGcm_measured", 6, self._calc_com_velocity)

    def _calc_com_velocity(self, context, output):
        state = self._state.Eval(context)
        self._plant.SetPositions(self._scratch, state[:7])
        J = self._plant.CalcJacobianSpatialVelocity(self._scratch, JacobianWrtVariable.kV, self._S, rig.p_SGcm_S,
                                                    self._W, self._W)
        output.SetFromVector(J @ state[7:])

    def _calc(self, context, output):
        self._plant.SetPositions(self._scratch, self._state.Eval(context)[:7])
        output.set_value(self._plant.CalcRelativeTransform(self._scratch, self._W, self._T))
