"""`drake-lfd simulate`: one closed-loop episode of a learned skill in the simulated station."""

from pathlib import Path

from drake_lfd.app.viewer import add_viewer_arguments, finish_meshcat, start_meshcat


def register(subparsers):
    parser = subparsers.add_parser(
        "simulate", help="run a learned skill in the simulated station (one episode)",
        description="Builds the sim station and the controller diagram (wired through the station "
                    "contract only), runs one episode, judges it by ground truth, writes the logs "
                    "(run.npz, run.bag) and the diagram graph.")
    parser.add_argument("--skill", required=True, type=Path, help="skill file (drake-lfd train)")
    parser.add_argument("--scenario", type=Path, help="scenario YAML (default: the book's)")
    parser.add_argument("--out", type=Path, default=Path("runs/latest"), help="log folder (default runs/latest)")
    parser.add_argument("--diagrams", type=Path, default=Path("diagrams"), help="graph folder (default ./diagrams)")
    add_viewer_arguments(parser)
    parser.set_defaults(func=run)


def run(args):
    from drake_lfd.app.jobs import simulate_to_folder
    from drake_lfd.app.run_loop import event_lines

    meshcat = start_meshcat(args.meshcat, args.html)
    episode, scenario, paths = simulate_to_folder(args.skill, args.scenario, args.out, args.diagrams, meshcat)
    replay = finish_meshcat(meshcat, args.html)
    if replay:
        print(f"replay: {replay}")
    r = episode.result
    print(f"{scenario.object}: {'SUCCESS' if r.success else 'FAILURE'} ({r.reason}); lifted "
          f"{r.lift_height * 100:.1f} cm; attempts {episode.attempts}; "
          f"{episode.time:.2f} s simulated in {episode.wall_time:.1f} s")
    for line in event_lines(episode):
        print(line)
    for path in paths:
        print(f"wrote {path}")
    return 0 if r.success else 1
