"""The tool's inertial load on the sensor: an arm swinging the scoop in free space (real plant,
noise-free sensor). With the weight tared, what remains of the reading is the tool's inertia;
`tool_load_wrench_S` with the tool's centre-of-mass acceleration removes it, from Drake's own
accelerations and from the offline estimate on the recorded poses alike."""

from types import SimpleNamespace

import numpy as np
import pytest
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import TrajectorySource
from pydrake.trajectories import PiecewisePolynomial
from scipy.spatial.transform import Rotation

from drake_lfd.execution.wrench_features import OnlineWrenchFeatures
from drake_lfd.preprocess.frames import tool_load_wrench_S
from drake_lfd.preprocess.tool_acceleration import tool_accelerations
from drake_lfd.robot import rig
from drake_lfd.robot.robot_model import FLANGE_BODY, Q_SCOOP_READY, SENSOR_FRAME, make_controller_plant
from drake_lfd.station.sim.station import build_sim_station

from .conftest import quiet_scenario

PERIOD = 0.01


def swing(seconds):
    """Joint positions swinging the base and the elbow (the tool's centre moves ~1 m/s^2)."""
    t = np.arange(0.0, seconds + 0.5, 0.02)
    q = np.tile(np.asarray(Q_SCOOP_READY, dtype=float), (len(t), 1))
    ramp = np.minimum(t / 0.5, 1.0)
    q[:, 0] += 0.15 * ramp * np.sin(2 * np.pi * 0.8 * t)
    q[:, 3] += 0.12 * ramp * np.sin(2 * np.pi * 1.1 * t)
    return PiecewisePolynomial.CubicWithContinuousSecondDerivatives(t, q.T, np.zeros(7), np.zeros(7))


def record(seconds=2.5):
    """Every PERIOD: the sensor's reading, R_WS, the flange pose, the tool's centre-of-mass
    acceleration a_WGcm_W and angular acceleration alpha_WS_W from the plant's body
    accelerations, and the arm's state."""
    builder = DiagramBuilder()
    station = builder.AddNamedSystem("station", build_sim_station(quiet_scenario("")))
    source = builder.AddSystem(TrajectorySource(swing(seconds)))
    builder.Connect(source.get_output_port(), station.GetInputPort("panda.position"))
    builder.ExportInput(station.GetInputPort("gripper.command"), "gripper")
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    diagram.GetInputPort("gripper").FixValue(context, [0.0])
    plant = station.GetSubsystemByName("plant")
    S, F = plant.GetFrameByName(SENSOR_FRAME), plant.GetBodyByName(FLANGE_BODY).body_frame()
    tool = [plant.GetBodyByName("scoop_base"), plant.GetBodyByName("scoop_fingers")]
    rows = []
    for t in np.arange(0.5, seconds, PERIOD):
        simulator.AdvanceTo(t)
        pc = plant.GetMyContextFromRoot(context)
        accelerations = plant.get_body_spatial_accelerations_output_port().Eval(pc)
        a, mass = np.zeros(3), 0.0
        for body in tool:
            X_WB = plant.EvalBodyPoseInWorld(pc, body)
            w_WB = plant.EvalBodySpatialVelocityInWorld(pc, body).rotational()
            p_BoBcm_W = X_WB.rotation() @ body.CalcCenterOfMassInBodyFrame(pc)
            a += body.default_mass() * accelerations[int(body.index())].Shift(p_BoBcm_W, w_WB).translational()
            mass += body.default_mass()
        X_WF = plant.CalcRelativeTransform(pc, plant.world_frame(), F)
        R_WS = plant.CalcRelativeRotationMatrix(pc, plant.world_frame(), S).matrix()
        alpha = accelerations[int(tool[0].index())].rotational()
        station_context = station.GetMyContextFromRoot(context)
        reading = station.GetOutputPort("ft_sensor.wrench").Eval(station_context)
        state = station.GetOutputPort("panda.state_estimated").Eval(station_context)
        rows.append((t, np.array(reading), R_WS, X_WF.translation(), X_WF.rotation().ToQuaternion().wxyz(), a / mass,
                     np.array(alpha), np.array(state)))
    return [np.array(column) for column in zip(*rows)]


