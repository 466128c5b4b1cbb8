"""libfranka's own joint position command path on test commands: the reference the emulator's
DriverCommandPath is tested against (tests/hardware/test_driver_command_path.py).

Builds benchmarks/libfranka_reference/harness.cpp against libfranka's sources at TAG (the
Panda's 0.9.0, which drake-franka-driver pins; needs g++ and Eigen 3: Debian libeigen3-dev)
and runs it on each command of `reference_commands()`, with the driver's default low-pass
(30 Hz) and without one; writes the commands and libfranka's desired states (q_d, dq_d, ddq_d
per 1 ms cycle) to OUT.

    git clone https://github.com/frankaemika/libfranka   # a clone, or its bare git dir
    python benchmarks/libfranka_reference.py --libfranka libfranka -o tests/data/libfranka/libfranka_0.9.0_command_path.npz
"""

import argparse
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from drake_lfd.robot.panda_params import Q_READY

CYCLES = 400
CUTOFFS_HZ = (30.0, 1000.0)


def reference_commands():
    """{name: (CYCLES, 7) joint position commands, one per 1 ms}: what the controller sends (a
    smooth motion through 10 ms corners, as the command interpolator ramps the diff IK's
    solutions) and what the limiter must act on (a jump, a motion over the acceleration limits,
    a ramp over the velocity limits)."""
    t = np.arange(CYCLES) * 1e-3
    phase = np.arange(7)
    corners = np.floor(t / 0.01) * 0.01
    smooth = lambda s: 0.15 * np.sin(2 * np.pi * 0.8 * s[:, None] + phase) * (1 - np.exp(-s[:, None] / 0.05))
    start, end = smooth(corners), smooth(corners + 0.01)
    interpolated = Q_READY + start + (end - start) * ((t - corners) / 0.01)[:, None]
    jump = Q_READY + np.where(t[:, None] >= 0.05, 0.05 * (1 + phase) / 7, 0.0)
    fast = Q_READY + 0.2 * np.sin(2 * np.pi * 3.0 * t[:, None] + phase) - 0.2 * np.sin(phase)
    ramp = Q_READY + np.minimum(t, 0.2)[:, None] * 3.0 * np.where(phase % 2, 1.0, -1.0)
    return {"interpolated": interpolated, "jump": jump, "fast": fast, "ramp": ramp}


def build_harness(libfranka, tag, folder):
    sources = folder / "libfranka"
    sources.mkdir()
    archive = subprocess.run(["git", "-C", str(libfranka), "archive", tag, "include", "src"],
                             check=True, capture_output=True).stdout
    subprocess.run(["tar", "-x", "-C", str(sources)], input=archive, check=True)
    binary = folder / "harness"
    subprocess.run(["g++", "-O2", "-std=c++17", "-I", str(sources / "include"), "-I", "/usr/include/eigen3",
                    str(Path(__file__).parent / "libfranka_reference" / "harness.cpp"),
                    str(sources / "src" / "rate_limiting.cpp"), str(sources / "src" / "lowpass_filter.cpp"),
                    "-o", str(binary)], check=True)
    return binary


def run_harness(binary, commands, cutoff_hz):
    text = "\n".join(" ".join(f"{v:.17g}" for v in row) for row in commands) + "\n"
    out = subprocess.run([str(binary), f"{cutoff_hz:.17g}"], input=text, capture_output=True, text=True,
                         check=True).stdout
    return np.array([[float(v) for v in line.split()] for line in out.splitlines()])


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--libfranka", required=True, type=Path, help="a libfranka clone (or its git dir)")
    parser.add_argument("--tag", default="0.9.0")
    parser.add_argument("-o", "--out", required=True, type=Path)
    args = parser.parse_args()
    commit = subprocess.run(["git", "-C", str(args.libfranka), "rev-parse", f"{args.tag}^{{commit}}"],
                            check=True, capture_output=True, text=True).stdout.strip()
    arrays = {"libfranka_commit": np.array(commit), "cutoffs_hz": np.array(CUTOFFS_HZ)}
    with tempfile.TemporaryDirectory() as folder:
        binary = build_harness(args.libfranka, args.tag, Path(folder))
        for name, commands in reference_commands().items():
            arrays[f"{name}/command"] = commands
            for cutoff in CUTOFFS_HZ:
                arrays[f"{name}/desired_{cutoff:g}hz"] = run_harness(binary, commands, cutoff)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(args.out, **arrays)
    print(f"wrote {args.out}: libfranka {args.tag} ({commit}), {len(reference_commands())} commands x {CYCLES} cycles")


if __name__ == "__main__":
    main()
