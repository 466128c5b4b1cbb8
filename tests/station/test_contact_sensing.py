"""Pressing the scoop onto the stack: the sensed wrench is the hydroelastic contact force."""

import numpy as np
import pytest

from drake_lfd.robot.rig import TOOL_MASS
from drake_lfd.robot.robot_model import solve_tool_pose
from drake_lfd.station.sim.station import build_sim_station, holding_simulator

from .conftest import quiet_scenario

G = 9.81


def test_pressing_on_the_stack_sensor_equals_contact_force():
    scenario = quiet_scenario("")
    top = scenario.stack_position[2]
    q_press = solve_tool_pose(np.array([0.53, 0.0, top - 0.003]), pitch_deg=4.0)
    station = build_sim_station(scenario)
    simulator = holding_simulator(station, q_press)
    simulator.AdvanceTo(1.0)
    context = simulator.get_mutable_context()

    plant = station.GetSubsystemByName("plant")
    pc = plant.GetMyContextFromRoot(context)
    results = station.GetOutputPort("truth.contact_results").Eval(context)
    assert results.num_hydroelastic_contacts() >= 1
    inspector = station.GetSubsystemByName("scene_graph").get_query_output_port().Eval(
        station.GetSubsystemByName("scene_graph").GetMyContextFromRoot(context)).inspector()
    gripper_bodies = {plant.GetBodyByName(n).index() for n in ("scoop_base", "scoop_fingers")}
    f_tool_W = np.zeros(3)
    for i in range(results.num_hydroelastic_contacts()):
        info = results.hydroelastic_contact_info(i)
        surface = info.contact_surface()
        assert surface.total_area() > 0
        body_M = plant.GetBodyFromFrameId(inspector.GetFrameId(surface.id_M())).index()
        sign = 1.0 if body_M in gripper_bodies else -1.0
        f_tool_W += sign * info.F_Ac_W().translational()
    assert f_tool_W[2] > 2.0, "the blade should be pressed up by the stack"
    # The true phase sees the touch: its contact force is this one (the scoop touches the stack
    # only); no object is on the blade.
    force, on_blade = station.GetOutputPort("truth.phase").Eval(context)
    assert force == pytest.approx(np.linalg.norm(f_tool_W), rel=1e-9) and on_blade == 0.0

    R_SW = plant.CalcRelativeRotationMatrix(pc, plant.GetFrameByName("ft_sensor_frame"),
                                            plant.world_frame())
    reading = station.GetOutputPort("ft_sensor.wrench").Eval(context)[:3]
    # Load on the sensor = contact force on the tool + the tool's weight (static tool).
    load_from_contact = reading - R_SW @ np.array([0, 0, -TOOL_MASS * G])
    np.testing.assert_allclose(load_from_contact, R_SW @ f_tool_W,
                               atol=0.05 * np.linalg.norm(f_tool_W))
    # The arm feels it too: external joint torques are no longer zero.
    assert np.linalg.norm(station.GetOutputPort("panda.torque_external").Eval(context)) > 0.1


def test_a_blade_on_the_objects_top_touches_the_object_not_the_stack():
    """The truth tells a touch on the object (a blade come down on its top) from one on the stack:
    truth.object_contact is the scoop-object force, truth.phase's stack force stays 0."""
    from drake_lfd.station.objects import OBJECT_SPECS
    from drake_lfd.station.sim.station import X_WO_initial

    scenario = quiet_scenario("book")
    p_WO = X_WO_initial(scenario).translation()
    top = p_WO[2] + OBJECT_SPECS["book"].height / 2
    q_press = solve_tool_pose(np.array([p_WO[0], p_WO[1], top - 0.003]), pitch_deg=4.0)
    station = build_sim_station(scenario)
    simulator = holding_simulator(station, q_press)
    simulator.AdvanceTo(0.5)
    context = simulator.get_context()
    stack_force, _ = station.GetOutputPort("truth.phase").Eval(context)
    object_force = station.GetOutputPort("truth.object_contact").Eval(context)[0]
    assert stack_force == 0.0
    assert object_force > 2.0, "the blade should press on the book's top"