@pytest.fixture(scope="module")
def swung():
    return record()


def test_the_inertial_load_is_what_the_tared_reading_keeps_in_free_space(swung):
    t, reading, R_WS, p_WF, quat_WF, a_WGcm, alpha_WS, _ = swung
    R = Rotation.from_matrix(R_WS)
    tared = reading - tool_load_wrench_S(R, rig.TOOL_MASS, rig.p_SGcm_S)
    force, torque = np.abs(tared[:, :3]).max(), np.abs(tared[:, 3:]).max()
    assert force > 0.3, "the swing should load the sensor with the tool's inertia"

    def residual(a, alpha, rows=slice(None)):
        left = reading - tool_load_wrench_S(R, rig.TOOL_MASS, rig.p_SGcm_S, 9.81, a, alpha, rig.I_SGcm_S)
        return np.abs(left[rows, :3]).max() / force, np.abs(left[rows, 3:]).max() / torque

    # Drake's accelerations: what is left is the sensor's 1 ms sampling and the gyroscopic term.
    exact_force, exact_torque = residual(a_WGcm, alpha_WS)
    assert exact_force < 0.01 and exact_torque < 0.05
    # The offline estimate from the recorded flange poses at 100 Hz (low-passed at 10 Hz), away
    # from the zero-phase filter's ends.
    p_FGcm_F = rig.X_FS[:3, :3] @ rig.p_SGcm_S + rig.X_FS[:3, 3]
    a_estimated, alpha_estimated = tool_accelerations(t, p_WF, quat_WF, p_FGcm_F, t, cutoff_hz=10.0)
    inner = slice(10, -10)
    estimated_force, estimated_torque = residual(a_estimated, alpha_estimated, inner)
    assert estimated_force < 0.1 and estimated_torque < 0.15
    print(f"inertial load up to {force:.3f} N, {torque:.4f} N*m; left with Drake's accelerations "
          f"{exact_force:.1%}, {exact_torque:.1%}; with the offline estimate {estimated_force:.1%}, "
          f"{estimated_torque:.1%}")


def test_the_switchers_online_estimate_removes_most_of_the_inertial_load(swung):
    # The controller's own estimate: J(q) v on its robot model, differenced over the switcher's
    # 10 ms step (as build_controller wires it), then OnlineWrenchFeatures' tare.
    t, reading, R_WS, _, _, _, _, state = swung
    plant = make_controller_plant()
    context = plant.CreateDefaultContext()
    S = plant.GetFrameByName(SENSOR_FRAME)
    V = []
    for x in state:
        plant.SetPositions(context, x[:7])
        J = plant.CalcJacobianSpatialVelocity(context, JacobianWrtVariable.kV, S, rig.p_SGcm_S,
                                              plant.world_frame(), plant.world_frame())
        V.append(J @ x[7:])
    A = np.diff(np.array(V), axis=0) / PERIOD
    skill = SimpleNamespace(X_ST=rig.X_ST, features=None, preprocessing=SimpleNamespace(
        cutoff_hz=10.0, order=2, wrench_scale_vector=np.ones(6), tool_inertia_compensated=True))
    online = OnlineWrenchFeatures(skill, 100.0)
    plain = OnlineWrenchFeatures(skill, 100.0, tare_tool_weight=True)
    plain.compensates_inertia = False
    compensated = np.array([online.tool_wrench(f, R, a) for f, R, a in zip(reading[1:], R_WS[1:], A)])
    tared = np.array([plain.tool_wrench(f, R) for f, R in zip(reading[1:], R_WS[1:])])
    # The backward difference lags by half a step: most, not all, of the load goes.
    left = [np.abs(compensated[:, part]).max() / np.abs(tared[:, part]).max() for part in (slice(0, 3), slice(3, 6))]
    print(f"online estimate leaves {left[0]:.1%} of the force, {left[1]:.1%} of the torque")
    assert max(left) < 0.3
