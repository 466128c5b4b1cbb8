"""A closed-loop run against the demonstrations as a report: per demo the DTW distance and
the pose RMSE after alignment, a summary, overlays (compare.md, compare.csv, compare_*.png)."""

import dataclasses
from pathlib import Path

from drake_lfd.analysis.compare import compare_run, summarize
from drake_lfd.analysis.compare_plots import save_comparison_figures
from drake_lfd.analysis.recording import load_demo_recordings, load_run_recording, recorded_object
from drake_lfd.io.atomic import atomic_path
from drake_lfd.io.tables import markdown_table, write_csv

_COLUMNS = [("demo", "Demo"), ("object", "Object"), ("dtw_distance", "DTW distance"),
            ("position_rmse_mm", "Position RMSE (mm)"), ("orientation_rmse_deg", "Orientation RMSE (deg)"),
            ("duration_s", "Duration (s)")]


def summary_lines(summary):
    """Markdown bullet lines of a ComparisonSummary."""
    lines = [f"- closest demo: {summary.closest} (DTW distance {summary.closest_distance:.4g})"]
    if summary.run_object is None:
        lines.append("- the run names no object")
    elif summary.same_object_count == 0:
        lines.append(f"- no demo of the run's object ({summary.run_object})")
    else:
        lines.append(f"- mean over the {summary.same_object_count} {summary.run_object} demos: DTW distance "
                     f"{summary.same_object_dtw_distance:.4g}, position RMSE "
                     f"{summary.same_object_position_rmse_mm:.4g} mm, orientation RMSE "
                     f"{summary.same_object_orientation_rmse_deg:.4g} deg")
    return lines


def write_comparison_report(run_path, demo_paths, out, config, progress=True):
    """Compares the run (folder, run.bag or run.npz) with the demo bags under the preprocess
    `config` and writes the report into `out`: (markdown text, written paths)."""
    run_recording, header = load_run_recording(run_path, config)
    demos = load_demo_recordings(demo_paths, config, progress=progress)
    comparisons = compare_run(run_recording, demos, config)
    rows = [dict(dataclasses.asdict(c), object=c.object or "?") for c in comparisons]
    summary = summarize(comparisons, recorded_object(header))
    text = "\n".join([f"# {run_path} against {len(demos)} demonstrations", "", markdown_table(rows, _COLUMNS), "",
                      *summary_lines(summary), ""])
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    with atomic_path(out / "compare.md") as tmp:
        tmp.write_text(text, encoding="utf-8")
    write_csv(out / "compare.csv", rows)
    return text, [out / "compare.md", out / "compare.csv", *save_comparison_figures(run_recording, demos, config, out)]
