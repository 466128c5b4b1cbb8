"""The simulated station: Panda + F/T sensor + Soft Scoop Gripper, table, box stack, object.

`build_sim_station(scenario)` returns a Diagram exporting the station contract (DESIGN.md):

Input ports:
  panda.position (7): joint position command, rad (clamped to the Panda's limits).
  gripper.command (1): finger closure, 0 open ... 1 closed (clamped).
Output ports:
  panda.state_estimated (14): [q, v] of the arm.
  panda.torque_external (7): joint torques exerted by contact on the arm and tool, N*m.
  ft_sensor.wrench (6): [Fx Fy Fz Tx Ty Tz] in the sensor frame S, as the sensor reports.
  truth.object_state (13, sim only): the object's [quat wxyz, p_WO, w_WO, v_WO].
  truth.contact_results (sim only): the plant's ContactResults.
  truth.phase (2, sim only): the true phase's evidence [scoop-stack contact force N, object
    on the blade 0/1] (station/sim/true_phase.py; the oracle ablation's input).
  truth.object_contact (1, sim only): the scoop-object contact force, N.
The arm is held by joint PD with gravity compensation from the robot's own model (what
the Panda's controller does); the commanded positions go through the driver's processing when
the scenario's command_interface has one (the 30 Hz low-pass and libfranka's rate limiter of a
real Panda's drake-franka-driver: driver_command_path.py), then a discrete derivative to give the
desired velocities.
"""

import xml.etree.ElementTree as ET

import numpy as np
from pydrake.geometry import CollisionFilterDeclaration, ProximityProperties, Role, RoleAssign
from pydrake.multibody.plant import CoulombFriction
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
from pydrake.multibody.tree import PdControllerGains
from pydrake.systems.controllers import InverseDynamics
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import (AffineSystem, ConstantVectorSource, Saturation,
                                        SharedPointerSystem,
                                        StateInterpolatorWithDiscreteDerivative)

from drake_lfd.paths import MODELS_DIR
from drake_lfd.robot import panda_params
from drake_lfd.station.objects import OBJECT_SPECS
from drake_lfd.station.sim.driver_command_path import DriverCommandPath
from drake_lfd.robot.robot_model import (FINGER_CLOSED, FINGER_JOINT, FINGER_OPEN, Q_SCOOP_READY, TOOL_FRAME,
                                           add_robot, make_controller_plant)
from drake_lfd.station.sim.sensor_chain import add_sensor_model
from drake_lfd.station.sim.true_phase import TruePhaseSensor
from drake_lfd.systems.ft_sensor import ReactionWrenchSensor

# Joint PD of the arm, N*m/rad and N*m*s/rad: stiff like the Panda's own position loop
# (1 N*m of load moves joint 1-4 by 0.5 mrad), damped near critically for the link inertias.
ARM_KP = np.array([2000.0, 2000.0, 2000.0, 2000.0, 800.0, 600.0, 300.0])
ARM_KD = np.array([80.0, 80.0, 80.0, 80.0, 30.0, 25.0, 15.0])
# Finger PD: the tendon motor closes in ~0.3 s and presses with at most its effort limit.
FINGER_KP, FINGER_KD = 4.0, 0.2
TABLE_CENTRE = [0.3, 0.0, 0.0]


def X_WK_of(scenario) -> RigidTransform:
    """Pose of the stack frame K (top face, near edge centre) in the world."""
    return RigidTransform(RollPitchYaw(0, 0, np.radians(scenario.stack_yaw_deg)),
                          scenario.stack_position)


def X_WO_initial(scenario) -> RigidTransform:
    """The object's initial pose: resting on the stack top (1 mm above it)."""
    spec = OBJECT_SPECS[scenario.object]
    X_KO = RigidTransform(RollPitchYaw(0, 0, np.radians(scenario.object_yaw_deg)),
                          [scenario.object_edge_gap + spec.depth / 2,
                           scenario.object_lateral_offset, spec.height / 2 + 0.001])
    return X_WK_of(scenario) @ X_KO


def scaled_mass_sdf(path, scale):
    """The SDF text of `path` with every link's mass and rotational inertia x scale (the same
    shape at another density)."""
    ET.register_namespace("drake", "http://drake.mit.edu")
    root = ET.parse(path).getroot()
    for inertial in root.iter("inertial"):
        for element in [inertial.find("mass"), *inertial.find("inertia")]:
            element.text = repr(float(element.text) * scale)
    return ET.tostring(root, encoding="unicode")


def _add_environment(plant, scenario):
    parser = Parser(plant)
    table = parser.AddModels(str(MODELS_DIR / "table" / "table.sdf"))[0]
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("table", table),
                     RigidTransform(TABLE_CENTRE))
    stack = parser.AddModels(str(MODELS_DIR / "stack" / "box_stack.sdf"))[0]
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("box_stack", stack),
                     X_WK_of(scenario))
    if not scenario.object:
        return None
    obj = parser.AddModelsFromString(scaled_mass_sdf(OBJECT_SPECS[scenario.object].sdf_path,
                                                     scenario.object_mass_scale), "sdf")[0]
    plant.SetDefaultFloatingBaseBodyPose(plant.GetBodyByName(scenario.object, obj),
                                         X_WO_initial(scenario))
    return obj


