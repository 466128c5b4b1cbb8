"""Writes a diagram's graph to .dot, and to .svg when Graphviz's `dot` is installed."""

import shutil
import subprocess
from pathlib import Path

from drake_lfd.io.atomic import atomic_path


def export_diagram_graph(diagram, out_dir, name, max_depth=1):
    """Returns the paths written: always `<name>.dot`, plus `<name>.svg` when `dot` exists."""
    out_dir = Path(out_dir)
    dot_path = out_dir / f"{name}.dot"
    with atomic_path(dot_path) as tmp:
        tmp.write_text(diagram.GetGraphvizString(max_depth=max_depth))
    written = [dot_path]
    dot = shutil.which("dot")
    if dot:
        svg_path = out_dir / f"{name}.svg"
        with atomic_path(svg_path) as tmp:
            subprocess.run([dot, "-Tsvg", str(dot_path), "-o", str(tmp)], check=True)
        written.append(svg_path)
    return written
