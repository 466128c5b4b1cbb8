"""Real-time factor of the simulated station alone: the book on the stack, the scoop pressing
the stack top just in front of it, 10 s. The baseline every closed-loop controller is measured
against (a ratio in the same run, since this machine is shared and noisy).

    python benchmarks/sim_rtf.py [--seconds 10] [--repeats 3]
"""

import argparse
import statistics
import time

import numpy as np

from drake_lfd.robot.robot_model import solve_tool_pose
from drake_lfd.station.scenario import default_scenario_path, load_scenario
from drake_lfd.station.sim.station import build_sim_station, holding_simulator


def station_rtf(seconds):
    scenario = load_scenario(default_scenario_path("book"))
    top = scenario.stack_position[2]
    q = solve_tool_pose(np.array([0.508, 0.0, top - 0.003]), pitch_deg=4.0)
    station = build_sim_station(scenario)
    simulator = holding_simulator(station, q)
    context = simulator.get_mutable_context()
    simulator.Initialize()
    start = time.perf_counter()
    simulator.AdvanceTo(seconds)
    wall = time.perf_counter() - start
    contacts = station.GetOutputPort("truth.contact_results").Eval(context)
    return seconds / wall, contacts.num_hydroelastic_contacts()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=10.0)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    runs = [station_rtf(args.seconds) for _ in range(args.repeats)]
    rtfs = [rtf for rtf, _ in runs]
    print(f"station alone (book on stack, scoop pressing, {args.seconds:g} s, "
          f"{runs[-1][1]} hydroelastic contacts): real-time factor median {statistics.median(rtfs):.2f} "
          f"(runs: {', '.join(f'{r:.2f}' for r in rtfs)})")


if __name__ == "__main__":
    main()
