"""Result tables as markdown and CSV (rows are dicts; columns are (key, title) pairs)."""

import csv

from drake_lfd.io.atomic import atomic_path


def _format(value):
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def markdown_table(rows, columns):
    lines = ["| " + " | ".join(title for _, title in columns) + " |",
             "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(_format(row[key]) for key, _ in columns) + " |" for row in rows]
    return "\n".join(lines)


def write_csv(path, rows):
    with atomic_path(path) as tmp, open(tmp, "w", newline="") as stream:
        writer = csv.DictWriter(stream, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
