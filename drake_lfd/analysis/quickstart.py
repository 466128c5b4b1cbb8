"""The whole pipeline on the shipped demonstrations (and failed attempts), into one report folder:
preprocess (with figures) -> train -> evaluate -> one closed-loop pick (with an HTML replay)
-> the pick against the demos -> an index page. Each step is the library call its command makes.

It lives in analysis/ (not app/) because it ends in the evaluation and comparison reports.
"""

import time
from pathlib import Path
from typing import NamedTuple

from drake_lfd.analysis.compare_report import write_comparison_report
from drake_lfd.analysis.evaluation_report import evaluate_skill
from drake_lfd.analysis.preprocess_plots import save_figures
from drake_lfd.app.jobs import preprocess_bags, simulate_to_folder, train_skill_file
from drake_lfd.app.viewer import finish_meshcat, start_meshcat
from drake_lfd.errors import DrakeLfdError
from drake_lfd.io.atomic import atomic_path
from drake_lfd.learning.skill import DEFAULT_DEMO_STACK
from drake_lfd.learning.training import TrainingConfig
from drake_lfd.paths import DEMOS_DIR, FAILED_ATTEMPTS_DIR, demo_bags
from drake_lfd.preprocess.config import PreprocessConfig


class StepTime(NamedTuple):
    name: str
    seconds: float
    detail: str


class QuickstartResult(NamedTuple):
    index: Path                    # report/README.md
    steps: list                    # StepTime per step
    pick_succeeded: bool           # the closed-loop pick, judged by ground truth


def run_quickstart(out, scenario_path=None, components=15, say=print):
    """Runs every step into `out` (see the module doc) -> QuickstartResult. `components`:
    pose GMM components per primitive (an int, or "auto" for BIC). `say(text)` reports each step."""
    from drake_lfd.station.scenario import load_scenario

    out = Path(out)
    demos = demo_bags(DEMOS_DIR)
    failed_attempts = demo_bags(FAILED_ATTEMPTS_DIR)  # the retry's failure model learns from them
    load_scenario(scenario_path)  # a bad scenario fails now, not after training
    steps = []

    def step(name, call):
        say(f"\n== {name}")
        start = time.perf_counter()
        try:
            detail = call()
        except DrakeLfdError as error:
            raise type(error)(f"quickstart step '{name}' failed: {error}") from None
        except OSError as error:
            raise DrakeLfdError(f"quickstart step '{name}' failed: {error}") from None
        steps.append(StepTime(name, time.perf_counter() - start, detail))
        say(f"{name}: {detail} ({steps[-1].seconds:.1f} s)")

    def preprocess():
        result = preprocess_bags(demos, PreprocessConfig(), out / "dataset.npz", failure_paths=failed_attempts)
        save_figures(result, out / "preprocess")
        return f"{out / 'dataset.npz'}: {result.dataset.summary()}"

    def train():
        config = TrainingConfig(components=components)
        skill = train_skill_file(out / "dataset.npz", config, out / "skill.npz", DEFAULT_DEMO_STACK)
        return f"{out / 'skill.npz'}: pose GMM components per primitive {list(map(int, skill.primitive_components))}"

    def evaluate():
        from drake_lfd.io.dataset_file import load_dataset
        from drake_lfd.io.skill_file import load_skill
        report, figures, _ = evaluate_skill(load_skill(out / "skill.npz"), load_dataset(out / "dataset.npz"),
                                         out / "evaluation", "Evaluation of skill.npz on dataset.npz")
        return f"{report} ({len(figures)} figures)"

    picked = {}

    def simulate():
        meshcat = start_meshcat(html=out / "run" / "replay.html")
        run, scenario, _ = simulate_to_folder(out / "skill.npz", scenario_path, out / "run", out / "diagrams",
                                              meshcat)
        finish_meshcat(meshcat, out / "run" / "replay.html")
        picked["success"] = bool(run.result.success)
        return (f"{scenario.object}: {'SUCCESS' if run.result.success else 'FAILURE'} ({run.result.reason}), "
                f"attempts {run.attempts}")

    def compare():
        _, paths = write_comparison_report(out / "run", demos, out / "compare", PreprocessConfig().validate(),
                                           progress=False)
        return f"{paths[0]}"

    for name, call in (("preprocess", preprocess), ("train", train), ("evaluate", evaluate),
                       ("simulate", simulate), ("compare", compare)):
        step(name, call)
    return QuickstartResult(write_index(out, steps), steps, picked["success"])


def write_index(out, steps):
    lines = ["# drake-lfd quickstart report", "", "| step | seconds | result |", "|---|---|---|"]
    lines += [f"| {s.name} | {s.seconds:.1f} | {s.detail} |" for s in steps]
    lines += ["", "- preprocessing figures: `preprocess/`", "- the learned skill: `skill.npz`",
              "- the thesis's tables 5.1-5.4 and figures: `evaluation/`",
              "- the closed-loop pick: `run/` (run.npz, run.bag, replay.html), graphs: `diagrams/`",
              "- the pick against the demonstrations: `compare/`"]
    index = Path(out) / "README.md"
    with atomic_path(index) as tmp:
        tmp.write_text("\n".join(lines) + "\n")
    return index
