"""One closed-loop pick in simulation: a learned skill scoops an object off the stack.

    python examples/simulate_one_pick.py skill.npz [--object book|notebook|plate|clamp|wooden_block]

(make skill.npz with examples/train_from_bags.py). Prints the ground-truth judgement of the
lift, the attempts and the supervisor's events.
"""

import argparse

import numpy as np

from drake_lfd.app.sim_driver import run_episode
from drake_lfd.io.skill_file import load_skill
from drake_lfd.station.objects import OBJECT_SPECS
from drake_lfd.station.scenario import default_scenario_path, load_scenario

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("skill", help="skill file (.npz)")
parser.add_argument("--object", choices=sorted(OBJECT_SPECS), default="book")
args = parser.parse_args()

skill = load_skill(args.skill)
scenario = load_scenario(default_scenario_path(args.object))
episode = run_episode(scenario, skill)  # station + controller, wired through the contract only

r = episode.result
print(f"{scenario.object}: {'SUCCESS' if r.success else 'FAILURE'} ({r.reason}); lifted "
      f"{r.lift_height * 100:.1f} cm, on the scoop: {r.on_scoop}; attempts {episode.retries + 1}"
      f"{', stopped' if episode.stopped else ''}")
print(f"{episode.time:.2f} s simulated in {episode.wall_time:.1f} s of wall time")
print("supervisor events:" if episode.events else "supervisor events: none")
for t, decision, reason in episode.events:
    print(f"  {t:6.2f} s  {decision:5s} {reason}")

# The logs are plain arrays: e.g. when the executed primitive changed.
t, primitive = episode.logs["primitive"]
changes = np.flatnonzero(np.diff(primitive[:, 0])) + 1
print("primitive switches:", ", ".join(f"{t[i]:.2f} s -> {int(primitive[i, 0])}" for i in changes))
