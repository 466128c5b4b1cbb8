"""A campaign's report: campaign.md (table + settings), campaign.csv, episodes.json, a plot."""

import json
from pathlib import Path

from drake_lfd.io.atomic import atomic_path
from drake_lfd.analysis.figures import pyplot, save_figure
from drake_lfd.io.tables import markdown_table, write_csv


def write_campaign_report(out_dir, results, rows, columns, header):
    out_dir = Path(out_dir)
    md = out_dir / "campaign.md"
    text = (f"# Campaign\n\n{json.dumps(header)}\n\n" + markdown_table(rows, columns) +
            "\n\nSuccess: ground truth, the object >= 5 cm above its resting height, on the scoop. "
            "Intervals: Wilson 95 %.\n")
    with atomic_path(md) as tmp:
        tmp.write_text(text)
    csv_path = out_dir / "campaign.csv"
    write_csv(csv_path, rows)
    episodes = out_dir / "episodes.json"
    with atomic_path(episodes) as tmp:
        tmp.write_text(json.dumps({"header": header, "episodes": results}, indent=1))
    return [md, csv_path, episodes, plot_success(out_dir / "campaign.png", rows)]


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
