"""The press gain swept in closed loop: each object's default scenario per gain, the sensed
normal force over the slide (mean, std, max; its spectrum's peak) and the outcome. Shows where
the press loop starts to ring, against the gain derived from its stiffness and dead time
(benchmarks/press_gain.py).

    python benchmarks/press_gain_sweep.py --skill report/skill.npz [--gains 0.0025 0.005 ...]
"""

import argparse
import dataclasses as dc

import numpy as np

from drake_lfd.app.controller import ControllerOptions
from drake_lfd.app.sim_driver import run_episode
from drake_lfd.io.skill_file import load_skill
from drake_lfd.station.scenario import OBJECTS, default_scenario_path, load_scenario


def slide_force(run, normal_index=2):
    """(mean, std, max N, spectral peak Hz) of the filtered normal force while primitive 2 runs."""
    t, wrench = run.logs["wrench_T"]
    t_primitive, primitive = run.logs["primitive"]
    sliding = np.interp(t, t_primitive, primitive[:, 0]) == 2
    force = wrench[sliding, normal_index]
    if len(force) < 16:
        return (float("nan"),) * 4
    x = (force - force.mean()) * np.hanning(len(force))
    spectrum = np.abs(np.fft.rfft(x))
    frequencies = np.fft.rfftfreq(len(force), t[1] - t[0])
    return float(force.mean()), float(force.std()), float(force.max()), float(frequencies[1 + np.argmax(spectrum[1:])])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skill", required=True)
    parser.add_argument("--gains", type=float, nargs="+", default=[0.0025, 0.005, 0.0075, 0.0113])
    args = parser.parse_args()
    skill = load_skill(args.skill)
    base = ControllerOptions(derive_press_gain=False)  # each gain as given
    print("| gain, m/(N*s) | object | success | slide force mean / std / max, N | spectral peak, Hz |")
    print("|---|---|---|---|---|")
    rows = []
    for gain in args.gains:
        options = dc.replace(base, sequencer=dc.replace(base.sequencer, press_gain=gain))
        for name in OBJECTS:
            run = run_episode(load_scenario(default_scenario_path(name)), skill, options=options)
            rows.append((gain, run.result.success) + slide_force(run))
            mean, std, peak, frequency = rows[-1][2:]
            print(f"| {gain:g} | {name} | {'yes' if run.result.success else 'no'} | {mean:.1f} / {std:.1f} / {peak:.1f} "
                  f"| {frequency:.1f} |", flush=True)
    print("\n| gain, m/(N*s) | picked | slide force std, N | slide force max, N | spectral peak, Hz |")
    print("|---|---|---|---|---|")
    for gain in args.gains:
        picked, std, peak, frequency = (np.array(column) for column in zip(*[(r[1], r[3], r[4], r[5])
                                                                            for r in rows if r[0] == gain]))
        print(f"| {gain:g} | {int(picked.sum())} / {len(picked)} | {std.min():.1f} – {std.max():.1f} "
              f"| {peak.min():.1f} – {peak.max():.1f} | {frequency.min():.1f} – {frequency.max():.1f} |")

if __name__ == "__main__":
    main()
