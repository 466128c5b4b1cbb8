"""`drake-lfd station` and `drake-lfd diagram`: build the simulated station, run or draw it."""

from pathlib import Path

import numpy as np

from drake_lfd.app.viewer import add_viewer_arguments, finish_meshcat, start_meshcat


def register(subparsers):
    station = subparsers.add_parser(
        "station", help="build a scenario's station, hold the arm for N seconds, summarize")
    station.add_argument("--scenario", type=Path, help="scenario YAML (default: the book's)")
    station.add_argument("--seconds", type=float, default=2.0, help="simulated time (default 2)")
    add_viewer_arguments(station)
    station.set_defaults(func=run_station)

    diagram = subparsers.add_parser("diagram", help="write the station's graph (.dot, .svg)")
    diagram.add_argument("--scenario", type=Path, help="scenario YAML (default: the book's)")
    diagram.add_argument("--out", type=Path, default=Path("diagrams"), help="folder (default ./diagrams)")
    diagram.add_argument("--max-depth", type=int, default=1, help="nesting levels drawn (default 1)")
    diagram.set_defaults(func=run_diagram)


def run_station(args):
    from drake_lfd.station.scenario import load_scenario
    from drake_lfd.station.sim.hold import hold_ready_pose

    scenario = load_scenario(args.scenario)
    meshcat = start_meshcat(args.meshcat, args.html)
    report = hold_ready_pose(scenario, args.seconds, meshcat, realtime=args.meshcat)
    replay = finish_meshcat(meshcat, args.html)
    if replay:
        print(f"replay: {replay}")
    print(f"scenario: object={scenario.object or '(none)'} stack at {scenario.stack_position} "
          f"time step {scenario.time_step} s, {scenario.contact.contact_model}/"
          f"{scenario.contact.discrete_contact_approximation}")
    print(f"simulated {report.seconds:.2f} s in {report.wall_time:.2f} s (real-time factor "
          f"{report.real_time_factor:.2f})")
    print(f"arm tracking error max {report.max_tracking_error * 1e3:.3f} mrad")
    print("ft_sensor.wrench [Fx Fy Fz Tx Ty Tz] = " + " ".join(f"{v:+.3f}" for v in report.wrench)
          + f"  (|F| = {np.linalg.norm(report.wrench[:3]):.3f} N)")
    print(f"contacts: {report.hydroelastic_contacts} hydroelastic, {report.point_contacts} point")
    if scenario.object:
        print(f"{scenario.object}: at {np.round(report.p_WO, 4).tolist()} m, moved "
              f"{report.object_drift * 1e3:.2f} mm")
    return 0


def run_diagram(args):
    from drake_lfd.app.diagram_export import export_diagram_graph
    from drake_lfd.station.scenario import load_scenario
    from drake_lfd.station.sim.station import build_sim_station

    station = build_sim_station(load_scenario(args.scenario))
    for path in export_diagram_graph(station, args.out, "sim_station", args.max_depth):
        print(path)
    return 0
