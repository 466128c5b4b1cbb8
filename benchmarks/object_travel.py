"""Where the object went: re-runs a campaign's episodes and prints, from the simulator's truth,
where the object's centre lies along W x (the slide's direction) behind the stack's near edge
(its frame K's origin) at each attempt's start and end, and how its height changed, with each record checked equal to the campaign's (every field
both hold but the wall time).

    python benchmarks/object_travel.py benchmarks/results/standard_seed0_100 95 [INDEX ...] [--skill S] [--ablation NAME]

An attempt ends at a RETRY or STOP; the first starts at 0 s, the others at their "approach runs
again" event.
"""

import argparse
import dataclasses as dc
import json
import sys
from pathlib import Path

import numpy as np

from drake_lfd.analysis.campaign_report import campaign_results_file
from drake_lfd.app.campaign import draw_episodes, episode_run
from drake_lfd.app.campaign_spec import spec_of_results
from drake_lfd.app.run_loop import run_summary
from drake_lfd.io.skill_file import load_skill

OBJECT_X, OBJECT_Z = 4, 6   # the object log's [quaternion (4), position (3), ...]


def attempt_bounds(events, end_time):
    """[(start, end)] s of each attempt from the supervisor's events."""
    starts = [0.0] + [t for t, kind, reason in events if kind == "RUN" and "approach runs again" in reason]
    ends = [t for t, kind, _ in events if kind in ("RETRY", "STOP")]
    return [(s, ends[k] if k < len(ends) else end_time) for k, s in enumerate(starts)]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folder", type=Path)
    parser.add_argument("indices", type=int, nargs="+")
    parser.add_argument("--skill", help="skill file (default: the campaign's)")
    parser.add_argument("--ablation", help="the controller's ablation (default: the campaign's; a folder of the "
                                           "controller before the empty-slide check: no-slide-check)")
    args = parser.parse_args(argv)
    results = json.loads(campaign_results_file(args.folder).read_text())
    spec = spec_of_results(results, skill=args.skill, ablation=args.ablation)
    skill = load_skill(spec.skill)
    draws = {draw.index: draw for draw in draw_episodes(spec)}
    records = {record["index"]: record for record in results["episodes"]}
    print("| episode | object | attempt | s | the object's centre behind the stack's near edge, mm: start → end | "
          "object's height change, mm | the rest of the record as the campaign's |")
    print("|---|---|---|---|---|---|---|")
    for index in args.indices:
        run = episode_run(spec, draws[index], skill)
        fresh = json.loads(json.dumps({**dc.asdict(draws[index]), **run_summary(run)}))
        same = all(records[index][k] == fresh[k] for k in records[index] if k in fresh and k != "wall_time")
        t, pose = run.logs["object"]
        edge_x = draws[index].stack_position[0]
        for k, (start, end) in enumerate(attempt_bounds(run.events, float(t[-1]))):
            a, b = (min(np.searchsorted(t, s), len(t) - 1) for s in (start, end))
            print(f"| {index} | {draws[index].object} | {k + 1} | {start:.1f}–{end:.1f} | "
                  f"{1e3 * (pose[a, OBJECT_X] - edge_x):.0f} → {1e3 * (pose[b, OBJECT_X] - edge_x):.0f} | "
                  f"{1e3 * (pose[b, OBJECT_Z] - pose[a, OBJECT_Z]):+.0f} | {'yes' if same else 'no'} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
