"""Why a contact decision came late: re-runs a campaign's first-attempt episodes whose contact
was decided more than 30 ms after the blade's first touch, and prints the true blade-stack
force (the simulator's) from the touch to the decision: a bounce shows as a force under the
touch threshold in between (the blade left the stack), a light touch as a force that stays on.

    python benchmarks/late_contacts.py benchmarks/results/standard_seed0_100 [--skill report/skill.npz]

The campaign's spec and draws come from its results.json; the code is the checkout's (each
re-run's delay is printed beside the campaign's: they agree when the code is the campaign's).
"""

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from drake_lfd.analysis.campaign_report import campaign_results_file
from drake_lfd.app.campaign import draw_episodes, episode_run
from drake_lfd.app.campaign_spec import spec_of_results
from drake_lfd.execution.oracle import TOUCH_FORCE
from drake_lfd.io.skill_file import load_skill

LATE_MS = 30.0


def late_episodes(episodes):
    return [e for e in episodes if e["attempts"] == 1 and e.get("true_touch_s") is not None
            and e.get("executed_slide_s") is not None
            and 1000.0 * (e["executed_slide_s"] - e["true_touch_s"]) > LATE_MS + 1e-6]


def touch_to_decision(spec, draw, skill):
    """(delay ms, true force N from the first touch to the contact decision) of one re-run."""
    run = episode_run(spec, draw, skill)
    t, truth = run.logs["truth_phase"]
    t_primitive, primitive = run.logs["primitive"]
    touch, decided = np.argmax(truth[:, 0] >= TOUCH_FORCE), t_primitive[np.argmax(primitive[:, 0] >= 2)]
    force = truth[touch:np.searchsorted(t, decided) + 1, 0]
    return 1000.0 * (decided - t[touch]), force


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folder", type=Path, help="campaign folder (results.json)")
    parser.add_argument("--skill", help="skill file (default: the campaign's)")
    args = parser.parse_args(argv)
    results = json.loads(campaign_results_file(args.folder).read_text())
    spec = spec_of_results(results)
    skill = load_skill(args.skill or spec.skill)
    draws = {draw.index: draw for draw in draw_episodes(spec)}
    late = late_episodes(results["episodes"])
    print(f"{args.folder.name}: {len(late)} first attempts decided > {LATE_MS:.0f} ms after the touch\n")
    print("| episode | object | delay, ms (campaign / re-run) | true force from touch to decision, N: min / median / max | the blade left the stack |")
    print("|---|---|---|---|---|")
    bounced = 0
    for episode in late:
        delay, force = touch_to_decision(spec, draws[episode["index"]], skill)
        left = bool(np.any(force < TOUCH_FORCE))
        bounced += left
        logged = 1000.0 * (episode["executed_slide_s"] - episode["true_touch_s"])
        print(f"| {episode['index']} | {episode['object']} | {logged:.0f} / {delay:.0f} | "
              f"{force.min():.1f} / {np.median(force):.1f} / {force.max():.1f} | {'yes' if left else 'no'} |")
    print(f"\n{bounced} of {len(late)} left the stack between the touch and the decision (force < {TOUCH_FORCE} N)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
