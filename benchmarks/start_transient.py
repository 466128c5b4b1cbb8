"""How smoothly a closed-loop episode starts: the arm's largest joint speed in the first 0.1 s and
the sensed force's range over the first 0.3 s (the tool's weight alone is ~4.9 N), from one
episode of the default book scenario.

    python benchmarks/start_transient.py --skill report/skill.npz
"""

import argparse
from pathlib import Path

import numpy as np

from drake_lfd.app.sim_driver import run_episode
from drake_lfd.io.skill_file import load_skill
from drake_lfd.station.scenario import default_scenario_path, load_scenario


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skill", required=True, type=Path)
    args = parser.parse_args()
    run = run_episode(load_scenario(default_scenario_path("book")), load_skill(args.skill))
    t_state, state = run.logs["state"]
    t_wrench, wrench = run.logs["wrench"]
    speed = np.abs(state[t_state < 0.1, 7:]).max(axis=0)
    window = (t_wrench > 0.005) & (t_wrench < 0.3)  # past the plant's pre-step zero sample
    force = np.linalg.norm(wrench[window, :3], axis=1)
    print(f"episode: {run.outcome}, lifted {run.result.lift_height * 100:.1f} cm")
    print("max |joint speed| over the first 0.1 s, rad/s: " + " ".join(f"{v:.3f}" for v in speed))
    print(f"|F| over the first 0.3 s: {force.min():.2f} .. {force.max():.2f} N")


if __name__ == "__main__":
    main()
