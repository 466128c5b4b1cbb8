"""How many steps the simulator takes for the closed loop: the book's default episode for its
first `--seconds` with the shipped skill, against one step per 1 ms of the plant. A step less
than a microsecond after the one before is an event off the plant's grid (each costs a pass of
the simulator's event dispatch).

    python benchmarks/simulator_steps.py [--skill report/skill.npz] [--seconds 2]
"""

import argparse
import sys

import numpy as np
from pydrake.systems.analysis import Simulator

from drake_lfd.app.controller import initialize_controller
from drake_lfd.app.sim_driver import SimDriver, build_episode_diagram
from drake_lfd.io.skill_file import load_skill
from drake_lfd.station.scenario import default_scenario_path, load_scenario


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--skill", default="report/skill.npz")
    parser.add_argument("--seconds", type=float, default=2.0)
    args = parser.parse_args(argv)
    skill = load_skill(args.skill)
    scenario = load_scenario(default_scenario_path("book"))
    diagram, controller, _, q_initial = build_episode_diagram(scenario, skill)
    simulator = Simulator(diagram)
    SimDriver(scenario).configure(simulator)
    initialize_controller(controller, simulator.get_mutable_context(), q_initial)
    simulator.Initialize()
    stamps = []
    simulator.set_monitor(lambda context: stamps.append(context.get_time()))
    simulator.AdvanceTo(args.seconds)
    apart = np.diff(stamps)
    plant_steps = round(args.seconds / scenario.time_step)
    print(f"skill period as recorded: {skill.sample_period!r} s")
    print(f"simulator steps in {args.seconds:g} s: {simulator.get_num_steps_taken()} "
          f"(the plant's: {plant_steps}); steps < 1 us after the one before: {int(np.sum(apart < 1e-6))}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
