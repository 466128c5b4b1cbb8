"""models/panda/panda_arm.sdf, parsed by Drake, against the published parameters.

The independent side is drake_lfd.robot.panda_params: the modified-DH product and
textbook Jacobian formulas in numpy (mass matrix, gravity torques), never Drake.
"""

import numpy as np
import pytest
from pydrake.geometry import Box
from pydrake.math import RigidTransform
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph, CoulombFriction, MultibodyPlant
from pydrake.multibody.tree import RevoluteJoint
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from drake_lfd.errors import ConfigError
from drake_lfd.paths import MODELS_DIR
from drake_lfd.robot import panda_params as P

PANDA_SDF = MODELS_DIR / "panda" / "panda_arm.sdf"
N_RANDOM = 50


def _add_welded_panda(plant):
    instance = Parser(plant).AddModels(str(PANDA_SDF))[0]
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("panda_link0", instance))
    plant.Finalize()
    return instance


@pytest.fixture(scope="module")
def plant():
    plant = MultibodyPlant(time_step=0.0)
    _add_welded_panda(plant)
    return plant


@pytest.fixture(scope="module")
def random_qs():
    rng = np.random.default_rng(20261213)
    return rng.uniform(P.Q_MIN, P.Q_MAX, size=(N_RANDOM, 7))


def _rotation_angle(R):
    return np.arccos(np.clip((np.trace(R) - 1.0) / 2.0, -1.0, 1.0))


def _numpy_jacobians(q):
    """Per moving link i = 1..7: (p_BCi, R_BLi, Jv_i (3,7) of the COM, Jw_i (3,7)), from DH."""
    X_BL = P.dh_link_poses(q)[:7]
    axes = X_BL[:, :3, 2]
    origins = X_BL[:, :3, 3]
    links = []
    for i in range(7):
        p_BC = X_BL[i, :3, :3] @ P.LINK_COMS[i + 1] + origins[i]
        Jv = np.zeros((3, 7))
        Jw = np.zeros((3, 7))
        for j in range(i + 1):
            Jv[:, j] = np.cross(axes[j], p_BC - origins[j])
            Jw[:, j] = axes[j]
        links.append((p_BC, X_BL[i, :3, :3], Jv, Jw))
    return links


def numpy_mass_matrix(q):
    M = np.zeros((7, 7))
    for i, (_, R_BL, Jv, Jw) in enumerate(_numpy_jacobians(q)):
        I_B = R_BL @ P.inertia_matrix(i + 1) @ R_BL.T
        M += P.LINK_MASSES[i + 1] * Jv.T @ Jv + Jw.T @ I_B @ Jw
    return M


def numpy_gravity_forces(q, g_B):
    """tau_g = sum_i m_i Jv_iᵀ g: the generalized force of gravity (minus the holding torque)."""
    return sum(P.LINK_MASSES[i + 1] * Jv.T @ g_B
               for i, (_, _, Jv, _) in enumerate(_numpy_jacobians(q)))


def test_model_parses_with_the_published_names(plant):
    joints = [plant.GetJointByName(name) for name in P.JOINT_NAMES]
    assert plant.num_positions() == 7 and plant.num_velocities() == 7
    assert plant.num_actuators() == 7
    assert all(isinstance(j, RevoluteJoint) for j in joints)
    assert [j.position_start() for j in joints] == list(range(7))
    for i, joint in enumerate(joints):
        assert joint.parent_body().name() == P.LINK_NAMES[i]
        assert joint.child_body().name() == P.LINK_NAMES[i + 1]
        np.testing.assert_array_equal(joint.revolute_axis(), [0.0, 0.0, 1.0])
    assert plant.GetJointByName("panda_joint8").type_name() == "weld"


def test_forward_kinematics_matches_the_dh_product(plant, random_qs):
    context = plant.CreateDefaultContext()
    base = plant.GetFrameByName("panda_link0")
    flange = plant.GetFrameByName("panda_link8")
    for q in np.vstack([np.zeros(7), P.Q_READY, random_qs]):
        plant.SetPositions(context, q)
        X_BF = plant.CalcRelativeTransform(context, base, flange).GetAsMatrix4()
        X_BF_dh = P.dh_forward_kinematics(q)
        assert np.linalg.norm(X_BF[:3, 3] - X_BF_dh[:3, 3]) <= 1e-6
        assert _rotation_angle(X_BF[:3, :3].T @ X_BF_dh[:3, :3]) <= 1e-6


