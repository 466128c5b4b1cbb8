"""`drake-lfd quickstart`, the README's first command, end to end in a fresh process from an
empty folder: every step runs, the report is complete, the pick succeeds, the exit status says so."""

import subprocess
import sys

import numpy as np


def test_quickstart_writes_the_whole_report_and_picks_the_book(tmp_path):
    done = subprocess.run([sys.executable, "-m", "drake_lfd.cli", "quickstart", "-o", "report"], cwd=tmp_path,
                          capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    report = tmp_path / "report"
    for name in ("README.md", "dataset.npz", "skill.npz", "evaluation/report.md", "run/run.npz", "run/run.bag",
                 "run/replay.html", "compare/compare.md", "diagrams/closed_loop.dot"):
        assert (report / name).is_file(), name
    assert "book: SUCCESS" in done.stdout
    index = (report / "README.md").read_text()
    assert all(f"| {step} |" in index for step in ("preprocess", "train", "evaluate", "simulate", "compare"))
    with np.load(report / "run" / "run.npz") as run:
        assert len(run.files) > 0
    assert not list(tmp_path.glob("diagrams"))  # everything under -o


def test_a_failing_step_is_named_and_exits_non_zero(tmp_path):
    """A bad scenario fails before any step runs; a step that fails says which it was."""
    from drake_lfd.cli import main

    (tmp_path / "bad.yaml").write_text("object: mug\n")
    assert main(["quickstart", "-o", str(tmp_path / "r"), "--scenario", str(tmp_path / "bad.yaml")]) == 2
    assert not (tmp_path / "r").exists()
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    done = subprocess.run([sys.executable, "-m", "drake_lfd.cli", "quickstart", "-o", str(blocker / "report")],
                          capture_output=True, text=True, timeout=900)
    assert done.returncode == 2
    errors = [line for line in done.stderr.splitlines() if "error:" in line]
    assert len(errors) == 1 and "quickstart step 'preprocess' failed: " in errors[0], done.stderr[-2000:]
