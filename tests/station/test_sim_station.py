"""The simulated station: its port contract, its sensor, its contact and its joint control."""

import numpy as np
import pytest

from drake_lfd.robot.rig import TOOL_MASS
from drake_lfd.robot import panda_params
from drake_lfd.station.objects import OBJECT_SPECS
from drake_lfd.robot.robot_model import Q_SCOOP_READY
from drake_lfd.station.scenario import OBJECTS
from drake_lfd.station.sim.station import X_WO_initial, build_sim_station, holding_simulator

from .conftest import quiet_scenario

G = 9.81
CONTRACT_INPUTS = {"panda.position": 7, "gripper.command": 1}
CONTRACT_OUTPUTS = {"panda.state_estimated": 14, "panda.torque_external": 7, "ft_sensor.wrench": 6}


def _hold(scenario, seconds, q=Q_SCOOP_READY, closure=0.0):
    station = build_sim_station(scenario)
    simulator = holding_simulator(station, q, closure)
    simulator.AdvanceTo(seconds)
    return station, simulator.get_mutable_context()


def test_port_contract_names_and_sizes():
    station = build_sim_station(quiet_scenario())
    for name, size in CONTRACT_INPUTS.items():
        assert station.GetInputPort(name).size() == size
    for name, size in CONTRACT_OUTPUTS.items():
        assert station.GetOutputPort(name).size() == size
    inputs = {station.get_input_port(i).get_name() for i in range(station.num_input_ports())}
    assert inputs == set(CONTRACT_INPUTS)
    # Everything beyond the contract is ground truth, and named so.
    outputs = {station.get_output_port(i).get_name() for i in range(station.num_output_ports())}
    assert all(name.startswith("truth.") for name in outputs - set(CONTRACT_OUTPUTS))


def test_sensor_at_rest_reads_the_tool_weight():
    station, context = _hold(quiet_scenario(""), 0.5)
    wrench = station.GetOutputPort("ft_sensor.wrench").Eval(context)
    assert np.linalg.norm(wrench[:3]) == pytest.approx(TOOL_MASS * G, rel=0.01)
    # The weight points down: in the world frame the reading is (0, 0, -m g).
    plant = station.GetSubsystemByName("plant")
    pc = plant.GetMyContextFromRoot(context)
    R_WS = plant.CalcRelativeRotationMatrix(pc, plant.world_frame(),
                                            plant.GetFrameByName("ft_sensor_frame"))
    np.testing.assert_allclose(R_WS @ wrench[:3], [0, 0, -TOOL_MASS * G], atol=0.01 * TOOL_MASS * G)
    assert np.all(station.GetOutputPort("panda.torque_external").Eval(context) == 0.0)


def test_sensor_noise_has_the_configured_spread():
    scenario = quiet_scenario("")
    scenario.sensor.force_noise_std = 0.05
    station = build_sim_station(scenario)
    simulator = holding_simulator(station, Q_SCOOP_READY)
    context = simulator.get_mutable_context()
    samples = []
    for k in range(1, 401):
        simulator.AdvanceTo(0.2 + k * 0.001)
        samples.append(station.GetOutputPort("ft_sensor.wrench").Eval(context)[:3].copy())
    residual = np.diff(np.array(samples), axis=0)  # white noise: std of differences = sqrt(2) std
    assert np.std(residual) / np.sqrt(2) == pytest.approx(0.05, rel=0.15)


@pytest.mark.parametrize("object_name", OBJECTS)
def test_object_rests_on_the_stack_without_drift(object_name):
    scenario = quiet_scenario(object_name)
    station, context = _hold(scenario, 5.0)
    state = station.GetOutputPort("truth.object_state").Eval(context)
    drift = np.linalg.norm(state[4:7] - X_WO_initial(scenario).translation())
    # It drops the 1 mm it starts above the stack, then must stay put.
    assert drift < 0.001 + 0.0005
    assert abs(state[6] - (scenario.stack_position[2] + OBJECT_SPECS[object_name].height / 2)) < 0.001


def test_joint_pd_tracks_a_step_and_clamps_commands_beyond_the_limits():
    step = Q_SCOOP_READY.copy()
    step[1] += 0.05
    station, context = _hold(quiet_scenario(""), 1.0, q=step)
    q = station.GetOutputPort("panda.state_estimated").Eval(context)[:7]
    np.testing.assert_allclose(q, step, atol=2e-3)
    beyond = Q_SCOOP_READY.copy()
    beyond[3] = 0.5  # joint 4's upper limit is -0.0698 rad
    station, context = _hold(quiet_scenario(""), 1.5, q=beyond)
    q4 = station.GetOutputPort("panda.state_estimated").Eval(context)[3]
    assert q4 == pytest.approx(panda_params.Q_MAX[3], abs=5e-3)
    assert q4 <= panda_params.Q_MAX[3] + 5e-3