def test_every_link_frame_matches_its_dh_frame(plant, random_qs):
    context = plant.CreateDefaultContext()
    base = plant.GetFrameByName("panda_link0")
    q = random_qs[0]
    plant.SetPositions(context, q)
    for name, X_BL_dh in zip(P.LINK_NAMES[1:], P.dh_link_poses(q)):
        X_BL = plant.CalcRelativeTransform(context, base, plant.GetFrameByName(name))
        np.testing.assert_allclose(X_BL.GetAsMatrix4(), X_BL_dh, atol=1e-9)


def test_flange_at_zero_and_ready_pose_closed_form():
    # q = 0: arm straight up; flange at x = a4 + a5 + a7, z = d1 + d3 + d5 - d7 (pointing down).
    X_BF = P.dh_forward_kinematics(np.zeros(7))
    np.testing.assert_allclose(X_BF[:3, 3], [0.088, 0.0, 0.333 + 0.316 + 0.384 - 0.107], atol=1e-12)
    np.testing.assert_allclose(X_BF[:3, 2], [0.0, 0.0, -1.0], atol=1e-12)
    # The ready pose keeps the flange pointing straight down, in front of the base.
    X_BF = P.dh_forward_kinematics(P.Q_READY)
    np.testing.assert_allclose(X_BF[:3, 2], [0.0, 0.0, -1.0], atol=1e-12)
    assert X_BF[0, 3] > 0.25 and X_BF[2, 3] > 0.3


def test_dh_forward_kinematics_rejects_a_wrong_shape():
    with pytest.raises(ConfigError, match="expected 7"):
        P.dh_forward_kinematics(np.zeros(6))


def test_joint_limits_equal_the_datasheet(plant):
    np.testing.assert_array_equal(plant.GetPositionLowerLimits(), P.Q_MIN)
    np.testing.assert_array_equal(plant.GetPositionUpperLimits(), P.Q_MAX)
    np.testing.assert_array_equal(plant.GetVelocityUpperLimits(), P.V_MAX)
    np.testing.assert_array_equal(plant.GetVelocityLowerLimits(), -P.V_MAX)
    for name, effort in zip(P.JOINT_NAMES, P.EFFORT_MAX):
        actuator = plant.GetJointActuatorByName(name)
        assert actuator.joint().name() == name
        assert actuator.effort_limit() == effort
    assert np.all(P.Q_MIN < P.Q_READY) and np.all(P.Q_READY < P.Q_MAX)


def test_masses_and_inertias_equal_the_published_values(plant):
    context = plant.CreateDefaultContext()
    assert plant.CalcTotalMass(context) == pytest.approx(P.LINK_MASSES.sum(), abs=1e-12)
    assert P.LINK_MASSES.sum() == pytest.approx(16.691901, abs=1e-9)
    for i, name in enumerate(P.LINK_NAMES[:8]):
        M_LLo_L = plant.GetBodyByName(name).default_spatial_inertia()
        assert M_LLo_L.get_mass() == pytest.approx(P.LINK_MASSES[i], abs=1e-12)
        np.testing.assert_allclose(M_LLo_L.get_com(), P.LINK_COMS[i], atol=1e-12)
        I_Lcm = M_LLo_L.Shift(M_LLo_L.get_com()).CalcRotationalInertia().CopyToFullMatrix3()
        np.testing.assert_allclose(I_Lcm, P.inertia_matrix(i), atol=1e-12)
        assert M_LLo_L.IsPhysicallyValid()
    assert plant.GetBodyByName("panda_link8").default_mass() == 0.0


def test_mass_matrix_is_positive_definite_and_matches_numpy(plant, random_qs):
    context = plant.CreateDefaultContext()
    for q in random_qs[:10]:
        plant.SetPositions(context, q)
        M = plant.CalcMassMatrix(context)
        assert np.linalg.eigvalsh(M).min() > 0.0
        np.testing.assert_allclose(M, numpy_mass_matrix(q), atol=1e-10)


