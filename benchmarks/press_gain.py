"""The press gain derived for a skill (app/press_loop.py) on the sim station's servo (alone, and
behind a real Panda driver's 30 Hz command low-pass) and on the hardware config's (behind its
driver's low-pass), at the default scenario's contact pose, next to the hand gain (and the hand
gain's own gain margin on each).

    python benchmarks/press_gain.py --skill report/skill.npz [--hardware-config FILE]
"""

import argparse

import numpy as np

from drake_lfd.app.controller import ControllerOptions, nominal_contact_pose, press_command_delay
from drake_lfd.app.press_loop import controller_press_gain
from drake_lfd.app.sim_driver import SimDriver
from drake_lfd.execution.press_gain import ServoGains
from drake_lfd.execution.switcher import hmm_step_period
from drake_lfd.io.skill_file import load_skill
from drake_lfd.robot.robot_model import Q_SCOOP_READY, make_controller_plant
from drake_lfd.station.hardware.config import load_hardware_config
from drake_lfd.station.scenario import ROBOT_DRIVER, default_scenario_path, load_scenario
from drake_lfd.station.sim.station import X_WK_of


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skill", required=True, help="skill file (drake-lfd train)")
    parser.add_argument("--hardware-config", help="hardware config YAML (default: models/hardware/default.yaml)")
    args = parser.parse_args()
    skill = load_skill(args.skill)
    options = ControllerOptions()
    X_WTc = nominal_contact_pose(skill, X_WK_of(load_scenario(default_scenario_path("book"))))
    hardware = load_hardware_config(args.hardware_config)
    lag = hardware.driver_interface().low_pass_time_constant()
    servos = (("sim station (PD gains)", SimDriver.servo),
              (f"sim station behind the robot driver ({ROBOT_DRIVER.low_pass_hz:g} Hz low-pass)",
               SimDriver.servo._replace(command_lag=ROBOT_DRIVER.low_pass_time_constant())),
              (f"hardware config (joint impedance, {hardware.driver_low_pass_hz:g} Hz driver low-pass)",
               ServoGains(hardware.joint_stiffness, hardware.joint_damping, lag)))
    print(f"hand gain: {options.sequencer.press_gain} m/(N*s)\n")
    print("| servo | servo along z_T, N/mm | contact (demos), N/mm | loop G(0), N/mm | dead time: filter + "
          "command, ms | phase crossover, Hz | critical gain | gain, m/(N*s) (set by the margin of) | x hand "
          "| the hand gain's gain margin |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for name, servo in servos:
        g = controller_press_gain(skill, make_controller_plant(), X_WTc, np.array(Q_SCOOP_READY), servo,
                                  press_command_delay(options), hmm_step_period(skill.sample_period, options.time_step))
        contact = "rigid" if g.contact_stiffness is None else f"{g.contact_stiffness / 1e3:.1f}"
        print(f"| {name} | {g.servo_stiffness / 1e3:.2f} | {contact} | {g.loop_stiffness / 1e3:.2f} "
              f"| {g.dead_time * 1e3:.1f} = {g.filter_delay * 1e3:.1f} + {g.command_delay * 1e3:.1f} "
              f"| {g.phase_crossover:.1f} | {g.critical_gain:.4f} | {g.gain:.4f} ({g.limited_by}) "
              f"| {g.gain / options.sequencer.press_gain:.2f} | {g.critical_gain / options.sequencer.press_gain:.2f} |")

if __name__ == "__main__":
    main()
