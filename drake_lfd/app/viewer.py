"""Meshcat viewing for the CLI: a live view (--meshcat) or an offline HTML replay (--html FILE)."""

from pathlib import Path

from drake_lfd.io.atomic import atomic_path


def add_viewer_arguments(parser):
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--meshcat", action="store_true",
                       help="open a live Meshcat view (prints its URL; runs in real time)")
    group.add_argument("--html", type=Path, metavar="FILE",
                       help="record the run to a self-contained HTML replay that opens offline")


def start_meshcat(args):
    """A Meshcat if the arguments ask for one (recording when --html), else None."""
    if not (args.meshcat or args.html):
        return None
    from pydrake.geometry import StartMeshcat
    meshcat = StartMeshcat()
    if args.html:
        meshcat.StartRecording(set_visualizations_while_recording=False)
    else:
        print(f"Meshcat: {meshcat.web_url()}")
    return meshcat


def finish_meshcat(meshcat, args):
    """Writes the HTML replay when --html was given."""
    if meshcat is None or not args.html:
        return
    meshcat.StopRecording()
    meshcat.PublishRecording()
    with atomic_path(args.html) as tmp:
        tmp.write_text(meshcat.StaticHtml())
    print(f"replay: {args.html}")
