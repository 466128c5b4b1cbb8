"""The derived press gain (app/press_loop.py): its model of the arm pressing on the stack
against the simulated station's physics, and its wiring into the controller."""

import dataclasses as dc

import numpy as np
import pytest
from drake import lcmt_panda_status
from pydrake.lcm import DrakeLcm
from pydrake.math import RigidTransform
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from drake_lfd.app.ablations import ablated_options
from drake_lfd.app.controller import ControllerOptions, build_controller, nominal_contact_pose, press_command_delay
from drake_lfd.app.hardware_driver import HardwareDriver
from drake_lfd.app.press_loop import contact_loop_at, controller_press_gain
from drake_lfd.app.run_loop import build_run_diagram
from drake_lfd.app.sim_driver import SimDriver
from drake_lfd.errors import ConfigError
from drake_lfd.execution.sequencer import SequencerRules
from drake_lfd.execution.press_gain import contact_response
from drake_lfd.execution.switcher import hmm_step_period
from drake_lfd.robot.robot_model import Q_SCOOP_READY, make_controller_plant, solve_tool_transform
from drake_lfd.station.hardware.config import HardwareConfig
from drake_lfd.station.scenario import default_scenario_path, load_scenario
from drake_lfd.station.sim.station import X_WK_of, build_sim_station, seed_sensor_noise

DEPTH, AMPLITUDE = 0.0035, 0.001   # m commanded into the stack from the contact pose, and the sine's


def _commanded(X_WTc, depth):
    z_T = X_WTc.rotation().matrix()[:, 2]
    return solve_tool_transform(RigidTransform(X_WTc.rotation(), X_WTc.translation() - depth * z_T), Q_SCOOP_READY)


def _measured_response(skill, scenario, X_WTc, frequency_hz):
    """The station's normal force per m of commanded depth, as a complex amplitude: the command
    DEPTH into the empty stack plus a sine of AMPLITUDE along z_T (the joints moved along the
    IK's secant), the first second at rest, then 2 s; the sensed force along z_T fitted over
    the last second."""
    q0 = _commanded(X_WTc, DEPTH)
    dq = (_commanded(X_WTc, DEPTH + AMPLITUDE) - q0) / AMPLITUDE
    builder = DiagramBuilder()
    station = builder.AddSystem(build_sim_station(dc.replace(scenario, object="", q_initial=list(q0))))
    t = np.arange(0.0, 3.1, 0.001)
    u = np.where(t < 1.0, 0.0, AMPLITUDE * np.sin(2 * np.pi * frequency_hz * (t - 1.0)))
    source = builder.AddSystem(TrajectorySource(PiecewisePolynomial.FirstOrderHold(t, q0[:, None] + dq[:, None] * u)))
    builder.Connect(source.get_output_port(), station.GetInputPort("panda.position"))
    builder.Connect(builder.AddSystem(ConstantVectorSource([0.0])).get_output_port(),
                    station.GetInputPort("gripper.command"))
    logger = LogVectorOutput(station.GetOutputPort("ft_sensor.wrench"), builder, 0.001)
    simulator = Simulator(builder.Build())
    seed_sensor_noise(station, station.GetMyMutableContextFromRoot(simulator.get_mutable_context()), 0)
    simulator.AdvanceTo(3.0)
    log = logger.FindLog(simulator.get_context())
    times, force = log.sample_times(), (np.asarray(skill.X_ST)[:3, :3].T @ log.data()[:3])[2]
    fit = (times >= 2.0) & (times < 3.0)   # whole periods of 1, 4 and 8 Hz
    phase = 2 * np.pi * frequency_hz * (times[fit] - 1.0)
    (sine, cosine, _), *_ = np.linalg.lstsq(np.column_stack([np.sin(phase), np.cos(phase), np.ones(fit.sum())]),
                                            force[fit], rcond=None)
    return (sine + 1j * cosine) / AMPLITUDE


