"""Meshcat viewing: a live view or an offline HTML replay of a run."""

from pathlib import Path

from drake_lfd.io.atomic import atomic_path


def add_viewer_arguments(parser):
    """--meshcat / --html FILE on an argparse parser (the CLI's station and simulate)."""
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--meshcat", action="store_true",
                       help="open a live Meshcat view (prints its URL; runs in real time)")
    group.add_argument("--html", type=Path, metavar="FILE",
                       help="record the run to a self-contained HTML replay that opens offline")


def start_meshcat(live=False, html=None):
    """A Meshcat for a live view (prints its URL) or recording for an HTML replay; None for neither."""
    if not (live or html):
        return None
    from pydrake.geometry import StartMeshcat
    meshcat = StartMeshcat()
    if html:
        meshcat.StartRecording(set_visualizations_while_recording=False)
    else:
        print(f"Meshcat: {meshcat.web_url()}")
    return meshcat


def finish_meshcat(meshcat, html=None):
    """Writes the HTML replay to `html` (atomic) when one was recorded; returns its path or None."""
    if meshcat is None or not html:
        return None
    meshcat.StopRecording()
    meshcat.PublishRecording()
    with atomic_path(html) as tmp:
        tmp.write_text(meshcat.StaticHtml())
    return Path(html)
