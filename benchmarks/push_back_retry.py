"""Would pushing the object back make the moved stack's lost picks scoopable? A scripted (not
learned) experiment on a campaign's failures whose blade never touched the stack (the object
overhangs the edge, or comes nearer it than the touchdown: the blade came down on its top).

For each such episode (its scenario from the campaign's draws) two scripted runs in the sim
station, judged by ground truth:
- push, then scoop: the tip comes down 3 cm in front of the believed stack's near edge, 6 mm
  below the height a landing on the object measures (its top: every object stands at least
  12 mm, so the tip passes over the stack), pushes along the believed slide direction until it
  is 2.5 cm behind the believed edge, lifts 3 cm and backs off; then the scripted scoop
  (demos/scoop_motion.py: touchdown 6 mm behind the edge, slide 7 cm past the object's first far
  edge);
- the same scoop without the push.
The scoop is aimed at the true stack (the controller would find its height by its contact
search): the experiment asks only whether the push makes the object scoopable.

    python benchmarks/push_back_retry.py benchmarks/results/moved_stack_seed0_100 [FOLDER ...]
"""

import argparse
import dataclasses as dc
import json
import math
import sys
from pathlib import Path

import numpy as np
from pydrake.math import RigidTransform, RollPitchYaw

sys.path.insert(0, str(Path(__file__).resolve().parent))
from moved_stack_failures import nearest_corner_mm, touched_stack  # noqa: E402

from drake_lfd.analysis.campaign_report import campaign_results_file  # noqa: E402
from drake_lfd.app.campaign import draw_episodes, scenario_of  # noqa: E402
from drake_lfd.app.campaign_spec import spec_of_results  # noqa: E402
from drake_lfd.demos.scoop_motion import ScoopMotion, ScoopPlan, scoop_keyframes, tool_frame_in_stack  # noqa: E402
from drake_lfd.demos.scripted import run_scripted_plan, tool_pose  # noqa: E402
from drake_lfd.robot.robot_model import Q_SCOOP_READY, make_controller_plant  # noqa: E402
from drake_lfd.station.objects import OBJECT_SPECS  # noqa: E402
from drake_lfd.station.sim.station import X_WK_of, X_WO_initial  # noqa: E402

PITCH_DEG = 4.0
# (duration s, x_K m, height above the push line m): down in front of the edge, push, lift, back off.
PUSH_STEPS = ((1.5, -0.03, 0.03), (0.6, -0.03, 0.0), (1.5, 0.025, 0.0), (0.4, 0.025, 0.03), (0.6, 0.0, 0.03))
BELOW_TOP = 0.006
MOTION = ScoopMotion(overshoot=0.07, approach_duration=1.0)


def scoop_plan(scenario, episode, push):
    """The ScoopPlan from the robot's start: the push (PUSH_STEPS, in the believed stack frame),
    if `push`, then the scoop at the true stack."""
    q0 = np.array(scenario.q_initial or Q_SCOOP_READY)
    times, poses = [0.0], [tool_pose(make_controller_plant(), q0)]
    if push:
        X_WK_believed = RigidTransform(RollPitchYaw(0, 0, math.radians(episode.believed_stack_yaw_deg)),
                                       list(episode.believed_stack_position))
        # The object's top as a blade landing on it measures it (it settles the 1 mm it starts above the stack).
        top = X_WO_initial(scenario).translation()[2] - 0.001 + OBJECT_SPECS[episode.object].height / 2
        line = top - BELOW_TOP - X_WK_believed.translation()[2]
        for duration, x, up in PUSH_STEPS:
            times.append(times[-1] + duration)
            poses.append(X_WK_believed @ tool_frame_in_stack(x, 0.0, line + up, PITCH_DEG))
    scoop = scoop_keyframes(scenario, poses[-1], MOTION, X_WK=X_WK_of(scenario), t0=times[-1])
    return q0, ScoopPlan(times + scoop.times[1:], poses + scoop.X_WT[1:], scoop.phases, scoop.close_start,
                         scoop.close_end)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folders", nargs="+", type=Path, help="moved-stack campaign folders (results.json)")
    args = parser.parse_args(argv)
    print("| campaign | episode | object | nearest corner behind the edge, mm | push, then scoop | scoop alone |")
    print("|---|---|---|---|---|---|")
    counts = np.zeros(2, dtype=int)
    total = 0
    for folder in args.folders:
        results = json.loads(campaign_results_file(folder).read_text())
        results["spec"]["ablation"] = "full"   # the draws do not depend on it
        spec = spec_of_results(results)
        draws = {draw.index: draw for draw in draw_episodes(dc.replace(spec, episodes=len(results["episodes"])))}
        for record in results["episodes"]:
            if record["success"] or touched_stack(record):
                continue
            episode = draws[record["index"]]
            scenario = scenario_of(spec, episode)
            verdicts = [run_scripted_plan(scenario, plan, MOTION, q0).result
                        for q0, plan in (scoop_plan(scenario, episode, push) for push in (True, False))]
            counts += [v.success for v in verdicts]
            total += 1
            print(f"| {folder.name} | {record['index']} | {record['object']} | {nearest_corner_mm(record):.1f} | "
                  + " | ".join(v.reason for v in verdicts) + " |", flush=True)
    print(f"\npicked: push, then scoop {counts[0]} / {total}; scoop alone {counts[1]} / {total}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
