"""What the command shaping costs the controller's 1 ms tick: the controller as behind a real
Panda's driver (ControllerOptions.shape_command, execution/command_shaping.py) against the same
controller without it, both run inside one AdvanceTo on the same episode's sensor logs (the book's
default scenario, as benchmarks/closed_loop.py's (c)), their command read every tick as a
station reads it, in interleaved passes in one process; and the shaped controller with the
hardware station's command limiter after it (station/hardware/command_limits.py, which clamps and
shapes the command again), as `drake-lfd run --hardware` runs the two in one process.

    python benchmarks/shaped_tick.py [--skill report/skill.npz] [--repeats 5] [-o FILE]
"""

import argparse
import dataclasses as dc
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from closed_loop import SIM_OPTIONS, controller_ticks_in_simulation, record_commands  # noqa: E402
from report_file import write_report  # noqa: E402

from drake_lfd.io.skill_file import load_skill  # noqa: E402
from drake_lfd.station.scenario import default_scenario_path, load_scenario  # noqa: E402


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--skill", default="report/skill.npz")
    parser.add_argument("--repeats", type=int, default=5, help="interleaved passes of each (default 5)")
    parser.add_argument("-o", "--out", type=Path, help="write the table here too")
    args = parser.parse_args(argv)
    skill, scenario = load_skill(args.skill), load_scenario(default_scenario_path("book"))
    logs = record_commands(scenario, skill).logs
    n_ticks = int(round(logs["state"][0][-1] / 1e-3))
    shaped = dc.replace(SIM_OPTIONS, shape_command=True)
    controllers = (("as on the plain sim station", SIM_OPTIONS, False), ("with the command shaping", shaped, False),
                   ("with the command shaping, then the hardware station's limiter", shaped, True))
    passes = {label: [] for label, _, _ in controllers}
    for _ in range(args.repeats):
        for label, options, station_limiter in controllers:
            passes[label].append(controller_ticks_in_simulation(skill, scenario, logs, n_ticks, options,
                                                                 read_command=True,
                                                                 station_limiter=station_limiter)[1:] / 1e3)
    lines = [f"{n_ticks} ticks of the book's episode, inside one AdvanceTo, the command read every tick; "
             f"{args.repeats} interleaved passes each "
             "(the passes' medians; in brackets each pass's)", "",
             "| controller | tick p50, us | tick p99, us | mean, us |", "|---|---|---|---|"]
    means = {}
    for label, runs in passes.items():
        p50, p99, mean = ([f(run) for run in runs] for f in (np.median, lambda r: np.percentile(r, 99), np.mean))
        means[label] = float(np.median(mean))
        lines.append(f"| {label} | {np.median(p50):.0f} ({', '.join(f'{x:.0f}' for x in p50)}) | "
                     f"{np.median(p99):.0f} ({', '.join(f'{x:.0f}' for x in p99)}) | "
                     f"{np.median(mean):.1f} ({', '.join(f'{x:.1f}' for x in mean)}) |")
    plain, shaped, limited = means.values()
    lines += ["", f"the shaping's cost: {shaped - plain:.1f} us a tick (mean), x{shaped / plain:.3f} the plain controller's",
              f"the station's limiter after it: {limited - shaped:.1f} us a tick more (mean), x{limited / plain:.3f} "
              "the plain controller's"]
    text = "\n".join(lines) + "\n"
    print(text)
    write_report(args.out, text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
