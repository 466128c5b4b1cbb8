"""The guard descent's speed, tried on a campaign's episodes: each episode of FOLDER's spec (its
draws; the shipped controller otherwise) run again with the guard descent at --speed in the first
attempt and --retry-speed in a retry (default: --speed, every attempt alike), one line per
episode against its record: picked, the first contact decision's delay after the blade touched
the stack (ms; negative: before, on the object), retries, outcome, highest force, the belief's
frame accuracy (new / recorded).

    python benchmarks/guard_speed_trial.py FOLDER --speed 0.05 [--retry-speed 0.02] --skill report/skill.npz
        (--episodes 55,79,91 | --late)

--late: the episodes whose contact was decided 40 ms or more after the touch.
"""

import argparse
import dataclasses as dc
import json
import multiprocessing
import sys

import drake_lfd.app.ablations as ablations
from drake_lfd.app.campaign import draw_episodes, run_spec
from drake_lfd.app.campaign_spec import spec_of_results

_ablated = ablations.ablated_options


def _delay_ms(record):
    if record.get("executed_slide_s") is None or record.get("true_touch_s") is None:
        return None
    return round(1000.0 * (record["executed_slide_s"] - record["true_touch_s"]))


def _run(job):
    spec, draw, speed, retry_speed = job
    # In the worker (spawned): the spec's controller with the guard descent's speeds replaced.
    ablations.ablated_options = lambda name, options: dc.replace(
        _ablated(name, options), sequencer=dc.replace(_ablated(name, options).sequencer, guard_speed=speed,
                                                      retry_guard_speed=retry_speed))
    return run_spec(spec, draw)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folder")
    parser.add_argument("--speed", type=float, required=True)
    parser.add_argument("--retry-speed", type=float)
    parser.add_argument("--skill", required=True)
    which = parser.add_mutually_exclusive_group(required=True)
    which.add_argument("--episodes", help="indices, comma-separated")
    which.add_argument("--late", action="store_true")
    args = parser.parse_args(argv)
    results = json.loads(open(f"{args.folder}/results.json").read())
    spec = spec_of_results(results, skill=args.skill)
    draws = {draw.index: draw for draw in draw_episodes(spec)}
    records = {record["index"]: record for record in results["episodes"]}
    if args.late:
        indices = [i for i, r in records.items() if (_delay_ms(r) or 0) >= 40]
    else:
        indices = [int(i) for i in args.episodes.split(",")]
    retry_speed = args.speed if args.retry_speed is None else args.retry_speed
    print(f"{args.folder}: guard descent {args.speed} m/s, in a retry {retry_speed} m/s")
    jobs = [(spec, draws[i], args.speed, retry_speed) for i in indices]
    with multiprocessing.get_context("spawn").Pool(2) as pool:
        for new in pool.imap(_run, jobs):
            old = records[new["index"]]
            print(f"{new['index']:3d} {new['object']:12s} picked {old['success']}->{new['success']} "
                  f"contact delay {_delay_ms(old)}->{_delay_ms(new)} ms retries {old['retries']}->{new['retries']} "
                  f"{new['outcome']}: {new['reason']}; max force {new['max_force_N']:.1f} N; frame accuracy "
                  f"{new.get('hmm_frame_accuracy', 0):.3f} / {old.get('hmm_frame_accuracy', 0):.3f}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
