"""The user examples run from a fresh process and print what their docstrings promise."""

import re
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def run_example(name, *args, cwd):
    done = subprocess.run([sys.executable, str(EXAMPLES / name), *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    return done.stdout


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    """train_from_bags.py on the shipped demos: (its output, the skill it saved)."""
    out = tmp_path_factory.mktemp("examples")
    stdout = run_example("train_from_bags.py", "-o", out / "skill.npz", cwd=out)
    return stdout, out / "skill.npz"


def test_train_from_bags_saves_a_skill_that_labels_the_test_demos(trained):
    stdout, skill = trained
    assert skill.is_file()
    assert "dataset: 15 demos" in stdout
    assert "pose GMM 45 components" in stdout  # 15 per primitive
    accuracies = [float(a) for a in re.findall(r"viterbi (\d\.\d+)", stdout)]
    assert len(accuracies) >= 1
    assert min(accuracies) > 0.9  # the labels come from force events the HMM is trained on


def test_custom_diagram_belief_leaves_the_approach_and_pose_source_unit_test_passes(trained, tmp_path):
    stdout = run_example("custom_diagram.py", trained[1], cwd=tmp_path)
    rows = [list(map(float, re.findall(r"-?\d+\.\d+", line))) for line in stdout.splitlines()
            if re.match(r"\s+\d+\.\d+\s+\d\.\d{3} /", line)]
    assert rows[0][1] == pytest.approx(1.0)  # t = 0: certainly approaching
    assert rows[-1][1] < 0.01  # pressing on the stack: not approaching any more
    assert re.search(r"switcher senses contact from \d+\.\d+ s", stdout)
    assert "GmrPoseSource unit test passed" in stdout


@pytest.mark.slow
def test_simulate_one_pick_lifts_the_book(trained, tmp_path):
    stdout = run_example("simulate_one_pick.py", trained[1], "--object", "book", cwd=tmp_path)
    assert stdout.startswith("book: SUCCESS")
    assert "primitive switches:" in stdout and "-> 3" in stdout
