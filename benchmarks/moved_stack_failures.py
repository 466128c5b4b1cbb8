"""Where a moved-stack campaign fails: success by how near the object's nearest corner comes to the
stack's near edge (a turned object brings a corner forward: edge gap - (w/2 sin|yaw| + d/2 (1 - cos
yaw)), negative = overhanging), by the stack's height against the believed one and by whether the
blade ever touched the stack (the simulator's ground truth, `true_touch_s`, over all attempts);
with a second campaign of the same spec, which episodes it fixed and broke.

    python benchmarks/moved_stack_failures.py RESULTS.json [BASELINE_RESULTS.json]
"""

import argparse
import json
import math
import sys

from drake_lfd.station.objects import OBJECT_SPECS

CORNER_BINS_MM = [(-math.inf, 0.0), (0.0, 5.0), (5.0, 10.0), (10.0, math.inf)]
HEIGHT_BINS_CM = [(-math.inf, -3.5), (-3.5, 3.5), (3.5, math.inf)]


def nearest_corner_mm(episode):
    spec = OBJECT_SPECS[episode["object"]]
    yaw = math.radians(abs(episode["object_yaw_deg"]))
    forward = spec.width / 2 * math.sin(yaw) + spec.depth / 2 * (1 - math.cos(yaw))
    return 1000.0 * (episode["object_edge_gap"] - forward)


def height_offset_cm(episode):
    return 100.0 * (episode["stack_position"][2] - episode["believed_stack_position"][2])


def touched_stack(episode):
    """The blade touched the stack in some attempt (the simulator's ground truth)."""
    return episode.get("true_touch_s") is not None


def binned(episodes, value, bins, unit):
    lines = []
    for lo, hi in bins:
        inside = [e for e in episodes if lo <= value(e) < hi]
        label = (f"< {hi:g}" if lo == -math.inf else f">= {lo:g}" if hi == math.inf else f"{lo:g} .. {hi:g}")
        lines.append(f"| {label} {unit} | {sum(e['success'] for e in inside)} / {len(inside)} |")
    return lines


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results", help="a campaign's results.json")
    parser.add_argument("baseline", nargs="?", help="another campaign of the same spec")
    args = parser.parse_args()
    episodes = json.load(open(args.results))["episodes"]
    print(f"{sum(e['success'] for e in episodes)} / {len(episodes)} succeed\n")
    print("| nearest corner of the object behind the stack's edge | successes |\n|---|---|")
    print("\n".join(binned(episodes, nearest_corner_mm, CORNER_BINS_MM, "mm")))
    print("\n| stack height - believed | successes |\n|---|---|")
    print("\n".join(binned(episodes, height_offset_cm, HEIGHT_BINS_CM, "cm")))
    print("\n| the blade touched the stack (any attempt) | successes | of them overhanging |\n|---|---|---|")
    for label, group in (("yes", [e for e in episodes if touched_stack(e)]),
                         ("never", [e for e in episodes if not touched_stack(e)])):
        print(f"| {label} | {sum(e['success'] for e in group)} / {len(group)} | "
              f"{sum(nearest_corner_mm(e) < 0 for e in group)} |")
    print("\nfailures: index object, corner mm, height cm, attempts, touched the stack, reason")
    for e in episodes:
        if not e["success"]:
            print(f"  {e['index']:3d} {e['object']:<12} {nearest_corner_mm(e):6.1f} {height_offset_cm(e):5.1f} "
                  f"{e['attempts']} {'yes' if touched_stack(e) else 'never'} {e['reason']}")
    if args.baseline:
        base = {e["index"]: e for e in json.load(open(args.baseline))["episodes"]}
        fixed = [e["index"] for e in episodes if e["success"] and not base[e["index"]]["success"]]
        broken = [e["index"] for e in episodes if not e["success"] and base[e["index"]]["success"]]
        print(f"\nagainst {args.baseline}: fixed {len(fixed)} {fixed}, broke {len(broken)} {broken}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
