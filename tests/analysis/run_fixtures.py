"""Fake runs made from shipped demos (no simulation): run.bag + run.npz as simulate writes them."""

import dataclasses
from pathlib import Path

from drake_lfd.io.rosbag.demo_bags import write_demo_bag
from drake_lfd.io.run_file import save_run
from drake_lfd.paths import DATA_DIR

DEMOS = Path(DATA_DIR) / "demos"
NOTEBOOK = DEMOS / "demo_05_notebook.bag"
BLOCK = DEMOS / "demo_13_wooden_block.bag"


def slowed(demo, factor):
    """The demo played `factor` times slower (stamps and sidecar phases stretched about its start)."""
    t0 = float(demo.pose_t[0])
    phases = {k: t0 + factor * (v - t0) for k, v in demo.sidecar["phases"].items()}
    return dataclasses.replace(demo, pose_t=t0 + factor * (demo.pose_t - t0),
                               wrench_t=t0 + factor * (demo.wrench_t - t0),
                               joints_t=None, q=None, sidecar=dict(demo.sidecar, phases=phases))


def write_fake_run(folder, demo):
    """run.bag (+ sidecar = run header) and run.npz with an executed-primitive log from the
    demo's true phases, like `drake-lfd simulate --out folder`."""
    folder.mkdir(parents=True, exist_ok=True)
    header = {"scenario": {"object": demo.sidecar["object"]}, "success": True}
    write_demo_bag(folder / "run.bag", dataclasses.replace(demo, sidecar=header))
    phases = demo.sidecar["phases"]
    t = demo.pose_t
    primitive = 1.0 + (t >= phases["approach_end"]) + (t >= phases["sliding_end"])
    save_run(folder / "run.npz", {"primitive": (t, primitive[:, None]), "wrench": (demo.wrench_t, demo.F_S)},
             header)
    return folder
