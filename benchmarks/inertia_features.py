"""The tool's inertial load, before and after compensation, on a demo and in closed loop.

Offline: one shipped demo conditioned twice (the weight tared; the weight and the inertial
load), the normal force and the pitch torque about T on its time base, and the approach's spread
over all shipped demos. Closed loop: the book picked with a skill trained each way (the
switcher's filtered wrench_T, the blade's true touch marked).

    python benchmarks/inertia_features.py -o benchmarks/results/inertia [--demos DIR (default: the shipped)]
"""

import argparse
import dataclasses
import tempfile
from pathlib import Path

import numpy as np

from drake_lfd.analysis.figures import pyplot, save_figure
from drake_lfd.app.run_loop import run_summary
from drake_lfd.app.sim_driver import run_episode
from drake_lfd.io.rosbag.demo_bags import load_demonstration
from drake_lfd.io.skill_file import load_skill, save_skill
from drake_lfd.learning.skill import build_skill
from drake_lfd.learning.training import TrainingConfig
from drake_lfd.paths import DEMOS_DIR, demo_bags
from drake_lfd.preprocess.config import PreprocessConfig
from drake_lfd.preprocess.pipeline import condition, preprocess_demonstrations
from drake_lfd.station.scenario import default_scenario_path, load_scenario

CHANNELS = ((2, "normal force Fz_T, N"), (4, "pitch torque Ty_T, N*m"))
CONFIGS = {"weight tared": PreprocessConfig(compensate_tool_inertia=False),
           "weight and inertia": PreprocessConfig(compensate_tool_inertia=True)}


# The approach's window ends this long before the true touch: the zero-phase low-pass spreads the
# impact's edge backwards by about that much, s.
IMPACT_MARGIN = 0.1


def approach_spread(demos, config):
    """Std of Fz and Ty over the approach (up to IMPACT_MARGIN before each demo's true touch)
    of all demos."""
    rows = []
    for demo in demos:
        c = condition(demo, config)
        rows.append(c.wrench[c.t < demo.sidecar["phases"]["approach_end"] - IMPACT_MARGIN])
    rows = np.concatenate(rows)
    return rows[:, 2].std(), rows[:, 4].std()


def closed_loop(demos, config, folder):
    skill = build_skill(preprocess_demonstrations(demos, config), TrainingConfig(components=15))
    skill = load_skill(save_skill(skill, Path(folder) / "skill.npz"))
    run = run_episode(load_scenario(default_scenario_path("book")), skill)
    return run, run_summary(run)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--out", required=True, type=Path)
    parser.add_argument("--demo", default="demo_01_book")
    parser.add_argument("--demos", type=Path, default=DEMOS_DIR, help="the demos' folder (default: the shipped)")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    demos = [load_demonstration(p) for p in demo_bags(args.demos)]
    demo = next(d for d in demos if d.name == args.demo)
    plt = pyplot()
    fig, axes = plt.subplots(2, 2, figsize=(12, 7), sharex="row")
    lines = ["| wrench | approach std Fz_T (N), all demos | approach std Ty_T (N*m) | closed loop: contact decided after the touch (ms) | contact force guard held (s) | outcome |",
             "|---|---|---|---|---|---|"]
    for name, config in CONFIGS.items():
        c = condition(demo, config)
        for (index, label), ax in zip(CHANNELS, axes[0]):
            ax.plot(c.t - c.t[0], c.wrench[:, index], label=name)
            ax.set_title(f"{demo.name}: {label}")
        with tempfile.TemporaryDirectory() as folder:
            run, summary = closed_loop(demos, config, folder)
        t, wrench_T = run.logs["wrench_T"]
        for (index, label), ax in zip(CHANNELS, axes[1]):
            ax.plot(t, wrench_T[:, index], label=name)
            ax.axvline(summary["true_touch_s"], color="grey", linestyle=":")
            ax.set_title(f"closed loop, book: the switcher's {label}")
        fz, ty = approach_spread(demos, config)
        delay = 1000 * (summary["executed_slide_s"] - summary["true_touch_s"])
        lines.append(f"| {name} | {fz:.3f} | {ty:.4f} | {delay:.0f} | {summary['contact_guard_s']:.2f} | "
                     f"{summary['outcome']}, {summary['reason']} |")
    for ax in axes.ravel():
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    for ax in axes[0]:
        ax.set_xlabel("demo time, s")
    for ax in axes[1]:
        ax.set_xlabel("run time, s (dotted: the blade's true touch)")
    print(save_figure(fig, args.out / "inertia_features.png"))
    text = "\n".join(lines) + "\n"
    (args.out / "inertia_features.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