@pytest.mark.parametrize("frequency_hz", [1.0, 4.0, 8.0])
def test_the_stations_press_response_is_the_loop_models(shipped_skill, frequency_hz):
    # The model: the controller's robot model linearized at the contact pose, the station's PD
    # gains (its desired velocity the command's derivative: the force leads and grows with
    # frequency), the demos' contact stiffness. Measured within 20 % and 10 deg up to 8 Hz
    # (1 Hz: 1851 vs 1620 N/m; 8 Hz: 5019 vs 5201 N/m, 35 vs 32 deg): the gain the derivation
    # gives is set near 10 Hz, where the model runs 12 % high (29 % at 12 Hz: conservative).
    scenario = load_scenario(default_scenario_path("book"))
    X_WTc = nominal_contact_pose(shipped_skill, X_WK_of(scenario))
    loop = contact_loop_at(make_controller_plant(), X_WTc, SimDriver.servo,
                           shipped_skill.preprocessing.contact_stiffness, Q_SCOOP_READY)
    model = contact_response(loop, [2 * np.pi * frequency_hz])[0]
    measured = _measured_response(shipped_skill, scenario, X_WTc, frequency_hz)
    assert abs(measured) == pytest.approx(abs(model), rel=0.2)
    assert np.degrees(np.angle(measured / model)) == pytest.approx(0.0, abs=10.0)


def test_the_controller_runs_the_derived_gain_and_needs_the_servo(shipped_skill):
    scenario = load_scenario(default_scenario_path("book"))
    X_WTc = nominal_contact_pose(shipped_skill, X_WK_of(scenario))
    options = ControllerOptions(servo=SimDriver.servo)
    controller = build_controller(shipped_skill, X_WTc, np.array(Q_SCOOP_READY), options)
    used = controller.GetSubsystemByName("pose_source").rules.press_gain
    expected = controller_press_gain(shipped_skill, make_controller_plant(), X_WTc, np.array(Q_SCOOP_READY),
                                     SimDriver.servo, press_command_delay(options),
                                     hmm_step_period(shipped_skill.sample_period, options.time_step))
    assert used == pytest.approx(expected.gain)
    assert expected.critical_gain == pytest.approx(2 * used) and expected.limited_by == "gain"
    with pytest.raises(ConfigError, match="ControllerOptions.servo"):
        build_controller(shipped_skill, X_WTc, np.array(Q_SCOOP_READY), dc.replace(options, servo=None))
    hand = build_controller(shipped_skill, X_WTc, np.array(Q_SCOOP_READY), ablated_options("hand-press-gain", options))
    assert hand.GetSubsystemByName("pose_source").rules.press_gain == SequencerRules().press_gain


def _status_at(q):
    status = lcmt_panda_status()
    status.num_joints = 7
    status.joint_position = list(q)
    for field in ("joint_position_desired", "joint_velocity", "joint_velocity_desired", "joint_acceleration_desired",
                  "joint_torque", "joint_torque_desired", "joint_torque_external"):
        setattr(status, field, [0.0] * 7)
    return status


def test_each_driver_derives_the_press_gain_for_its_own_servo(shipped_skill):
    # run_loop fills ControllerOptions.servo from the driver: the sim station's PD gains, or the
    # hardware config's joint impedance (stiffer: a lower gain for the same margins).
    scenario = load_scenario(default_scenario_path("book"))
    X_WTc = nominal_contact_pose(shipped_skill, X_WK_of(scenario))
    config = HardwareConfig(lcm_url="memq://")
    lcm = DrakeLcm(config.lcm_url)
    lcm.Subscribe(config.panda_status_channel, lambda data: None)  # memq queues what a subscriber will read
    lcm.Publish(config.panda_status_channel, _status_at(Q_SCOOP_READY).encode())
    gains = {}
    for name, driver in (("sim", SimDriver(scenario)), ("hardware", HardwareDriver(config, lcm))):
        _, controller, _, q_initial = build_run_diagram(driver, shipped_skill, X_WTc)
        options = ControllerOptions(servo=driver.servo)
        expected = controller_press_gain(shipped_skill, make_controller_plant(), X_WTc, q_initial, driver.servo,
                                         press_command_delay(options),
                                         hmm_step_period(shipped_skill.sample_period, options.time_step))
        gains[name] = controller.GetSubsystemByName("pose_source").rules.press_gain
        assert gains[name] == pytest.approx(expected.gain)
    assert HardwareDriver(config, lcm).servo.stiffness == tuple(config.joint_stiffness)
    assert gains["hardware"] < gains["sim"] < SequencerRules().press_gain

