"""Which stage of the robot driver's command path a campaign's failures come from: re-runs the
failed episodes of a campaign made through it (the spec's command_interface, e.g.
examples/campaigns/robot_driver.yaml) with each stage alone, the driver's low-pass without
libfranka's rate limiter and the limiter without the low-pass, on the campaign's controller.

    python benchmarks/driver_stages.py benchmarks/results/robot_driver/no-command-shaping [-o FILE]

The campaign's spec, skill, ablation and draws come from its results.json.
"""

import argparse
import dataclasses as dc
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from report_file import write_report  # noqa: E402

from drake_lfd.analysis.campaign_report import campaign_results_file  # noqa: E402
from drake_lfd.app.campaign import draw_episodes, run_spec  # noqa: E402
from drake_lfd.app.campaign_spec import spec_of_results  # noqa: E402
from drake_lfd.station.scenario import NO_LOW_PASS_HZ  # noqa: E402


def _row(label, index, record):
    return (f"| {index} {record['object']} | {label} | {'picked' if record['success'] else record['reason']} | "
            f"{record['attempts']} | {'yes' if record['stopped_safely'] else 'no'} | {record['max_force_N']:.1f} | "
            f"{1e3 * record['force_over_limit_s']:.0f} | {record['joint_speed_ratio']:.2f} |")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folder", type=Path, help="campaign folder (results.json)")
    parser.add_argument("-o", "--out", type=Path, help="write the table here too")
    args = parser.parse_args(argv)
    results = json.loads(campaign_results_file(args.folder).read_text())
    spec = spec_of_results(results)
    interface = spec.command_interface
    if not interface.active():
        raise SystemExit(f"{args.folder}: made without a driver command path (its spec's command_interface)")
    stages = (("the driver's path", interface), ("its low-pass alone", dc.replace(interface, limit_rate=False)),
              ("its limiter alone", dc.replace(interface, low_pass_hz=NO_LOW_PASS_HZ)))
    lines = ["| episode | command path | outcome | attempts | stopped safely | highest force, N | "
             "ms over the force limit | highest joint speed / limit |", "|---|---|---|---|---|---|---|---|"]
    for record in (r for r in results["episodes"] if not r["success"]):
        index = record["index"]
        lines.append(_row(stages[0][0] + " (the campaign's)", index, record))
        for label, stage in stages[1:]:
            staged = dc.replace(spec, command_interface=stage)
            lines.append(_row(label, index, run_spec(staged, draw_episodes(staged)[index])))
            print(lines[-1], flush=True)
    text = f"{args.folder} (ablation {spec.ablation}): its failures, each stage of the driver's path alone\n\n" + "\n".join(lines) + "\n"
    print(text)
    write_report(args.out, text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
