"""A paced run that starts late: `drake-lfd emulate-robot --lockstep` and `drake-lfd run
--hardware --pace-on-status` in two processes, the run's build after the robot's first status
slowed by S s (its controller's construction wrapped to sleep first: a slow build, a loaded
machine), for each S given.

    python benchmarks/late_start.py --skill report/skill.npz [--delays 0 1.5] [-o DIR]

Per delay: the run's last line, the emulator's ground truth, the emulator time of the first
command it applied, the number of commands, the largest second difference of the commanded
joint positions over the first 1000 commands (rad: a jump in the command shows here) and the
range of the sensed normal force over the run's first second (N); DIR/late_start.json.
"""

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from lcm_picks import emulator  # noqa: E402

# The run's process: `drake-lfd run` with run_loop.build_controller sleeping argv[1] s first.
SLOW_RUN = """
import sys, time
from drake_lfd.app import run_loop
from drake_lfd.cli import main
build, delay = run_loop.build_controller, float(sys.argv[1])
def late_build(*args, **kwargs):
    time.sleep(delay)
    return build(*args, **kwargs)
run_loop.build_controller = late_build
sys.exit(main(sys.argv[2:]))
"""


def late_run(skill, scenario, delay):
    """One pick with the run built `delay` s more slowly after the first status: a dict of figures."""
    with tempfile.TemporaryDirectory() as name:
        folder = Path(name)
        with emulator(folder, scenario, ["--lockstep", "--command-log", str(folder / "commands.npz")]) as config:
            run = subprocess.run([sys.executable, "-c", SLOW_RUN, str(delay), "run", "--hardware", str(config),
                                  "--skill", str(skill), "--duration", "40", "--pace-on-status",
                                  "--log", str(folder / "log")], capture_output=True, text=True, timeout=300)
        lift = json.loads((folder / "result.json").read_text())["lift"] or {}
        with np.load(folder / "commands.npz") as commands:
            t, q = commands["t"], commands["q"]
        with np.load(folder / "log" / "run.npz") as logs:
            t_wrench, wrench = logs["wrench.t"], logs["wrench.data"]
    wrench = wrench if wrench.shape[0] == len(t_wrench) else wrench.T
    first_second = wrench[t_wrench < 1.0, 2]
    finished = [line for line in run.stdout.splitlines() if ": attempts" in line]
    return {"delay_s": delay, "run": finished[0] if finished else run.stderr[-300:], "picked": bool(lift.get("success")),
            "first_command_t": float(t[0]), "commands": int(len(t)),
            "max_command_second_difference_rad": float(np.abs(np.diff(q[:1000], 2, axis=0)).max()),
            "normal_force_first_second_N": [float(first_second.min()), float(first_second.max())]}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skill", required=True, type=Path)
    parser.add_argument("--scenario", type=Path, default=Path("models/scenarios/book.yaml"))
    parser.add_argument("--delays", type=float, nargs="+", default=[0.0, 1.5])
    parser.add_argument("-o", "--out", type=Path, default=Path("."))
    args = parser.parse_args()
    skill = args.skill.resolve()
    rows = []
    for delay in args.delays:
        row = late_run(skill, args.scenario.resolve(), delay)
        print(json.dumps(row), flush=True)
        rows.append(row)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "late_start.json").write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
