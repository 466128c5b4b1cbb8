"""Where a contact decided before the touch was decided: re-runs a campaign's episodes whose first
contact decision came before the blade first touched the stack (analysis/switch_timing.py's
"decided before the touch") and prints, from the simulator's truth, when the blade first touched
the object and the stack against the decision: a blade come down on the object's top touches it
first (the switcher is right that something pushed the blade up); a decision in the air has no
touch before it. Each re-run's record is checked against the campaign's, field by field (all
but the wall time and the fields logged since: equal when the code is the campaign's).

    python benchmarks/early_contacts.py benchmarks/results/standard_seed0_100 [--skill report/skill.npz] [--ablation full]

The campaign's spec and draws come from its results.json (its skill and ablation too, unless
--skill, --ablation: the folders made with 5b1afc7's variant `derived-press-gain` are today's
`full`).
"""

import argparse
import json
import sys
from pathlib import Path

from drake_lfd.analysis.campaign_report import campaign_results_file
from drake_lfd.analysis.switch_timing import decided_before_the_touch
from drake_lfd.app.campaign import draw_episodes, run_spec
from drake_lfd.app.campaign_spec import spec_of_results


def _ms(t):
    return "never" if t is None else f"{1000.0 * t:.0f}"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folder", type=Path, help="campaign folder (results.json)")
    parser.add_argument("--skill", help="skill file (default: the campaign's)")
    parser.add_argument("--ablation", help="the controller's ablation (default: the campaign's)")
    args = parser.parse_args(argv)
    results = json.loads(campaign_results_file(args.folder).read_text())
    spec = spec_of_results(results, skill=args.skill, ablation=args.ablation)
    draws = {draw.index: draw for draw in draw_episodes(spec)}
    early = decided_before_the_touch(results["episodes"])
    print(f"{args.folder.name}: {len(early)} first contact decisions before the blade touched the stack\n")
    print("| episode | object | picked | decided, ms | the blade first touched the object, ms | ... the stack, ms | "
          "on the object | the rest of the record as the campaign's |")
    print("|---|---|---|---|---|---|---|---|")
    on_object = same = 0
    for episode in early:
        record = json.loads(json.dumps(run_spec(spec, draws[episode["index"]])))
        touch = record.get("true_object_touch_s")
        on = touch is not None and touch <= record["executed_slide_s"]
        equal = all(record.get(k) == episode.get(k) for k in episode if k != "wall_time")
        on_object, same = on_object + on, same + equal
        print(f"| {episode['index']} | {episode['object']} | {'yes' if record['success'] else 'no'} | "
              f"{_ms(record['executed_slide_s'])} | {_ms(touch)} | {_ms(record['true_touch_s'])} | "
              f"{'yes' if on else 'no'} | {'yes' if equal else 'NO'} |")
    print(f"\n{on_object} of {len(early)} decided once the blade had touched the object; "
          f"{len(early) - on_object} in the air; {same} of {len(early)} records as the campaign's")
    return 0


if __name__ == "__main__":
    sys.exit(main())
