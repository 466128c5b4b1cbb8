"""A diff IK step without a solution, braked or held, in the closed loop: plate 13 of teacher
session 7's injected misses, whose second retry had a QP step OSQP's default cap (4000 iterations)
left without a solution, with the controller of the time (its retry after a run-out kept its aim:
the ablation `keep-aim-after-run-out`; today's aims 5 mm further and its retry has no such step).
The episode runs three times in this process: with the cap as shipped (16000; steps without a
solution braked: execution/ik_step.py), with the cap at 4000 and the step braked, and with the cap
at 4000 and the step held as Drake's DifferentialInverseKinematicsIntegrator holds it (the
controller before 69fc321). Each row: the outcome, the diff IK's failed steps, the highest force
and the safety record.

    python benchmarks/held_step_brake.py [-o benchmarks/results/held_step_brake/plate_13.md]

The spec and draws come from `benchmarks/results/teacher_seed7/inject_miss_seed11_60/results.json`,
the skill from `benchmarks/results/teacher_seed7/recipe/skill.npz`.
"""

import argparse
import json
import sys
from pathlib import Path
from unittest import mock

import numpy as np

import drake_lfd.systems.diff_ik as diff_ik
from drake_lfd.analysis.campaign_report import campaign_results_file
from drake_lfd.app.campaign import draw_episodes, run_spec
from drake_lfd.app.campaign_spec import spec_of_results
from drake_lfd.execution.ik_step import ik_step as braked

sys.path.insert(0, str(Path(__file__).resolve().parent))
from report_file import write_report  # noqa: E402

RESULTS = Path(__file__).resolve().parent / "results"
CAMPAIGN = RESULTS / "teacher_seed7" / "inject_miss_seed11_60"
SKILL = RESULTS / "teacher_seed7" / "recipe" / "skill.npz"
EPISODE = 13
ABLATION = "keep-aim-after-run-out"


def held(q, v_previous, v_solution, time_step, q_limits):
    """Drake's integrator's step: without a solution the positions hold (the velocity drops to 0)."""
    if v_solution is None:
        return np.array(q), np.zeros_like(q)
    return braked(q, v_previous, v_solution, time_step, q_limits)


def run(spec, draw, cap, step):
    with mock.patch.object(diff_ik, "OSQP_MAX_ITERATIONS", cap), mock.patch.object(diff_ik, "ik_step", step):
        return json.loads(json.dumps(run_spec(spec, draw)))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("-o", "--out", type=Path, help="write the table here too")
    args = parser.parse_args(argv)
    results = json.loads(campaign_results_file(CAMPAIGN).read_text())
    spec = spec_of_results(results, skill=str(SKILL), ablation=ABLATION)
    draw = draw_episodes(spec)[EPISODE]
    rows = [f"{CAMPAIGN.relative_to(RESULTS.parent.parent)}, episode {EPISODE} ({draw.object}), "
            f"skill {SKILL.relative_to(RESULTS.parent.parent)}, ablation {ABLATION}\n",
            "| diff IK | outcome | diff IK steps without a solution (s) | highest force, N | over 40 N, ms "
            "| joint speed / limit | least joint margin, rad | stopped safely | last event |",
            "|---|---|---|---|---|---|---|---|---|"]
    variants = (("cap 16000 (shipped), braked", diff_ik.OSQP_MAX_ITERATIONS, braked),
                ("cap 4000, braked", 4000, braked),
                ("cap 4000, held (Drake's integrator)", 4000, held))
    for label, cap, step in variants:
        record = run(spec, draw, cap, step)
        failures = ", ".join(f"{t:.2f} {status}" for t, status in record["diff_ik_failures"]) or "none"
        outcome = "picked" if record["success"] else record["reason"]
        last = record["events"][-1][2] if record["events"] else "-"
        rows.append(f"| {label} | {outcome} (attempts {record['attempts']}) | {failures} | {record['max_force_N']:.1f} | "
                    f"{1000 * record['force_over_limit_s']:.0f} | {record['joint_speed_ratio']:.3f} | "
                    f"{record['joint_margin_rad']:.4f} | {record['stopped_safely']} | {last} |")
        print(rows[-1], flush=True)
    text = "\n".join(rows) + "\n"
    write_report(args.out, text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
