"""Where the closed loop's time goes against the replay of its commands, from py-spy's native
samples (py-spy is not a dependency: `pip install py-spy`). Records, in one process each, a
closed-loop book episode (`closed`) or the replay of one episode's commands through the station
(`replay`, as benchmarks/closed_loop.py's (a')), then splits the samples inside AdvanceTo into the
plant's contact solver, the diff IK, the Python systems and the rest of the framework, per episode:

    py-spy record --native --rate 200 --format raw -o closed.txt -- python benchmarks/profile_split.py run closed --skill S
    py-spy record --native --rate 200 --format raw -o replay.txt -- python benchmarks/profile_split.py run replay --skill S
    python benchmarks/profile_split.py split closed.txt replay.txt

`run` runs one untimed closed-loop episode first (the replay's commands, recorded at 1 kHz; in
`closed` mode too, so both files hold it), then three timed ones; `split` subtracts that first episode's share.
"""

import argparse
import collections
import re
import sys
from pathlib import Path

REPEATS = 3
CATEGORIES = (
    ("python systems", re.compile(r"\.py:\d+\)")),
    ("plant: contact solver", re.compile(r"Sap|TamsiSolver|DiscreteUpdateManager|CalcContactSolverResults")),
    ("diff IK", re.compile(r"DifferentialInverseKinematics|osqp", re.I)),
)


def category(frames_below):
    """The first category (in CATEGORIES order) any frame below AdvanceTo matches, or the framework."""
    for name, pattern in CATEGORIES:
        if any(pattern.search(f) for f in frames_below):
            return name
    return "framework, the rest"


def split(path):
    """Samples inside AdvanceTo per category, from a py-spy raw file."""
    counts = collections.Counter()
    for line in open(path):
        stack, _, n = line.rstrip().rpartition(" ")
        frames = stack.split(";")
        inside = [i for i, f in enumerate(frames) if "AdvanceTo" in f]
        if inside:
            counts[category(frames[inside[0] + 1:])] += int(n)
    return counts


def run(mode, skill_path):
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from closed_loop import record_commands, replay_rtf

    from drake_lfd.app.sim_driver import run_episode
    from drake_lfd.io.skill_file import load_skill
    from drake_lfd.station.scenario import default_scenario_path, load_scenario

    skill = load_skill(skill_path)
    scenario = load_scenario(default_scenario_path("book"))
    episode = record_commands(scenario, skill)
    for _ in range(REPEATS):
        if mode == "closed":
            timed = run_episode(scenario, skill)
            rtf = timed.time / timed.wall_time
        else:
            rtf = replay_rtf(scenario, episode, episode)[0]
        print(f"{mode} RTF under the profiler {rtf:.3f}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run")
    r.add_argument("mode", choices=("closed", "replay"))
    r.add_argument("--skill", required=True)
    s = sub.add_parser("split")
    s.add_argument("closed", type=Path)
    s.add_argument("replay", type=Path)
    args = parser.parse_args()
    if args.command == "run":
        return run(args.mode, args.skill)
    closed, replay = split(args.closed), split(args.replay)
    # Both files hold one closed-loop episode first: the closed file 1 + REPEATS of them.
    per_closed = {k: v / (1 + REPEATS) for k, v in closed.items()}
    per_replay = {k: max(replay[k] - per_closed.get(k, 0), 0) / REPEATS for k in set(replay) | set(per_closed)}
    names = [n for n, _ in CATEGORIES] + ["framework, the rest"]
    print("| samples per episode inside AdvanceTo | closed loop | replay | closed - replay (share of the gap) |")
    print("|---|---|---|---|")
    gap = sum(per_closed.get(n, 0) - per_replay.get(n, 0) for n in names)
    for n in names:
        c, p = per_closed.get(n, 0), per_replay.get(n, 0)
        print(f"| {n} | {c:.0f} | {p:.0f} | {c - p:.0f} ({(c - p) / gap:.0%}) |")
    print(f"| all | {sum(per_closed.values()):.0f} | {sum(per_replay.values()):.0f} | {gap:.0f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