def _scale_contact_properties(plant, scene_graph, scenario):
    """Every collision geometry's friction x scenario.friction_scale, the stack's hydroelastic
    modulus x scenario.stack_stiffness_scale (the properties the SDF files declare)."""
    inspector = scene_graph.model_inspector()
    stack = plant.GetBodyByName("box_stack")
    for geometry in inspector.GetAllGeometryIds(Role.kProximity):
        properties = ProximityProperties(inspector.GetProximityProperties(geometry))
        mu = properties.GetProperty("material", "coulomb_friction")
        properties.UpdateProperty("material", "coulomb_friction", CoulombFriction(
            mu.static_friction() * scenario.friction_scale, mu.dynamic_friction() * scenario.friction_scale))
        if plant.GetBodyFromFrameId(inspector.GetFrameId(geometry)) is stack:
            modulus = properties.GetProperty("hydroelastic", "hydroelastic_modulus")
            properties.UpdateProperty("hydroelastic", "hydroelastic_modulus",
                                      modulus * scenario.stack_stiffness_scale)
        scene_graph.AssignRole(plant.get_source_id(), geometry, properties, RoleAssign.kReplace)


def _set_gains(plant, robot):
    for i, name in enumerate(panda_params.JOINT_NAMES):
        plant.GetJointActuatorByName(name, robot.panda).set_controller_gains(
            PdControllerGains(p=ARM_KP[i], d=ARM_KD[i]))
    plant.GetJointActuatorByName(FINGER_JOINT, robot.gripper).set_controller_gains(
        PdControllerGains(p=FINGER_KP, d=FINGER_KD))


def _set_initial_state(plant, robot, scenario):
    q0 = np.array(scenario.q_initial or Q_SCOOP_READY)
    for name, q in zip(panda_params.JOINT_NAMES, q0):
        plant.GetJointByName(name, robot.panda).set_default_angle(q)
    angle = FINGER_OPEN + scenario.gripper_initial * (FINGER_CLOSED - FINGER_OPEN)
    plant.GetJointByName(FINGER_JOINT, robot.gripper).set_default_angle(angle)


def _exclude_robot_self_collisions(plant, scene_graph, robot):
    """Arm, sensor and gripper never collide with each other (the wrist can fold onto the
    tool; Drake filters only bodies welded together)."""
    bodies = [plant.get_body(index) for instance in (robot.panda, robot.sensor, robot.gripper)
              for index in plant.GetBodyIndices(instance)]
    scene_graph.collision_filter_manager().Apply(
        CollisionFilterDeclaration().ExcludeWithin(plant.CollectRegisteredGeometries(bodies)))


def _add_plant(builder, scenario):
    """The MultibodyPlant of the scenario (robot, environment, object), finalized:
    (plant, robot instances, object instance or None)."""
    config = MultibodyPlantConfig(
        time_step=scenario.time_step,
        contact_model=scenario.contact.contact_model,
        discrete_contact_approximation=scenario.contact.discrete_contact_approximation,
        contact_surface_representation=scenario.contact.contact_surface_representation)
    plant, scene_graph = AddMultibodyPlant(config, builder)
    robot = add_robot(plant)
    obj = _add_environment(plant, scenario)
    if (scenario.friction_scale, scenario.stack_stiffness_scale) != (1.0, 1.0):
        _scale_contact_properties(plant, scene_graph, scenario)
    _set_gains(plant, robot)
    _set_initial_state(plant, robot, scenario)
    plant.Finalize()
    _exclude_robot_self_collisions(plant, scene_graph, robot)
    return plant, robot, obj


def _add_arm_control(builder, plant, robot, time_step, command_interface):
    """The driver's processing of the command when the scenario has one (DriverCommandPath),
    clamp to the joint limits, derive desired velocities, joint PD in the plant, gravity
    compensation from the robot's own model. Returns the position command's input port."""
    limits = builder.AddNamedSystem("panda.position_limits",
                                    Saturation(panda_params.Q_MIN, panda_params.Q_MAX))
    command = limits.get_input_port()
    if command_interface.active():
        driver = builder.AddNamedSystem("panda.driver_command_path", DriverCommandPath(command_interface))
        builder.Connect(plant.get_state_output_port(robot.panda), driver.GetInputPort("measured_state"))
        builder.Connect(driver.GetOutputPort("desired_position"), command)
        command = driver.GetInputPort("commanded")
    interpolator = builder.AddNamedSystem("panda.desired_state",
                                          StateInterpolatorWithDiscreteDerivative(7, time_step, True))
    builder.Connect(limits.get_output_port(), interpolator.get_input_port())
    builder.Connect(interpolator.get_output_port(), plant.get_desired_state_input_port(robot.panda))
    robot_model = make_controller_plant()
    SharedPointerSystem.AddToBuilder(builder, robot_model)  # the diagram owns the model
    gravity = builder.AddNamedSystem("panda.gravity_compensation", InverseDynamics(
        robot_model, InverseDynamics.InverseDynamicsMode.kGravityCompensation))
    builder.Connect(plant.get_state_output_port(robot.panda), gravity.get_input_port_estimated_state())
    builder.Connect(gravity.get_output_port_generalized_force(),
                    plant.get_actuation_input_port(robot.panda))
    return command


