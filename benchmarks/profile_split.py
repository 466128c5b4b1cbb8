"""Where the closed loop's time goes against the replay of its commands: native and Python
stacks sampled by py-spy (`pip install -e ".[profile]"`) while one process runs the closed-loop
episode of benchmarks/closed_loop.py (book, default scenario) or its replay (the episode's
commands of every 1 ms step from C++ sources: the same physics, bit for bit), `--rounds` times.

    py-spy record --native --format raw -r 100 -o closed.txt -- python benchmarks/profile_split.py run closed --skill S
    py-spy record --native --format raw -r 100 -o replay.txt -- python benchmarks/profile_split.py run replay --skill S
    python benchmarks/profile_split.py split closed.txt replay.txt [-o OUT.md]

`split` counts the samples under `Simulator::AdvanceTo` of the timed runs (the recording run
left out) by what they are in: the plant's step (its discrete update manager: contact and SAP),
the Python callbacks (each system's, by module), the rest (Drake's framework: event dispatch,
cache invalidation, next update time, witness queries; the C++ systems). Since both runs step the
same physics, the plant's step is the same work in both: each share is given in units of it (P),
and P_replay_total / P_closed_total predicts the closed loop / replay ratio.
"""

import argparse
import collections
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from report_file import write_report  # noqa: E402

PLANT_STEP = ("DiscreteUpdateManager",)
TIMED = {"closed": "run_episode", "replay": "replay_rtf"}


def run(mode, skill_path, rounds):
    from closed_loop import record_commands, replay_rtf

    from drake_lfd.app.sim_driver import run_episode
    from drake_lfd.io.skill_file import load_skill
    from drake_lfd.station.scenario import default_scenario_path, load_scenario

    skill = load_skill(skill_path)
    scenario = load_scenario(default_scenario_path("book"))
    recorded = record_commands(scenario, skill)
    episode = run_episode(scenario, skill) if mode == "replay" else None  # the replay's reference
    for _ in range(rounds):
        if mode == "closed":
            episode = run_episode(scenario, skill)
            print(f"closed loop RTF {episode.time / episode.wall_time:.3f}", flush=True)
        else:
            rtf, dq, dF = replay_rtf(scenario, episode, recorded)
            print(f"replay RTF {rtf:.3f} (max |dq| {dq:.3g}, |dF| {dF:.3g})", flush=True)


def classify(frames):
    """'plant step', 'python: <system module>' or 'framework' for one stack (below AdvanceTo). A
    Python stack counts for the innermost system callback on it (systems/, station/), with what
    that callback calls (its pure functions, numpy, Drake's QP) but not other systems' callbacks
    it triggers through an input port."""
    python = [f.split("drake_lfd/")[-1].split(".py")[0] for f in frames if ".py:" in f and "drake_lfd/" in f]
    if python:
        systems = [module for module in python if module.startswith(("systems/", "station/"))]
        return "python: " + (systems or python)[-1]
    if any(p in f for f in frames for p in PLANT_STEP):
        return "plant step"
    return "framework"


def phase(frames):
    """The simulator's phase a framework stack is in: its first two frames below AdvanceTo."""
    names = [f.split(" (")[0].replace("drake::systems::", "").replace("<double>", "") for f in frames[:2]]
    return " > ".join(names) or "?"


def shares(path, timed):
    """({category: samples}, {framework phase: samples}) under the timed runs' AdvanceTo (py-spy's
    raw format: 'a;b;c N')."""
    counts, phases = collections.Counter(), collections.Counter()
    for line in Path(path).read_text().splitlines():
        stack, n = line.rsplit(" ", 1)
        if timed not in stack or "record_commands" in stack or "AdvanceTo" not in stack:
            continue
        frames = stack.split(";")
        below = frames[max(i for i, f in enumerate(frames) if "AdvanceTo" in f) + 1:]
        category = classify(below)
        counts[category] += int(n)
        if category == "framework":
            phases[phase(below)] += int(n)
    if not counts.get("plant step"):
        raise SystemExit(f"{path}: no samples of the plant's step under {timed}'s AdvanceTo")
    return counts, phases


def report(closed_path, replay_path):
    (closed, closed_phases), (replay, replay_phases) = (shares(closed_path, TIMED["closed"]),
                                                        shares(replay_path, TIMED["replay"]))
    in_p = {name: {k: v / c["plant step"] for k, v in c.items()} for name, c in (("closed", closed), ("replay", replay))}
    rows = sorted(set(closed) | set(replay), key=lambda k: -in_p["closed"].get(k, 0))
    lines = [f"samples under AdvanceTo: closed loop {sum(closed.values())}, replay {sum(replay.values())}", "",
             "| in | closed loop, share | replay, share | closed loop, x P | replay, x P |", "|---|---|---|---|---|"]
    for k in rows:
        lines.append(f"| {k} | {closed.get(k, 0) / sum(closed.values()):.1%} | {replay.get(k, 0) / sum(replay.values()):.1%} "
                     f"| {in_p['closed'].get(k, 0):.3f} | {in_p['replay'].get(k, 0):.3f} |")
    total_c, total_r = sum(in_p["closed"].values()), sum(in_p["replay"].values())
    python_c = sum(v for k, v in in_p["closed"].items() if k.startswith("python"))
    python_r = sum(v for k, v in in_p["replay"].items() if k.startswith("python"))
    lines += ["", f"total: closed loop {total_c:.3f} P, replay {total_r:.3f} P: predicted closed loop / replay "
              f"{total_r / total_c:.3f}",
              f"the closed loop's extra {total_c - total_r:.3f} P: Python {python_c - python_r:.3f} P, "
              f"framework {in_p['closed'].get('framework', 0) - in_p['replay'].get('framework', 0):.3f} P",
              "", "the framework by the simulator's phase (x P; the largest 10 of the closed loop's):", "",
              "| phase | closed loop | replay |", "|---|---|---|"]
    for name, n in closed_phases.most_common(10):
        lines.append(f"| {name} | {n / closed['plant step']:.3f} | {replay_phases.get(name, 0) / replay['plant step']:.3f} |")
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    commands = parser.add_subparsers(dest="command", required=True)
    run_parser = commands.add_parser("run", help="the workload to sample")
    run_parser.add_argument("mode", choices=sorted(TIMED))
    run_parser.add_argument("--skill", type=Path, required=True)
    run_parser.add_argument("--rounds", type=int, default=3)
    split_parser = commands.add_parser("split", help="the two samples' shares")
    split_parser.add_argument("closed", type=Path)
    split_parser.add_argument("replay", type=Path)
    split_parser.add_argument("-o", "--out", type=Path)
    args = parser.parse_args()
    if args.command == "run":
        run(args.mode, args.skill, args.rounds)
    else:
        text = report(args.closed, args.replay)
        print(text)
        write_report(args.out, text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
