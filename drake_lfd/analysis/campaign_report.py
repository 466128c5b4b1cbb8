"""A campaign's report: campaign.md (table + settings), campaign.csv, a plot; campaigns side by
side from their results files (results.json, or the episodes.json of campaigns made before it)."""

import json
import re
from pathlib import Path

from drake_lfd.analysis.figures import pyplot, save_figure
from drake_lfd.analysis.switch_timing import TIMING_HEADER, switch_timing, timing_row
from drake_lfd.app.ablations import ABLATIONS
from drake_lfd.app.campaign import summarize
from drake_lfd.io.atomic import atomic_path
from drake_lfd.io.campaign_results import RESULTS_FILE
from drake_lfd.io.tables import markdown_table, write_csv

COLUMNS = [("object", "object"), ("episodes", "episodes"), ("successes", "successes"),
           ("success_rate", "success rate"), ("wilson_lo", "95 % lo"), ("wilson_hi", "95 % hi"),
           ("mean_attempts", "mean attempts"), ("failures", "failure reasons (count)")]


def write_campaign_report(out_dir, rows, columns, header, episodes=()):
    """campaign.md (the header as JSON, the table; with the episodes' records, their switches
    against the true phase when they logged it), campaign.csv (the rows) and campaign.png
    (success per object) in out_dir -> their paths."""
    out_dir = Path(out_dir)
    md = out_dir / "campaign.md"
    text = (f"# Campaign\n\n{json.dumps(header)}\n\n" + markdown_table(rows, columns) +
            "\n\nSuccess: ground truth, the object >= 5 cm above its resting height, on the scoop. "
            "Intervals: Wilson 95 %.\n" + switch_timing_section(episodes))
    with atomic_path(md) as tmp:
        tmp.write_text(text)
    csv_path = out_dir / "campaign.csv"
    write_csv(csv_path, rows)
    return [md, csv_path, plot_success(out_dir / "campaign.png", rows)]


def switch_timing_section(episodes):
    """campaign.md's section on the switches against the simulator's true phase
    (analysis/switch_timing.py); "" when no episode logged it."""
    timing = switch_timing(list(episodes))
    if timing is None:
        return ""
    text = ("\n## The switches against the true phase (the simulator's)\n\n" + TIMING_HEADER + "\n" +
            timing_row("this campaign", timing) + "\n")
    for confusion, what in ((timing.confusion, "The belief's most probable primitive"),
                            (timing.decision_confusion, "The decided primitive")):
        if confusion is not None:
            text += (f"\n{what} against the true phase, frames (rows: true 1-3; "
                     "columns: decoded 1-3):\n\n| true \\ decoded | 1 | 2 | 3 |\n|---|---|---|---|\n" +
                     "".join(f"| {i + 1} | " + " | ".join(map(str, row)) + " |\n" for i, row in enumerate(confusion)))
    return text


def plot_success(path, rows):
    fig, ax = pyplot().subplots(figsize=(6, 3.2))
    names = [row["object"] for row in rows]
    rates = [row["success_rate"] for row in rows]
    low = [max(row["success_rate"] - row["wilson_lo"], 0.0) for row in rows]  # fp: 1 - 1e-17
    high = [max(row["wilson_hi"] - row["success_rate"], 0.0) for row in rows]
    ax.bar(names, rates, color=["tab:blue"] * (len(rows) - 1) + ["tab:gray"], yerr=[low, high], capsize=4)
    for i, row in enumerate(rows):
        ax.text(i, 0.02, f"{row['successes']}/{row['episodes']}", ha="center", color="white")
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("success rate (Wilson 95 %)")
    return save_figure(fig, path, dpi=120)


def _cell(row):
    """'k/n (lo–hi %)' of a summary row: successes and the Wilson 95 % interval."""
    return f"{row['successes']}/{row['episodes']} ({100 * row['wilson_lo']:.0f}–{100 * row['wilson_hi']:.0f} %)"


def failure_kind(reason):
    """A failure reason without its measured figure ("lifted only 0.3 cm" -> "lifted < 5 cm")."""
    return re.sub(r"lifted only -?[0-9.]+ cm", "lifted < 5 cm", reason)


def campaign_results_file(folder):
    """The results file of a campaign folder: results.json, or episodes.json (before results.json);
    None if it has neither. Both hold {"episodes": [record, ...]}."""
    for name in (RESULTS_FILE, "episodes.json"):
        if (Path(folder) / name).is_file():
            return Path(folder) / name
    return None


def comparison_table(campaigns):
    """Markdown table of campaigns side by side: one row per (label, results file path), one
    column per object and one for all, each cell successes/episodes with the Wilson 95 %
    interval, and the kinds of failure over all (`failure_kind`) with their counts."""
    rows, objects = [], None
    for label, path in campaigns:
        results = [dict(r, reason=failure_kind(r["reason"])) for r in json.loads(Path(path).read_text())["episodes"]]
        summary = {row["object"]: row for row in summarize(results)}
        objects = objects or [name for name in summary if name != "all"]
        rows.append({"campaign": label, **{name: _cell(summary[name]) for name in objects + ["all"]},
                     "failures": summary["all"]["failures"]})
    return markdown_table(rows, [("campaign", "controller")] + [(name, name) for name in objects] +
                          [("all", "all"), ("failures", "failure reasons (count)")])


def ablation_campaigns(folder):
    """[(name, results file of NAME/)] of the campaigns under `folder`: the ablations in
    app.ablations.ABLATIONS' order, then any other folders by name."""
    found = {sub.name: campaign_results_file(sub) for sub in sorted(Path(folder).iterdir()) if sub.is_dir()}
    found = {name: path for name, path in found.items() if path is not None}
    order = [name for name in ABLATIONS if name in found] + sorted(set(found) - set(ABLATIONS))
    return [(name, found[name]) for name in order]