def _add_gripper_control(builder, plant, robot):
    """Closure command -> desired finger angle and zero velocity. Returns the command's input port."""
    closure = builder.AddNamedSystem("gripper.command_limits", Saturation([0.0], [1.0]))
    to_state = builder.AddNamedSystem("gripper.desired_state", AffineSystem(
        D=np.array([[FINGER_CLOSED - FINGER_OPEN], [0.0]]), y0=np.array([FINGER_OPEN, 0.0])))
    builder.Connect(closure.get_output_port(), to_state.get_input_port())
    builder.Connect(to_state.get_output_port(), plant.get_desired_state_input_port(robot.gripper))
    no_feedforward = builder.AddNamedSystem("gripper.feedforward", ConstantVectorSource([0.0]))
    builder.Connect(no_feedforward.get_output_port(), plant.get_actuation_input_port(robot.gripper))
    return closure.get_input_port()


def _add_wrench_sensor(builder, plant, robot, scenario):
    """The reaction at the sensor-gripper weld, through the sensor's signal chain. Returns the
    wrench output port."""
    reader = builder.AddNamedSystem("ft_sensor.reaction", ReactionWrenchSensor(robot.sensor_weld.index()))
    builder.Connect(plant.get_reaction_forces_output_port(), reader.get_input_port())
    return add_sensor_model(builder, reader.get_output_port(), scenario.sensor, scenario.time_step)


def _add_true_phase(builder, plant, robot, scenario, obj):
    """The TruePhaseSensor on the plant's contacts and poses. Returns it."""
    object_body = plant.GetBodyByName(scenario.object, obj) if obj is not None else None
    sensor = builder.AddNamedSystem("truth.phase", TruePhaseSensor(
        plant, plant.GetBodyByName("scoop_base", robot.gripper), plant.GetBodyByName("box_stack"),
        plant.GetFrameByName(TOOL_FRAME), object_body))
    builder.Connect(plant.get_contact_results_output_port(), sensor.GetInputPort("contact_results"))
    builder.Connect(plant.get_body_poses_output_port(), sensor.GetInputPort("body_poses"))
    return sensor


def build_sim_station(scenario, meshcat=None):
    """Builds the simulated station Diagram for a (validated) Scenario; see the module doc."""
    builder = DiagramBuilder()
    plant, robot, obj = _add_plant(builder, scenario)
    position = _add_arm_control(builder, plant, robot, scenario.time_step, scenario.command_interface)
    closure = _add_gripper_control(builder, plant, robot)
    wrench = _add_wrench_sensor(builder, plant, robot, scenario)

    # The station contract, then the sim-only ground truth.
    builder.ExportInput(position, "panda.position")
    builder.ExportInput(closure, "gripper.command")
    builder.ExportOutput(plant.get_state_output_port(robot.panda), "panda.state_estimated")
    builder.ExportOutput(plant.get_generalized_contact_forces_output_port(robot.panda),
                         "panda.torque_external")
    builder.ExportOutput(wrench, "ft_sensor.wrench")
    if obj is not None:
        builder.ExportOutput(plant.get_state_output_port(obj), "truth.object_state")
    builder.ExportOutput(plant.get_contact_results_output_port(), "truth.contact_results")
    truth = _add_true_phase(builder, plant, robot, scenario, obj)
    for name in ("truth.phase", "truth.object_contact"):
        builder.ExportOutput(truth.GetOutputPort(name), name)

    if meshcat is not None:
        from pydrake.visualization import AddDefaultVisualization
        AddDefaultVisualization(builder, meshcat=meshcat)
    diagram = builder.Build()
    diagram.set_name("sim_station")
    return diagram


def seed_sensor_noise(station, station_context, seed):
    """Draws the F/T sensor's noise from `seed` (the scenario's sensor.seed): the same seed gives
    the same noise, whatever ran before in the process. Drake's RandomSource has no seed of its
    own (each new one takes the next value of a per-process counter), so the station's random
    state is drawn here from RandomGenerator(seed). Call it on a fresh context before setting any
    other state of the station: it resets the station's state to its defaults."""
    from pydrake.common import RandomGenerator

    station.SetRandomContext(station_context, RandomGenerator(int(seed)))


def holding_simulator(station, q, closure=0.0, noise_seed=0):
    """A Simulator of the station with its inputs fixed: hold joint positions q, fingers at
    `closure`; the sensor noise drawn from `noise_seed`."""
    from pydrake.systems.analysis import Simulator

    simulator = Simulator(station)
    context = simulator.get_mutable_context()
    seed_sensor_noise(station, context, noise_seed)
    station.GetInputPort("panda.position").FixValue(context, q)
    station.GetInputPort("gripper.command").FixValue(context, [closure])
    return simulator
