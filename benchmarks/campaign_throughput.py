"""Benchmark: campaign throughput (episodes per minute) with 1 and 2 workers, on the local process
pool and on a local Ray cluster, the same episodes (the standard spec's first N) each time, and
the 2-worker scaling efficiency (rate with 2 / (2 x rate with 1); target >= 0.85 for both).
Run it on an otherwise idle machine: it measures the cores.

    python benchmarks/campaign_throughput.py --skill report/skill.npz [--episodes 8] [--out DIR]
"""

import argparse
import json
import sys
import time
from pathlib import Path

from drake_lfd.app.campaign import draw_episodes
from drake_lfd.app.campaign_backends import iter_episodes
from drake_lfd.app.campaign_ray import start_local_cluster
from drake_lfd.app.campaign_spec import CampaignSpec


def rate(spec, episodes, backend, workers):
    """(episodes per minute, outcomes by index) of one pass over the episodes. A Ray cluster of
    `workers` CPUs is started as a campaign starts it (`start_local_cluster`) before the clock and
    stopped after; the pool's (and Ray's) worker processes start, and load the skill, on the clock."""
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


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skill", required=True)
    parser.add_argument("--episodes", type=int, default=8)
    parser.add_argument("--out", type=Path, default=Path("benchmarks/results/campaign_throughput"))
    args = parser.parse_args()
    spec = CampaignSpec(skill=str(Path(args.skill).resolve()), episodes=args.episodes).validate()
    episodes = draw_episodes(spec)
    rows, outcomes = [], {}
    for backend in ("local", "ray"):
        for workers in (1, 2):
            per_minute, outcome = rate(spec, episodes, backend, workers)
            outcomes[f"{backend}-{workers}"] = outcome
            rows.append({"backend": backend, "workers": workers, "episodes_per_minute": per_minute})
            print(rows[-1], flush=True)
    for backend in ("local", "ray"):
        one, two = (r["episodes_per_minute"] for r in rows if r["backend"] == backend)
        rows.append({"backend": backend, "workers": "2 vs 1", "episodes_per_minute": two / (2 * one)})
    same = len({json.dumps(o, sort_keys=True) for o in outcomes.values()}) == 1
    lines = ["| backend | workers | episodes per minute (or 2-worker efficiency) |", "|---|---|---|"]
    lines += [f"| {r['backend']} | {r['workers']} | {r['episodes_per_minute']:.3f} |" for r in rows]
    text = "\n".join(lines) + (f"\n\n{args.episodes} episodes of the standard spec (seed 0) per row; the same outcomes "
                               f"in every row: {same}. The worker processes' start and skill load are timed; Ray's cluster start "
                               "is not.\n")
    print(text)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "campaign_throughput.md").write_text(text)
    (args.out / "campaign_throughput.json").write_text(json.dumps({"rows": rows, "same_outcomes": same}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
