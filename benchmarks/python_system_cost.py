"""What a Python LeafSystem costs the simulator on every step, callbacks aside: a diagram of a C++
ZeroOrderHold stepping at 1 ms plus N Python LeafSystems that declare nothing (no ports, events or
state), with and without one more system holding a 1 kHz unrestricted update (as the station's
MultibodyPlant has: its sampled step memory). After an unrestricted update Drake's simulator
re-queries every system's witness functions, and pydrake's LeafSystem answers that by looking
for a Python override. Each row: the median of `--repeats` runs, microseconds per simulator step,
and as a ratio to the same run's N = 0 (this machine is shared: the ratios, not the times). The
last line counts the Python LeafSystems in the closed-loop episode diagram (book).

    python benchmarks/python_system_cost.py [--seconds 2] [--repeats 3] [-o FILE]
"""

import argparse
import statistics
import sys
import time
from pathlib import Path

from pydrake.common.value import AbstractValue
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import Diagram, DiagramBuilder, EventStatus, LeafSystem
from pydrake.systems.primitives import ConstantVectorSource, ZeroOrderHold

sys.path.insert(0, str(Path(__file__).resolve().parent))
from report_file import write_report  # noqa: E402

STEP = 0.001
COUNTS = (0, 10, 20, 40)


class _Idle(LeafSystem):
    """A Python system that declares nothing."""


class _UnrestrictedTicker(LeafSystem):
    """An unrestricted update every step that changes nothing."""

    def __init__(self):
        super().__init__()
        self.DeclareAbstractState(AbstractValue.Make(0))
        self.DeclarePeriodicUnrestrictedUpdateEvent(STEP, 0.0, lambda context, state: EventStatus.Succeeded())


def step_cost_us(n_python, unrestricted, seconds):
    builder = DiagramBuilder()
    source = builder.AddSystem(ConstantVectorSource([1.0]))
    hold = builder.AddSystem(ZeroOrderHold(STEP, 1))
    builder.Connect(source.get_output_port(), hold.get_input_port())
    if unrestricted:
        builder.AddSystem(_UnrestrictedTicker())
    for _ in range(n_python):
        builder.AddSystem(_Idle())
    simulator = Simulator(builder.Build())
    simulator.Initialize()
    start = time.perf_counter()
    simulator.AdvanceTo(seconds)
    return (time.perf_counter() - start) / (seconds / STEP) * 1e6


def python_leaf_systems(diagram):
    """The leaf systems of `diagram` (recursively) whose class is defined in Python."""
    for system in diagram.GetSystems():
        if isinstance(system, Diagram):
            yield from python_leaf_systems(system)
        elif not type(system).__module__.startswith("pydrake"):
            yield system


def episode_python_systems():
    from drake_lfd.app.sim_driver import build_episode_diagram
    from drake_lfd.io.skill_file import load_skill
    from drake_lfd.station.scenario import default_scenario_path, load_scenario

    diagram = build_episode_diagram(load_scenario(default_scenario_path("book")), load_skill("report/skill.npz"))[0]
    return sorted(type(s).__name__ for s in python_leaf_systems(diagram))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=2.0)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("-o", "--out", type=Path)
    args = parser.parse_args()
    lines = ["| Python systems | no unrestricted update: us / step | ratio to N = 0 | a 1 kHz unrestricted update: us / step | ratio to N = 0 |",
             "|---|---|---|---|---|"]
    table = {}
    for n in COUNTS:  # interleaved, each row's runs back to back
        table[n] = [statistics.median(step_cost_us(n, unrestricted, args.seconds) for _ in range(args.repeats))
                    for unrestricted in (False, True)]
    for n, (plain, ticked) in table.items():
        lines.append(f"| {n} | {plain:.2f} | {plain / table[0][0]:.2f} | {ticked:.2f} | {ticked / table[0][1]:.2f} |")
    n_max = COUNTS[-1]
    slopes = [(table[n_max][k] - table[0][k]) / n_max for k in (0, 1)]
    names = episode_python_systems() if Path("report/skill.npz").exists() else []
    lines += ["", f"per Python system and step: {slopes[0]:.2f} us without an unrestricted update, {slopes[1]:.2f} us with one",
              f"the closed-loop episode diagram's Python leaf systems: {len(names)} ({', '.join(names)})" if names
              else "(no report/skill.npz: the episode diagram's Python systems not counted)"]
    text = "\n".join(lines)
    print(text)
    write_report(args.out, text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
