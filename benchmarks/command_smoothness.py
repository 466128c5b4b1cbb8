"""How smooth the joint command is, against the Panda's acceleration and jerk limits (the limits
libfranka's joint position interface checks at 1 kHz): one closed-loop episode per object (each
object's default scenario, the shipped controller), every 1 ms command logged. Per episode and
joint: the largest commanded |q''| / A_MAX and |q'''| / J_MAX, and the share of milliseconds with
some joint over a limit; the same from the diff IK's solutions alone (every 10 ms, before the
1 kHz interpolation); the same of what drake-franka-driver and libfranka make of the sent
command before the servo (station/sim/driver_command_path.py, as the robot emulator runs it: the
30 Hz low-pass and libfranka's rate limiter), with how far that trails the sent command; and where
the largest accelerations come (time, primitive). And the same command shaped offline, as the
controller shapes it behind such a driver (execution/command_shaping.py), and after the driver.

    python benchmarks/command_smoothness.py [--skill report/skill.npz] [--ablation NAME] [-o benchmarks/results/command_smoothness/smoothness.md]

--ablation: the controller of an ablation or variant (app/ablations.py), e.g. anchor-at-command.
"""

import argparse
import dataclasses as dc
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from report_file import write_report  # noqa: E402
from closed_loop import _CommandRecordingDriver  # noqa: E402  (every log at 1 kHz)

from drake_lfd.app.ablations import ablated_options  # noqa: E402
from drake_lfd.app.controller import ControllerOptions, nominal_contact_pose  # noqa: E402
from drake_lfd.app.run_loop import default_duration, run_skill  # noqa: E402
from drake_lfd.io.skill_file import load_skill  # noqa: E402
from drake_lfd.robot import panda_params  # noqa: E402
from drake_lfd.execution.command_shaping import shape_sequence  # noqa: E402
from drake_lfd.station.scenario import ROBOT_DRIVER  # noqa: E402
from drake_lfd.station.sim.driver_command_path import A_LIMIT, driver_path  # noqa: E402
from drake_lfd.station.scenario import OBJECTS, default_scenario_path, load_scenario  # noqa: E402
from drake_lfd.station.sim.station import X_WK_of  # noqa: E402


def derivatives(q, dt):
    """(q'', q''') (n - 2, 7) and (n - 3, 7) of positions q (n, 7) sampled every dt, by differences."""
    a = np.diff(q, n=2, axis=0) / dt ** 2
    return a, np.diff(a, axis=0) / dt


def limit_ratios(q, dt):
    """(max |q''| / A_MAX (7,), max |q'''| / J_MAX (7,), the share of samples with a joint over
    either limit)."""
    a, j = derivatives(q, dt)
    over = (np.abs(a[1:]) > panda_params.A_MAX).any(axis=1) | (np.abs(j) > panda_params.J_MAX).any(axis=1)
    return (np.abs(a) / panda_params.A_MAX).max(axis=0), (np.abs(j) / panda_params.J_MAX).max(axis=0), over.mean()


def _windows(times, gap=0.05):
    """'a-b, c-d' of the stretches of sorted times no more than `gap` apart."""
    if not len(times):
        return "-"
    breaks = np.flatnonzero(np.diff(times) > gap)
    starts, ends = np.r_[times[0], times[breaks + 1]], np.r_[times[breaks], times[-1]]
    return ", ".join(f"{a:.2f}-{b:.2f}" for a, b in zip(starts, ends))


def through_driver(q, lowpass_only=False):
    """(n, 7) the desired positions libfranka hands the servo for the sent commands q (n, 7),
    starting at rest at the first (lowpass_only: the driver's low-pass alone, no limiter)."""
    return driver_path(q, dc.replace(ROBOT_DRIVER, limit_rate=False) if lowpass_only else ROBOT_DRIVER).q


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--skill", default="report/skill.npz")
    parser.add_argument("--ablation", default="full", help="the controller's ablation or variant (default: full)")
    parser.add_argument("-o", "--out", type=Path, help="write the tables here too")
    args = parser.parse_args(argv)
    skill = load_skill(args.skill)
    options = ablated_options(args.ablation, ControllerOptions())
    lines = ["| object | command | max q'' / limit (joints 1-7) | max q''' / limit (joints 1-7) | ms (or steps) over a limit |",
             "|---|---|---|---|---|"]
    peaks, trailing = [], []
    for name in OBJECTS:
        scenario = load_scenario(default_scenario_path(name))
        run = run_skill(_CommandRecordingDriver(scenario), skill, nominal_contact_pose(skill, X_WK_of(scenario)), options,
                        duration=default_duration(skill, options))
        t, q = run.logs["command"]
        q_driver, q_shaped = through_driver(q), shape_sequence(q)
        q_shaped_driver = through_driver(q_shaped)
        for label, command, dt in (("1 kHz (sent)", q, 0.001), ("diff IK, 10 ms", q[::10], 0.01),
                                   ("after the driver, 1 kHz", q_driver, 0.001), ("shaped, 1 kHz", q_shaped, 0.001),
                                   ("shaped, after the driver", q_shaped_driver, 0.001)):
            a, j, share = limit_ratios(command, dt)
            lines.append(f"| {name} | {label} | {' '.join(f'{x:.2f}' for x in a)} | {' '.join(f'{x:.2f}' for x in j)} | "
                         f"{100 * share:.1f} % |")
        a, _ = derivatives(q[::10], 0.01)
        t_p, primitive = run.logs["primitive"]
        worst = np.argsort(-(np.abs(a) / panda_params.A_MAX).max(axis=1))[:3]
        for k in worst:
            time = t[::10][k + 1]
            executed = int(primitive[max(np.searchsorted(t_p, time, side="right") - 1, 0), 0])
            peaks.append(f"| {name} | {time:.2f} | {executed} | {(np.abs(a[k]) / panda_params.A_MAX).max():.2f} "
                         f"(joint {int(np.argmax(np.abs(a[k]) / panda_params.A_MAX)) + 1}) |")
        for label, out, sent in (("as sent", q_driver, q), ("shaped", q_shaped_driver, q_shaped)):
            gap = np.abs(out - q)
            a_out, _ = derivatives(out, 0.001)
            at_limit = t[1:-1][(np.abs(a_out) >= 0.999 * A_LIMIT).any(axis=1)]
            limiter = np.abs(out - through_driver(sent, lowpass_only=True)).max()
            trailing.append(f"| {name} | {label} | {' '.join(f'{1e3 * x:.2f}' for x in gap.max(axis=0))} | "
                            f"{' '.join(f'{1e3 * x:.3f}' for x in np.sqrt((gap ** 2).mean(axis=0)))} | "
                            f"{1e3 * limiter:.3f} | {len(at_limit)} of {len(t)} | {_windows(at_limit)} |")
        print(*lines[-5:], *trailing[-2:], sep="\n", flush=True)
    text = ("\n".join(lines) + "\n\nThe largest accelerations of the diff IK's solutions (10 ms), three per episode:\n\n"
            "| object | time, s | executed primitive | q'' / limit |\n|---|---|---|---|\n" + "\n".join(peaks) + "\n"
            "\nHow far the driver's desired position is from the controller's unshaped command, mrad (joints 1-7), "
            "and how much of that is the rate limiter's (against the driver's low-pass alone):\n\n"
            "| object | command | max | RMS | the limiter's, max mrad | ms at an acceleration limit | when, s |\n"
            "|---|---|---|---|---|---|---|\n"
            + "\n".join(trailing) + "\n")
    print(text.split("\n\n", 1)[1])
    write_report(args.out, text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
