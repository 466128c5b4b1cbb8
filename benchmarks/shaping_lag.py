"""How far the command shaping trails a campaign's commands, per executed primitive: re-runs
episodes of a campaign folder on the plain sim station (its spec without the driver's command
path, so the controller's command is unshaped) with every log at 1 kHz, shapes each episode's
command offline as the controller does behind a rate-limiting driver
(execution/command_shaping.py), and prints, per primitive, the largest distance of the shaped
command from the command (the most of any joint) and when. The supervisor's rule 2c stops a slide
over 10 mrad.

    python benchmarks/shaping_lag.py benchmarks/results/inject_miss_seed11_60 0 2 3 4 [--skill S] [-o FILE]
"""

import argparse
import dataclasses as dc
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from report_file import write_report  # noqa: E402

from drake_lfd.analysis.campaign_report import campaign_results_file  # noqa: E402
from drake_lfd.app.campaign import draw_episodes, episode_run  # noqa: E402
from drake_lfd.app.campaign_spec import spec_of_results  # noqa: E402
from drake_lfd.execution.command_shaping import PERIOD, shape_sequence  # noqa: E402
from drake_lfd.io.skill_file import load_skill  # noqa: E402
from drake_lfd.station.scenario import CommandInterface  # noqa: E402


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folder", type=Path, help="campaign folder (results.json)")
    parser.add_argument("indices", type=int, nargs="+", help="its episodes to re-run")
    parser.add_argument("--skill", help="skill file (default: the campaign's)")
    parser.add_argument("-o", "--out", type=Path, help="write the table here too")
    args = parser.parse_args(argv)
    spec = dc.replace(spec_of_results(json.loads(campaign_results_file(args.folder).read_text()), skill=args.skill),
                      command_interface=CommandInterface())
    skill, draws = load_skill(spec.skill), draw_episodes(spec)
    lines = [f"{args.folder}: the shaped command's largest distance from the command, mrad (the most of any joint), "
             "per executed primitive", "", "| episode | object | outcome | approach | slide | lift |", "|---|---|---|---|---|---|"]
    for index in args.indices:
        run = episode_run(spec, draws[index], skill, log_period=PERIOD)   # the commands of every step
        t, q = run.logs["command"]
        t_p, primitive = run.logs["primitive"]
        lag = np.abs(shape_sequence(q) - q).max(axis=1)
        executed = primitive[np.clip(np.searchsorted(t_p, t, side="right") - 1, 0, len(t_p) - 1), 0]
        cells = []
        for k in (1, 2, 3):
            inside = executed == k
            worst = int(np.argmax(np.where(inside, lag, -1.0)))
            cells.append(f"{1e3 * lag[worst]:.2f} at {t[worst]:.2f} s" if inside.any() else "-")
        lines.append(f"| {index} | {draws[index].object} | {run.outcome} | " + " | ".join(cells) + " |")
        print(lines[-1], flush=True)
    text = "\n".join(lines) + "\n"
    print(text)
    write_report(args.out, text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
