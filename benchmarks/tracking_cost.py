"""What the supervisor's tracking rule (rule 2b: systems/tracking_lag.py) costs the controller,
in one process: the controller alone on one episode's recorded sensor logs (book, default
scenario; as benchmarks/closed_loop.py's ticks), `--repeats` passes. In the millisecond where
the tracking lag is sampled for the supervisor (controller.UPDATE_OFFSETS["tracking_lag"]) the
lag, the forward kinematics of the diff IK's positions against its target, is evaluated on its
own just before the tick, timed (the sample's own call computes the same again; the supervisor
then reads the sample and the arm's speed). Reports that
cost per cycle against the cycle's ten ticks (the rule's share of the controller's time), and the
tick's mean and p99 in the same passes. (Two controllers, with and without the rule, stepped in turn
tick by tick were tried first: whichever ran first in a tick took about 17 % longer in every
millisecond of the cycle, more than the rule's share.)

    python benchmarks/tracking_cost.py --skill report/skill.npz [--repeats 5]
"""

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from pydrake.systems.analysis import Simulator

sys.path.insert(0, str(Path(__file__).resolve().parent))
from closed_loop import SIM_OPTIONS, TICK  # noqa: E402

from drake_lfd.app.controller import (UPDATE_OFFSETS, build_controller, initialize_controller,  # noqa: E402
                                      nominal_contact_pose)
from drake_lfd.app.sim_driver import run_episode  # noqa: E402
from drake_lfd.io.skill_file import load_skill  # noqa: E402
from drake_lfd.robot.robot_model import Q_SCOOP_READY  # noqa: E402
from drake_lfd.station.scenario import default_scenario_path, load_scenario  # noqa: E402
from drake_lfd.station.sim.station import X_WK_of  # noqa: E402


class Ticker:
    """One controller diagram stepped a tick at a time on the episode's logs (as closed_loop.py's
    controller_ticks)."""

    def __init__(self, skill, scenario, logs, options):
        q0 = np.array(scenario.q_initial or Q_SCOOP_READY)
        self.controller = build_controller(skill, nominal_contact_pose(skill, X_WK_of(scenario)), q0, options)
        self.simulator = Simulator(self.controller)
        self.context = self.simulator.get_mutable_context()
        self.state_in, self.wrench_in = (self.controller.GetInputPort(n) for n in ("panda.state_estimated", "ft_sensor.wrench"))
        self.position = self.controller.GetOutputPort("panda.position")
        self.logs = logs
        self.state_in.FixValue(self.context, logs["state"][1][0])
        self.wrench_in.FixValue(self.context, logs["wrench"][1][0])
        initialize_controller(self.controller, self.context, q0)
        self.simulator.Initialize()

    def set_inputs(self, i):
        """The logs' samples at tick i (zero-order hold; the state log is at 10 ms)."""
        t = (i + 0.5) * TICK
        (t_state, state), (t_wrench, wrench) = self.logs["state"], self.logs["wrench"]
        self.state_in.FixValue(self.context, state[max(np.searchsorted(t_state, t, side="right") - 1, 0)])
        self.wrench_in.FixValue(self.context, wrench[max(np.searchsorted(t_wrench, t, side="right") - 1, 0)])

    def tick(self, i):
        """Tick i's wall time, ns (its inputs set first)."""
        self.set_inputs(i)
        start = time.perf_counter_ns()
        self.simulator.AdvanceTo((i + 0.5) * TICK)
        self.position.Eval(self.context)
        return time.perf_counter_ns() - start


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skill", type=Path, required=True)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    skill = load_skill(args.skill)
    scenario = load_scenario(default_scenario_path("book"))
    episode = run_episode(scenario, skill)
    n_ticks = int(round(episode.time / TICK))
    rule_us, ticks_us = [], []
    for _ in range(args.repeats):
        ticker = Ticker(skill, scenario, episode.logs, SIM_OPTIONS)
        lag = ticker.controller.GetSubsystemByName("tracking_lag")
        lag_port, lag_context = lag.GetOutputPort("lag"), lag.GetMyContextFromRoot(ticker.context)
        sampled_at = int(round(UPDATE_OFFSETS["tracking_lag"] / TICK))
        rule, ticks = [], np.empty(n_ticks)
        for i in range(n_ticks):
            if i % 10 == sampled_at:
                ticker.set_inputs(i)
                start = time.perf_counter_ns()
                lag_port.Eval(lag_context)
                rule.append((time.perf_counter_ns() - start) / 1e3)
            ticks[i] = ticker.tick(i) / 1e3
        rule_us.append(np.array(rule))
        ticks_us.append(ticks)
    per_cycle = statistics.median(float(r.mean()) for r in rule_us)
    mean_tick = statistics.median(float(t.mean()) for t in ticks_us)
    share = statistics.median(float(r.mean() / (10 * t.mean())) for r, t in zip(rule_us, ticks_us))
    print(f"episode: {scenario.object}, {episode.time:.2f} s simulated, {n_ticks} ticks; {args.repeats} passes, medians of the passes\n")
    print("| measure | value |")
    print("|---|---|")
    print(f"| the rule's input (the lag's kinematics) per cycle: mean / p99 (us) | {per_cycle:.1f} / "
          f"{statistics.median(float(np.percentile(r, 99)) for r in rule_us):.1f} |")
    print(f"| the controller's tick: mean / p99 (us) | {mean_tick:.1f} / "
          f"{statistics.median(float(np.percentile(t, 99)) for t in ticks_us):.0f} |")
    print(f"| the rule's share of the controller's time (per cycle / ten ticks) | {100 * share:.1f} % "
          f"({', '.join(f'{100 * r.mean() / (10 * t.mean()):.1f}' for r, t in zip(rule_us, ticks_us))}) |")


if __name__ == "__main__":
    main()
