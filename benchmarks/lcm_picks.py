"""Two-process picks over LCM on this machine's loopback (udpm, ttl=0): `drake-lfd emulate-robot`
(the sim station behind the Panda/F-T protocol, judged by ground truth) and `drake-lfd run
--hardware`, N times, in lockstep (`--lockstep` / `--pace-on-status`) or in real time.

    python benchmarks/lcm_picks.py --skill report/skill.npz --runs 6 [--realtime] [-o DIR]

Prints one line per run (the run's outcome and attempts, the emulator's ground truth and dropped
commands, wall time) and the count of picks, and writes DIR/lcm_picks.json.
"""

import argparse
import contextlib
import json
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

DRAKE_LFD = [sys.executable, "-m", "drake_lfd.cli"]


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe:
        probe.bind(("", 0))
        return probe.getsockname()[1]


@contextlib.contextmanager
def emulator(folder, scenario, flags):
    """`drake-lfd emulate-robot` on a fresh loopback URL in `folder` with `flags`, until the
    block ends (SIGINT: it writes folder/result.json): yields the config's path once it is up."""
    config = folder / "loopback.yaml"
    config.write_text(f'lcm_url: "udpm://239.255.76.67:{free_port()}?ttl=0"\n')
    with open(folder / "emulator.txt", "w") as emulator_out:
        process = subprocess.Popen([*DRAKE_LFD, "emulate-robot", "--scenario", str(scenario), "--config", str(config),
                                    "--result", str(folder / "result.json"), *flags], stdout=emulator_out,
                                   stderr=subprocess.STDOUT, text=True)
        try:
            deadline = time.monotonic() + 60
            while "emulating the Panda" not in (folder / "emulator.txt").read_text():
                if time.monotonic() > deadline or process.poll() is not None:
                    raise RuntimeError(f"the emulator did not start: {(folder / 'emulator.txt').read_text()}")
                time.sleep(0.1)
            yield config
        finally:
            process.send_signal(2)  # SIGINT: the emulator writes its result at exit
            process.wait(timeout=30)


def one_pick(skill, scenario, folder, realtime):
    emulator_flags = [] if realtime else ["--lockstep"]
    run_flags = [] if realtime else ["--pace-on-status"]
    with emulator(folder, scenario, emulator_flags) as config:
        start = time.monotonic()
        run = subprocess.run([*DRAKE_LFD, "run", "--hardware", str(config), "--skill", str(skill),
                              "--duration", "40", *run_flags], capture_output=True, text=True, timeout=300)
        wall = time.monotonic() - start
    lift = json.loads((folder / "result.json").read_text())
    outcome = run.stdout.strip().splitlines()[-1] if run.stdout.strip() else run.stderr.strip()[-200:]
    first = [line for line in run.stdout.splitlines() if ": attempts" in line]
    return {"run": first[0] if first else outcome, "exit": run.returncode, "wall_s": round(wall, 1),
            "emulator": lift}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skill", required=True, type=Path)
    parser.add_argument("--scenario", type=Path, default=Path("models/scenarios/book.yaml"))
    parser.add_argument("--runs", type=int, default=6)
    parser.add_argument("--realtime", action="store_true", help="no lockstep: both ends on the wall clock")
    parser.add_argument("-o", "--out", type=Path, default=Path("."))
    args = parser.parse_args()
    rows = []
    for k in range(args.runs):
        with tempfile.TemporaryDirectory() as folder:
            row = one_pick(args.skill.resolve(), args.scenario.resolve(), Path(folder), args.realtime)
        lift = row["emulator"]["lift"] or {}
        print(f"{k + 1}: {row['run']} | ground truth: {lift.get('reason')}, rise "
              f"{100 * lift.get('lift_height', 0):.1f} cm | dropped {row['emulator']['dropped_commands'] or 'none'}"
              f" | {row['wall_s']} s", flush=True)
        rows.append(row)
    picked = sum(bool((r["emulator"]["lift"] or {}).get("success")) for r in rows)
    mode = "real time" if args.realtime else "lockstep"
    print(f"{mode}: {picked} / {len(rows)} picked (ground truth)")
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / f"lcm_picks_{mode.replace(' ', '_')}.json").write_text(json.dumps(
        {"mode": mode, "picked": picked, "runs": rows}, indent=1))


if __name__ == "__main__":
    main()
