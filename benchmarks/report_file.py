"""The benchmarks' `-o FILE`: the printed report, also written to a file."""


def write_report(path, text):
    """Writes `text` to `path` (its folder made as needed) when a path is given."""
    if path:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
