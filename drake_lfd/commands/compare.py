"""`drake-lfd compare RUN DEMOS... -o DIR`: a closed-loop run against the demonstrations
(DTW distance, pose RMSE after alignment, per demo), as markdown + CSV + PNG."""

import dataclasses
from pathlib import Path

_COLUMNS = [("demo", "Demo"), ("object", "Object"), ("dtw_distance", "DTW distance"),
            ("position_rmse_mm", "Position RMSE (mm)"), ("orientation_rmse_deg", "Orientation RMSE (deg)"),
            ("duration_s", "Duration (s)")]


def register(subparsers):
    parser = subparsers.add_parser("compare", help="compare a simulated run with the demonstrations",
                                   description=__doc__)
    parser.add_argument("run", help="run folder (drake-lfd simulate --out), its run.bag or run.npz")
    parser.add_argument("demos", nargs="+", metavar="DEMO", help="demonstration bags")
    parser.add_argument("-o", "--output", required=True, help="folder for compare.md, compare.csv, compare_*.png")
    parser.add_argument("--config", help="preprocess YAML (default: the preprocessing defaults)")
    parser.set_defaults(func=run)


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


def run(args):
    from drake_lfd.analysis.compare import compare_run, summarize
    from drake_lfd.analysis.compare_plots import save_comparison_figures
    from drake_lfd.analysis.recording import load_demo_recordings, load_run_recording, recorded_object
    from drake_lfd.io.tables import markdown_table, write_csv
    from drake_lfd.io.yaml_config import load_preprocess_config
    from drake_lfd.io.atomic import atomic_path

    config = load_preprocess_config(args.config).validate()
    run_recording, header = load_run_recording(args.run, config)
    demos = load_demo_recordings(args.demos, config, progress=True)
    comparisons = compare_run(run_recording, demos, config)
    rows = [dict(dataclasses.asdict(c), object=c.object or "?") for c in comparisons]
    summary = summarize(comparisons, recorded_object(header))
    table = markdown_table(rows, _COLUMNS)
    text = "\n".join([f"# {args.run} against {len(demos)} demonstrations", "", table, "",
                      *summary_lines(summary), ""])
    out = Path(args.output)
    out.mkdir(parents=True, exist_ok=True)
    with atomic_path(out / "compare.md") as tmp:
        tmp.write_text(text, encoding="utf-8")
    write_csv(out / "compare.csv", rows)
    print(text)
    for path in [out / "compare.md", out / "compare.csv", *save_comparison_figures(run_recording, demos, config,
                                                                                     out)]:
        print(f"wrote {path}")
    return 0
