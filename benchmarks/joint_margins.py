"""Where an episode came nearest a joint's position limit: re-runs one episode of a campaign
(its spec and draws from results.json, this checkout's code) and prints the least margin of the
measured joint positions to the Panda's limits (negative: past it), which joint, when and for
how long it was at or past the limit, the diff IK's command there and its own least margin to
that limit, and the force on the sensor then.

    python benchmarks/joint_margins.py benchmarks/results/moved_stack_no_contact_search_seed0_100 23
"""

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from drake_lfd.analysis.campaign_report import campaign_results_file
from drake_lfd.app.campaign import draw_episodes, episode_run
from drake_lfd.app.campaign_spec import spec_of_results
from drake_lfd.app.run_safety import Q_MAX, Q_MIN
from drake_lfd.io.skill_file import load_skill


def joint_margins(run):
    """A dict of the run's nearest approach to a joint position limit (see the module doc)."""
    t, state = run.logs["state"]
    q = state[:, :7]
    below, above = q - Q_MIN, Q_MAX - q
    margin = np.minimum(below, above)
    i, joint = np.unravel_index(np.argmin(margin), margin.shape)
    lower = below[i, joint] <= above[i, joint]
    t_command, command = run.logs["command"]
    k = min(np.searchsorted(t_command, t[i]), len(t_command) - 1)
    limit = Q_MIN[joint] if lower else Q_MAX[joint]
    command_margin = (command[:, joint] - limit).min() if lower else (limit - command[:, joint]).min()
    t_wrench, wrench = run.logs["wrench"]
    w = min(np.searchsorted(t_wrench, t[i]), len(t_wrench) - 1)
    return {"joint": int(joint) + 1, "limit": "lower" if lower else "upper", "limit_rad": float(limit),
            "least_margin_rad": float(margin[i, joint]), "at_s": float(t[i]),
            "at_or_past_s": float((margin[:, joint] <= 0.0).sum() * np.median(np.diff(t))),
            "command_rad": float(command[k, joint]), "command_least_margin_rad": float(command_margin),
            "force_N": float(np.linalg.norm(wrench[w, :3]))}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folder", type=Path, help="campaign folder (results.json)")
    parser.add_argument("index", type=int, help="the episode's index")
    parser.add_argument("--skill", help="skill file (default: the campaign's)")
    args = parser.parse_args(argv)
    results = json.loads(campaign_results_file(args.folder).read_text())
    spec = spec_of_results(results)
    draw = next(d for d in draw_episodes(spec) if d.index == args.index)
    found = joint_margins(episode_run(spec, draw, load_skill(args.skill or spec.skill)))
    logged = next(e for e in results["episodes"] if e["index"] == args.index)["joint_margin_rad"]
    print(f"{args.folder.name} episode {args.index} ({draw.object}): least joint margin {found['least_margin_rad']:.3g} rad "
          f"(campaign: {logged:.3g}), joint {found['joint']} at its {found['limit']} limit {found['limit_rad']} rad, "
          f"t = {found['at_s']:.2f} s, at or past it for {found['at_or_past_s']:.2f} s; the command there "
          f"{found['command_rad']:.5f} rad, at least {found['command_least_margin_rad'] * 1000:.2f} mrad inside "
          f"that limit over the run; |F| then {found['force_N']:.1f} N")
    return 0


if __name__ == "__main__":
    sys.exit(main())
