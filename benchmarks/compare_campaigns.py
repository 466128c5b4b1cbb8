"""Per-episode comparison of two campaigns' results files (results.json or episodes.json; same spec): outcome, attempts, lift
height, end time and the supervisor's events, episode by episode, over the episodes both hold; and how many episodes'
whole records (every field but the wall time and `carried_from`, the carry-over's provenance: draws, forces, joint margins,
switch times, ...) are equal. The records are bit for bit the same only from the same code, inputs, CPU and libraries:
each file's machine and libraries are printed first ("not recorded" in files written before the field).

    python benchmarks/compare_campaigns.py BEFORE/results.json AFTER/results.json
"""
import json
import sys


def _environment(document):
    env = document.get("environment")
    if not env:
        return "not recorded"
    blas = env.get("blas") or {}
    packages = ", ".join(f"{name} {version}" for name, version in env["packages"].items())
    return (f"{env['cpu']} ({env['machine']}), Python {env['python']}, {packages}, "
            f"{blas.get('library')} {blas.get('version')} kernels {blas.get('architecture')}")


documents = [json.load(open(path)) for path in sys.argv[1:3]]
for label, document in zip(("before", "after"), documents):
    print(f"{label}: {_environment(document)}")
a, b = ({e["index"]: e for e in document["episodes"]} for document in documents)
both = sorted(set(a) & set(b))  # the episodes both hold (a shorter campaign of the same spec: its first ones)
a, b = [a[i] for i in both], [b[i] for i in both]
same = identical = 0
for x, y in zip(a, b):
    tx, ty = x.get("sim_time", x.get("time")), y.get("time", y.get("sim_time"))
    keys = ("success", "reason", "attempts", "stopped")
    diff = {k: (x[k], y[k]) for k in keys if x[k] != y[k]}
    dl = abs(x["lift_height"] - y["lift_height"])
    ev = [e[1] for e in x["events"]] == [e[1] for e in y["events"]]  # the decisions
    text = [e[2] for e in x["events"]] == [e[2] for e in y["events"]]  # reasons quote measured values
    evt = max((abs(e[0] - f[0]) for e, f in zip(x["events"], y["events"])), default=0.0)
    print(f"{x['index']:2d} {x['object']:12s} success {x['success']}->{y['success']} attempts {x['attempts']}->{y['attempts']} "
          f"lift {x['lift_height']*100:.3f}->{y['lift_height']*100:.3f} cm (d {dl*1e3:.4f} mm) time {tx:.3f}->{ty:.3f} "
          f"decisions same={ev} dt_max={evt:.4f} reasons same={text} {diff or ''}")
    same += (not diff) and ev
    identical += all(x[k] == y.get(k) for k in x if k not in ("wall_time", "carried_from"))
print(f"{identical}/{len(a)} episodes whose whole record but the wall time (and carried_from) is equal")
print(f"{same}/{len(a)} episodes with the same outcome, attempts and decisions")
