"""`drake-lfd compare`: files written, table printed, one-line errors with exit code 2."""

import csv

import numpy as np

from run_fixtures import BLOCK, NOTEBOOK
from drake_lfd.cli import main


def test_command_writes_table_and_figures(slow_notebook_run, tmp_path, capsys):
    out = tmp_path / "cmp"
    assert main(["compare", str(slow_notebook_run / "run.npz"), str(NOTEBOOK), str(BLOCK), "-o", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "| demo_05_notebook | notebook |" in printed
    assert "closest demo: demo_05_notebook" in printed
    assert "mean over the 1 notebook demos" in printed
    assert (out / "compare.md").read_text() in printed
    with open(out / "compare.csv") as stream:
        rows = list(csv.DictReader(stream))
    assert [r["demo"] for r in rows] == ["demo_05_notebook", "demo_13_wooden_block"]
    assert float(rows[0]["position_rmse_mm"]) < float(rows[1]["position_rmse_mm"])
    for name in ("compare_pose.png", "compare_wrench.png"):
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def _one_line_error(capsys, argv):
    code = main(argv)
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1
    return err[0]


def test_missing_run_is_one_line(tmp_path, capsys):
    missing = tmp_path / "nothing_here"
    line = _one_line_error(capsys, ["compare", str(missing), str(NOTEBOOK), "-o", str(tmp_path / "o")])
    assert str(missing) in line and "no such run" in line


def test_not_a_run_file_is_one_line(tmp_path, capsys, notebook_run):
    fake = tmp_path / "run.npz"
    np.savez(fake, x=np.zeros(3))
    (tmp_path / "run.bag").write_bytes((notebook_run / "run.bag").read_bytes())
    line = _one_line_error(capsys, ["compare", str(fake), str(NOTEBOOK), "-o", str(tmp_path / "o")])
    assert str(fake) in line


def test_bad_demo_is_one_line(tmp_path, capsys, notebook_run):
    bad = tmp_path / "broken.bag"
    bad.write_bytes(b"not a bag at all")
    line = _one_line_error(capsys, ["compare", str(notebook_run), str(bad), "-o", str(tmp_path / "o")])
    assert str(bad) in line
