"""The Panda + Schunk Gamma + Soft Scoop Gripper, added to a MultibodyPlant from `models/`.

Used twice: by the simulated station (fingers actuated) and as the controller's own model
(fingers welded open), which is what the controller uses for gravity compensation and
differential IK: it knows the robot, never the environment.
"""

from dataclasses import dataclass

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant

from drake_lfd.paths import MODELS_DIR
from drake_lfd.robot import rig

PANDA_SDF = MODELS_DIR / "panda" / "panda_arm.sdf"
SENSOR_SDF = MODELS_DIR / "ft_sensor" / "schunk_gamma.sdf"
GRIPPER_SDF = MODELS_DIR / "scoop_gripper" / "scoop_gripper.sdf"

FLANGE_BODY = "panda_link8"
SENSOR_FRAME = "ft_sensor_frame"
TOOL_FRAME = "scoop_tip"
FINGER_JOINT = "scoop_finger_joint"
# The sensor sits on a 60 deg wedge adapter (20 mm thick at its centre) on the flange, so
# that the blade is near horizontal while the flange points 60 deg down: it keeps the arm
# 0.33 rad or more inside every joint limit over the whole slide (a straight mount folds
# joint 4 onto its limit at the stack's near edge). The adapter is inboard of the sensor:
# its mass would change the arm's gravity load only, identically in plant and controller.
X_F_SensorBase = RigidTransform(RotationMatrix.MakeYRotation(rig.ADAPTER_ANGLE), [0.0, 0.0, 0.02])
# Finger joint angle, rad, for command 0 (open) and 1 (closed): see scoop_gripper.sdf.
FINGER_OPEN = 0.60
FINGER_CLOSED = -0.75

# Ready to approach the stack: scoop tip at (0.40, 0, 0.48) m in the base frame, blade
# pitched 9 deg tip-down, heading +x (IK solution nearest Franka's ready pose; every joint
# 0.40 rad or more inside its limits). tests/station/test_robot_model.py checks it.
Q_SCOOP_READY = np.array([0.2651, -1.3612, -0.1024, -2.6612, -0.1811, 1.6610, 0.2091])
p_W_TipReady = np.array([0.40, 0.0, 0.48])


@dataclass(frozen=True)
class RobotInstances:
    panda: object
    sensor: object
    gripper: object
    sensor_weld: object  # the WeldJoint between sensor (parent) and gripper (child)


def add_robot(plant: MultibodyPlant, fingers_welded_open=False) -> RobotInstances:
    """Adds the arm welded to the world at its base, the sensor and the gripper.

    fingers_welded_open: replace the finger joint by a weld at the open angle (the
    controller's model; the real controller does not model the fingers' motion).
    """
    parser = Parser(plant)
    parser.SetAutoRenaming(False)
    panda = parser.AddModels(str(PANDA_SDF))[0]
    sensor = parser.AddModels(str(SENSOR_SDF))[0]
    gripper = parser.AddModels(str(GRIPPER_SDF))[0]
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("panda_link0", panda))
    plant.WeldFrames(plant.GetFrameByName(FLANGE_BODY, panda),
                     plant.GetFrameByName("ft_sensor_body", sensor), X_F_SensorBase)
    sensor_weld = plant.WeldFrames(plant.GetFrameByName(SENSOR_FRAME, sensor),
                                   plant.GetFrameByName("scoop_base", gripper))
    if fingers_welded_open:
        joint = plant.GetJointByName(FINGER_JOINT, gripper)
        actuator = plant.GetJointActuatorByName(FINGER_JOINT, gripper)
        plant.RemoveJointActuator(actuator)
        plant.RemoveJoint(joint)
        X_BaseFingers = RigidTransform(RotationMatrix.MakeYRotation(FINGER_OPEN), [0.035, 0.0, 0.03])
        plant.WeldFrames(plant.GetFrameByName("scoop_base", gripper),
                         plant.GetFrameByName("scoop_fingers", gripper), X_BaseFingers)
    return RobotInstances(panda, sensor, gripper, sensor_weld)


def make_controller_plant() -> MultibodyPlant:
    """The controller's own continuous model: arm + sensor + gripper (fingers welded open)."""
    plant = MultibodyPlant(time_step=0.0)
    add_robot(plant, fingers_welded_open=True)
    plant.Finalize()
    return plant


def finger_angle(command):
    """Finger joint angle for a closure command in [0, 1] (clamped)."""
    c = float(np.clip(command, 0.0, 1.0))
    return FINGER_OPEN + c * (FINGER_CLOSED - FINGER_OPEN)


def solve_tool_pose(p_WT, pitch_deg, q_guess=Q_SCOOP_READY):
    """Joint positions placing the tool frame T at p_WT, blade heading +x_W pitched
    `pitch_deg` tip-down, nearest `q_guess` (Drake's InverseKinematics on the robot model)."""
    return solve_tool_transform(RigidTransform(RotationMatrix.MakeYRotation(np.radians(pitch_deg)), p_WT), q_guess)


def solve_tool_transform(X_WT, q_guess=Q_SCOOP_READY):
    """Joint positions placing the tool frame T at X_WT (a RigidTransform), nearest `q_guess`
    (Drake's InverseKinematics on the robot model); ValueError if none does."""
    from pydrake.multibody.inverse_kinematics import InverseKinematics
    from pydrake.solvers import Solve

    plant = make_controller_plant()
    ik = InverseKinematics(plant)
    T = plant.GetFrameByName(TOOL_FRAME)
    p_WT = X_WT.translation()
    ik.AddPositionConstraint(T, [0, 0, 0], plant.world_frame(), p_WT, p_WT)
    ik.AddOrientationConstraint(T, RotationMatrix(), plant.world_frame(), X_WT.rotation(), 0.0)
    ik.prog().AddQuadraticErrorCost(np.eye(7), q_guess, ik.q())
    ik.prog().SetInitialGuess(ik.q(), q_guess)
    result = Solve(ik.prog())
    if not result.is_success():
        raise ValueError(f"no joint configuration puts the tool at {p_WT} with R_WT\n{X_WT.rotation().matrix()}")
    return result.GetSolution(ik.q())


def flange_poses(q):
    """(N, 7) joint positions -> p_BF (N, 3), quat_BF (N, 4) (w, x, y, z, w >= 0) of panda_link8."""
    plant = make_controller_plant()
    context = plant.CreateDefaultContext()
    base, flange = plant.GetFrameByName("panda_link0"), plant.GetFrameByName(FLANGE_BODY)
    p, quat = np.empty((len(q), 3)), np.empty((len(q), 4))
    for i, q_i in enumerate(q):
        plant.SetPositions(context, q_i)
        X_BF = plant.CalcRelativeTransform(context, base, flange)
        p[i] = X_BF.translation()
        quat[i] = X_BF.rotation().ToQuaternion().wxyz()
    quat *= np.where(quat[:, :1] < 0.0, -1.0, 1.0)
    return p, quat
