"""Benchmark: campaign throughput (episodes per minute) with 1 and 2 workers, on the local process
pool and on a local Ray cluster, the same episodes (the standard spec's first N) each time, and
the 2-worker scaling efficiency (rate with 2 / (2 x rate with 1); target >= 0.85 for both).
`--rounds` interleaved rounds, each running every backend with 1 and 2 workers back to back (the
order of 1 and 2 alternating between rounds), each round's efficiency from its own pair: a
shared machine's load drifts over minutes, and single passes of each row paired an idle minute
with a loaded one (Ray's efficiency 0.98 and 0.81 in two runs of the same code). The figures are
the medians over the rounds. Each pass runs in a new Python process, as a campaign runs from a new
CLI process. Run it on an otherwise idle machine: it measures the cores.

    python benchmarks/campaign_throughput.py --skill report/skill.npz [--episodes 8] [--rounds 3] [--out DIR]
"""

import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

from drake_lfd.app.campaign import draw_episodes
from drake_lfd.app.campaign_backends import iter_episodes
from drake_lfd.app.campaign_ray import start_local_cluster
from drake_lfd.app.campaign_spec import CampaignSpec


def rate(spec, episodes, backend, workers):
    """(episodes per minute, outcomes by index) of one pass over the episodes, in this process. A
    Ray cluster of `workers` CPUs is started as a campaign starts it (`start_local_cluster`) before
    the clock and stopped after; the pool's (and Ray's) worker processes start, and load the
    skill, on the clock."""
    if backend == "ray":
        import ray

        start_local_cluster(workers)
    try:
        started = time.perf_counter()
        records = list(iter_episodes(spec, episodes, backend, workers))
        minutes = (time.perf_counter() - started) / 60.0
    finally:
        if backend == "ray":
            ray.shutdown()
    return len(records) / minutes, {r["index"]: r["success"] for r in records}


def rate_in_a_fresh_process(args, backend, workers):
    """`rate` run by this script in a new Python process, as a campaign runs from a new CLI
    process: nothing carried over from the measurements before (a process pool forked after Ray
    had run in its parent lost a worker)."""
    out = subprocess.run([sys.executable, __file__, "--skill", args.skill, "--episodes", str(args.episodes),
                          "--measure", backend, str(workers)], check=True, capture_output=True, text=True).stdout
    found = json.loads(out.strip().splitlines()[-1])
    return found["episodes_per_minute"], {int(k): v for k, v in found["outcomes"].items()}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skill", required=True)
    parser.add_argument("--episodes", type=int, default=8)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--out", type=Path, default=Path("benchmarks/results/campaign_throughput"))
    parser.add_argument("--measure", nargs=2, metavar=("BACKEND", "WORKERS"), help=argparse.SUPPRESS)
    args = parser.parse_args()
    spec = CampaignSpec(skill=str(Path(args.skill).resolve()), episodes=args.episodes).validate()
    episodes = draw_episodes(spec)
    if args.measure:   # one measurement, for rate_in_a_fresh_process
        per_minute, outcome = rate(spec, episodes, args.measure[0], int(args.measure[1]))
        print(json.dumps({"episodes_per_minute": per_minute, "outcomes": outcome}))
        return 0
    rounds, outcomes = [], {}
    for k in range(args.rounds):
        measured = {}
        for backend in ("local", "ray"):
            for workers in ((1, 2) if k % 2 == 0 else (2, 1)):
                per_minute, outcome = rate_in_a_fresh_process(args, backend, workers)
                outcomes[f"{backend}-{workers}-{k}"] = outcome
                measured[f"{backend}-{workers}"] = per_minute
                print({"round": k, "backend": backend, "workers": workers, "episodes_per_minute": per_minute},
                      flush=True)
        rounds.append(measured)
    rows = [{"backend": backend, "workers": workers,
             "episodes_per_minute": statistics.median(r[f"{backend}-{workers}"] for r in rounds)}
            for backend in ("local", "ray") for workers in (1, 2)]
    efficiency = {backend: [r[f"{backend}-2"] / (2 * r[f"{backend}-1"]) for r in rounds] for backend in ("local", "ray")}
    rows += [{"backend": backend, "workers": "2 vs 1", "episodes_per_minute": statistics.median(efficiency[backend]),
              "rounds": efficiency[backend]} for backend in ("local", "ray")]
    same = len({json.dumps(o, sort_keys=True) for o in outcomes.values()}) == 1
    lines = ["| backend | workers | episodes per minute (or 2-worker efficiency), median of the rounds | each round |",
             "|---|---|---|---|"]
    for r in rows:
        each = r["rounds"] if "rounds" in r else [x[f"{r['backend']}-{r['workers']}"] for x in rounds]
        lines.append(f"| {r['backend']} | {r['workers']} | {r['episodes_per_minute']:.3f} | "
                     f"{', '.join(f'{x:.3f}' for x in each)} |")
    text = "\n".join(lines) + (f"\n\n{args.episodes} episodes of the standard spec (seed 0) per row, {args.rounds} "
                               f"interleaved rounds, each row's pass in a new process; the same outcomes in every row: {same}. "
                               "The worker processes' start and skill load are timed; Ray's cluster start is not.\n")
    print(text)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "campaign_throughput.md").write_text(text)
    (args.out / "campaign_throughput.json").write_text(json.dumps({"rows": rows, "rounds": rounds,
                                                                   "same_outcomes": same}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