def test_gravity_at_zero_pose_closed_form(plant):
    # q = 0: joint 2 turns about +y_B through (0, 0, d1). Gravity -g z_B on the COM of each
    # link it carries (links 2..7) at x_i in the base frame: holding torque -g sum m_i x_i.
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, np.zeros(7))
    g = -plant.gravity_field().gravity_vector()[2]
    tau_hold = -plant.CalcGravityGeneralizedForces(context)
    X_BL = P.dh_link_poses(np.zeros(7))
    x_coms = [(X_BL[i][:3, :3] @ P.LINK_COMS[i + 1] + X_BL[i][:3, 3])[0] for i in range(1, 7)]
    expected = -g * np.dot(P.LINK_MASSES[2:], x_coms)
    assert tau_hold[1] == pytest.approx(expected, abs=1e-9)
    assert abs(expected) > 1.0  # the arm's COM is well in front of joint 2: a real load.


def test_gravity_torques_match_numpy_and_fit_the_actuators(plant, random_qs):
    context = plant.CreateDefaultContext()
    g_B = plant.gravity_field().gravity_vector()
    for q in np.vstack([P.Q_READY, random_qs[:10]]):
        plant.SetPositions(context, q)
        tau_g = plant.CalcGravityGeneralizedForces(context)
        np.testing.assert_allclose(tau_g, numpy_gravity_forces(q, g_B), atol=1e-9)
    plant.SetPositions(context, P.Q_READY)
    tau_hold = -plant.CalcGravityGeneralizedForces(context)
    assert np.all(np.isfinite(tau_hold))
    assert np.all(np.abs(tau_hold) < 0.5 * P.EFFORT_MAX)
    assert np.abs(tau_hold[1]) > 1.0  # the shoulder carries the arm's weight.


def test_arm_never_collides_with_itself_but_has_collision_geometry():
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, time_step=0.001)
    _add_welded_panda(plant)
    inspector = scene_graph.model_inspector()
    geometry_ids = []
    for name in P.LINK_NAMES[:8]:
        ids = plant.GetCollisionGeometriesForBody(plant.GetBodyByName(name))
        assert ids, f"{name} has no collision geometry"
        geometry_ids += ids
    for k, a in enumerate(geometry_ids):
        assert not inspector.GetProximityProperties(a).HasGroup("hydroelastic")
        for b in geometry_ids[k + 1:]:
            assert inspector.CollisionFiltered(a, b)


def test_holding_torque_through_the_actuators_keeps_the_arm_still(plant):
    # Actuator k drives joint k with unit gain, so -tau_g on the actuation input holds Q_READY.
    np.testing.assert_array_equal(plant.MakeActuationMatrix(), np.eye(7))
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, P.Q_READY)
    plant.get_actuation_input_port().FixValue(
        context, -plant.CalcGravityGeneralizedForces(context))
    simulator = Simulator(plant, context)
    simulator.AdvanceTo(0.5)
    assert np.abs(plant.GetPositions(context) - P.Q_READY).max() < 1e-6


def test_no_arm_geometry_reaches_below_the_base_plane():
    # A table whose top is the base plane z_B = 0: the arm upright or ready does not touch
    # it, and the same check does see contact when the flange is pushed under the plane.
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, time_step=0.001)
    plant.RegisterCollisionGeometry(plant.world_body(), RigidTransform([0.0, 0.0, -0.5]),
                                    Box(4.0, 4.0, 1.0), "table", CoulombFriction(0.5, 0.5))
    _add_welded_panda(plant)
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    query_port = scene_graph.get_query_output_port()
    q_flange_under_table = np.array([0.0, 1.7, 0.0, -1.5, 0.0, 1.5, 0.0])
    assert P.dh_forward_kinematics(q_flange_under_table)[2, 3] < -0.2
    for q, touches in ((np.zeros(7), False), (P.Q_READY, False), (q_flange_under_table, True)):
        plant.SetPositions(plant_context, q)
        query = query_port.Eval(scene_graph.GetMyContextFromRoot(context))
        assert bool(query.ComputePointPairPenetration()) == touches
