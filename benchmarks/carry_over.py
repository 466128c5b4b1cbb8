"""A campaign folder re-made on today's code, running again only the episodes a change can reach.

The episodes of an earlier campaign folder whose supervisor events match --rerun (a regular
expression over "KIND: reason"; by default any retry: the push back follows a slide that lifted
nothing, and every retry's approach waits for its time) or that ran out of time (the run's
duration counts the pushes) run again on today's code, and with --rerun-slide-from S those whose
first contact was decided at or after S s, or never (a change past the learned approach's end,
such as the guard descent's), and with --rerun-joint-margin-below M those whose joints came
nearer than M rad to a position limit (a change to the joint limits' handling, which cannot act
on a run that stayed farther: the diff IK's position bound is looser than its velocity bound
there). The others are carried over
from the folder; --verify N of them (evenly spaced; with bounds, the nearest them) run again first and must equal their
records in every field both hold but the wall time (fields logged since are new), or nothing is
written. The new results.json names the folder, the commit and the episodes carried
("carried_over" in its header, "carried_from" in each carried record), then the report as
`drake-lfd campaign` writes it.

    python benchmarks/carry_over.py OLD_FOLDER OUT_FOLDER --skill report/skill.npz [--ablation NAME] [--verify 2]
                                    [--rerun-slide-from S] [--rerun-joint-margin-below M]

The spec and draws come from OLD_FOLDER/results.json (its ablation too, unless --ablation: the
folders made with 5b1afc7's variant `derived-press-gain` are today's `full`).
"""

import argparse
import json
import re
import sys
from pathlib import Path

import numpy as np

from drake_lfd.analysis.campaign_folder import results_header
from drake_lfd.analysis.campaign_report import COLUMNS, campaign_results_file, write_campaign_report
from drake_lfd.app.campaign import draw_episodes, summarize
from drake_lfd.app.campaign_backends import iter_episodes
from drake_lfd.app.campaign_spec import spec_of_results
from drake_lfd.errors import ConfigError
from drake_lfd.io.campaign_results import RESULTS_FILE, write_results

ANY_RETRY = r"^RETRY: "


def reached(record, pattern):
    """The episode's record has a supervisor event matching `pattern` ("KIND: reason"), or its
    run ended at the run's duration."""
    return record["outcome"] == "duration" or \
        any(re.search(pattern, f"{kind}: {reason}") for _, kind, reason in record["events"])


def slide_from(record, time):
    """The episode's first contact decision came at or after `time` s, or never (None: no bound)."""
    return time is not None and (record.get("executed_slide_s") is None or record["executed_slide_s"] >= time)


def near_joint_limit(record, margin):
    """The episode's joints came nearer than `margin` rad to a position limit (None: no bound)."""
    return margin is not None and record["joint_margin_rad"] < margin


def differing_fields(old, new):
    """The fields both records hold (but the wall time) whose values differ, as JSON values (a
    fresh record's tuples are the file's lists)."""
    new = json.loads(json.dumps(new))
    return [key for key in old if key in new and key != "wall_time" and old[key] != new[key]]


def evenly_spaced(indices, n):
    """n of `indices` (sorted), evenly spaced; all of them when there are no more than n."""
    indices = sorted(indices)
    if len(indices) <= n:
        return indices
    return [indices[int(round(k))] for k in np.linspace(0, len(indices) - 1, n)]


def verified_episodes(records, carried, n, slide_from_s=None, joint_margin=None):
    """n of the carried episodes' indices to run again: evenly spaced, or the n nearest the
    bounds (those a bound set too tight gets wrong first), taken in turn from each bound: the
    ones decided last for a bound on the slide's time, the ones nearest a joint limit for one
    on the joints' margin."""
    orders = ([sorted(carried, key=lambda i: -records[i]["executed_slide_s"])] if slide_from_s is not None else []) + \
        ([sorted(carried, key=lambda i: records[i]["joint_margin_rad"])] if joint_margin is not None else [])
    if not orders:
        return evenly_spaced(carried, n)
    chosen = []
    for rank in range(len(carried)):
        for order in orders:
            if len(chosen) < n and order[rank] not in chosen:
                chosen.append(order[rank])
    return sorted(chosen)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("old", type=Path, help="the earlier campaign folder (results.json)")
    parser.add_argument("out", type=Path, help="the folder to write")
    parser.add_argument("--skill", help="skill file (default: the campaign's)")
    parser.add_argument("--ablation", help="the controller's ablation (default: the campaign's)")
    parser.add_argument("--rerun", default=ANY_RETRY, help=f"events that make an episode run again ({ANY_RETRY!r})")
    parser.add_argument("--rerun-slide-from", type=float, metavar="S",
                        help="also the episodes whose first contact was decided at or after S s, or never (a change "
                             "past the learned approach's end); the verified carried ones are then those decided last")
    parser.add_argument("--rerun-joint-margin-below", type=float, metavar="M",
                        help="also the episodes whose joints came nearer than M rad to a position limit")
    parser.add_argument("--verify", type=int, default=2, help="carried episodes run again and checked equal (2)")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args(argv)
    old = json.loads(campaign_results_file(args.old).read_text())
    spec = spec_of_results(old, skill=args.skill, ablation=args.ablation)
    records = {record["index"]: record for record in old["episodes"]}
    if sorted(records) != list(range(spec.episodes)):
        raise ConfigError(f"{args.old}: not a complete campaign ({len(records)} of {spec.episodes} episodes)")
    rerun = sorted(i for i, record in records.items()
                   if reached(record, args.rerun) or slide_from(record, args.rerun_slide_from)
                   or near_joint_limit(record, args.rerun_joint_margin_below))
    verified = verified_episodes(records, set(records) - set(rerun), args.verify, args.rerun_slide_from,
                                 args.rerun_joint_margin_below)
    draws = {draw.index: draw for draw in draw_episodes(spec)}
    # The verified episodes first: a carry-over that cannot hold fails before the long re-runs.
    fresh = {record["index"]: record for record in
             iter_episodes(spec, [draws[i] for i in verified], workers=args.workers)}
    for i in verified:
        differ = differing_fields(records[i], fresh[i])
        if differ:
            raise ConfigError(f"{args.old}: episode {i} is not what its record says on today's code "
                              f"({', '.join(differ)} differ): nothing written")
    fresh.update({record["index"]: record for record in
                  iter_episodes(spec, [draws[i] for i in rerun], workers=args.workers)})
    old_code = old.get("code") or {}
    episodes = [fresh[i] if i in rerun else {**records[i], "carried_from": old_code.get("commit")}
                for i in sorted(records)]
    header = {**results_header(spec),
              "carried_over": {"folder": str(args.old), "code": old_code, "environment": old.get("environment"),
                               "skill": old.get("skill"),
                               "rerun_pattern": args.rerun, "rerun_slide_from_s": args.rerun_slide_from,
                               "rerun_joint_margin_below_rad": args.rerun_joint_margin_below,
                               "rerun": rerun, "verified": verified}}
    args.out.mkdir(parents=True, exist_ok=True)
    rows = summarize(episodes)
    write_results(args.out / RESULTS_FILE, header, episodes, complete=True)
    write_campaign_report(args.out, rows, COLUMNS, header, episodes)
    before = sum(bool(records[i]["success"]) for i in records)
    after = sum(bool(e["success"]) for e in episodes)
    print(f"{args.out}: ran {len(rerun)} episodes again ({rerun}), verified {len(verified)} carried ones "
          f"({verified}) equal; success {before} -> {after} of {len(episodes)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
