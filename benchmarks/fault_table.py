"""The fault campaigns' table: per condition (a campaign folder each) success with Wilson 95 %,
and for every failure whether the arm was kept safe (the run summaries' safety fields,
app/run_safety.py): the force above the supervisor's limit for at most one control period, no
joint position or velocity limit passed, complete logs; and in how many episodes the diff IK
had a step without a solution (held before 69fc321, braked since; "-" for results recorded before the field).

    python benchmarks/fault_table.py runs/faults/* [-o benchmarks/results/faults/faults.md]
"""

import argparse
import sys
from pathlib import Path

from drake_lfd.app.campaign import wilson_interval
from drake_lfd.io.campaign_results import read_results
from drake_lfd.io.tables import markdown_table

sys.path.insert(0, str(Path(__file__).resolve().parent))
from report_file import write_report  # noqa: E402

COLUMNS = [("condition", "condition"), ("episodes", "episodes"), ("successes", "successes"), ("rate", "rate"),
           ("lo", "95 % lo"), ("hi", "95 % hi"), ("failures", "failure reasons"), ("unsafe", "unsafe (all episodes)"),
           ("unsafe_failures", "failures not stopped safely"), ("force_over_ms", "longest force over limit (ms)"),
           ("margin", "least joint margin (rad)"), ("speed", "highest joint speed / limit"),
           ("incomplete", "incomplete logs"), ("diff_ik_holds", "diff IK without a solution (episodes)")]


def condition_row(folder):
    _, episodes = read_results(Path(folder) / "results.json")
    k = sum(bool(e["success"]) for e in episodes)
    lo, hi = wilson_interval(k, len(episodes))
    failed = [e for e in episodes if not e["success"]]
    reasons = {}
    for e in failed:
        reasons[e["reason"]] = reasons.get(e["reason"], 0) + 1
    return {"condition": Path(folder).name, "episodes": len(episodes), "successes": k, "rate": k / len(episodes),
            "lo": lo, "hi": hi, "failures": "; ".join(f"{r} ({n})" for r, n in sorted(reasons.items())) or "-",
            "unsafe": sum(not e["stopped_safely"] for e in episodes),
            "unsafe_failures": sum(not e["stopped_safely"] for e in failed),
            "force_over_ms": 1e3 * max(e["force_over_limit_s"] for e in episodes),
            "margin": min(e["joint_margin_rad"] for e in episodes),
            "speed": max(e["joint_speed_ratio"] for e in episodes),
            "incomplete": sum(not e["logs_complete"] for e in episodes),
            "diff_ik_holds": (sum(any(status == "no solution" for _, status in e["diff_ik_failures"]) for e in episodes)
                              if all("diff_ik_failures" in e for e in episodes) else "-")}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folders", nargs="+", type=Path)
    parser.add_argument("-o", "--out", type=Path)
    args = parser.parse_args()
    folders = [f for f in args.folders if f.is_dir()]   # a shell glob also brings faults.md
    text = markdown_table([condition_row(f) for f in folders], COLUMNS) + "\n"
    print(text)
    write_report(args.out, text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
