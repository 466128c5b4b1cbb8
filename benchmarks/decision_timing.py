"""When the executed switches came against the simulator's true phase, per campaign.

    python benchmarks/decision_timing.py benchmarks/results/ablations/{full,oracle,full-inertia}

From each campaign's results file (results.json, or the older episodes.json) (the run summaries' true_touch_s, executed_slide_s,
true_on_blade_s, executed_lift_s; campaigns made before these fields were logged are skipped):
the contact decision after the blade's first touch of the stack (ms; negative: decided in the
air; its 95th percentile and how many within 30 ms), the lift after the object came to rest on
the blade (s; the learned slide plays its remainder first; how many lifted before), and how many
episodes the contact force guard held back. First attempts only
(a retry's switches are not compared with the first touch).
"""

import json
import sys
from pathlib import Path

import numpy as np

from drake_lfd.analysis.campaign_report import campaign_results_file


CONTACT_WITHIN_MS = 30.0  # issue #12's target: the contact decided within 30 ms of the touch


def timing_row(name, episodes):
    first = [e for e in episodes if e.get("true_touch_s") is not None and e.get("executed_slide_s") is not None
             and e["attempts"] == 1]
    if not first:
        return None
    contact = 1000.0 * np.array([e["executed_slide_s"] - e["true_touch_s"] for e in first])
    lifts = np.array([e["executed_lift_s"] - e["true_on_blade_s"] for e in first
                      if e.get("executed_lift_s") is not None and e.get("true_on_blade_s") is not None])
    guarded = sum(e.get("contact_guard_s", 0.0) > 0 for e in episodes)
    in_air = int(np.sum(contact < 0))
    within = int(np.sum((contact >= 0) & (contact <= CONTACT_WITHIN_MS + 1e-6)))
    lift = f"{np.median(lifts):.2f} ({lifts.min():.2f} … {lifts.max():.2f})" if len(lifts) else "-"
    lift_early = int(np.sum(lifts < 0))
    return (f"| {name} | {len(first)} | {np.median(contact):.0f} ({contact.min():.0f} … {contact.max():.0f}) | "
            f"{np.percentile(contact, 95):.0f} | {within} ({100.0 * within / len(first):.0f} %) | "
            f"{in_air} | {lift} | {lift_early} | {guarded} |")


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    lines = ["| campaign | first-attempt episodes | contact decided after the touch, ms: median (min … max) | "
             "p95 (ms) | within 30 ms | decided before the touch | "
             "lift after the object rests on the blade, s: median (min … max) | lifted before it rests | "
             "episodes the contact force guard held |", "|---|---|---|---|---|---|---|---|---|"]
    for folder in map(Path, argv):
        row = timing_row(folder.name, json.loads(campaign_results_file(folder).read_text())["episodes"])
        if row:
            lines.append(row)
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
