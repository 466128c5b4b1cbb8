"""Real campaigns of short episodes (1.5 s of simulated time each) through `drake-lfd campaign`:
the spec file, the flags over it, the sensor faults in a closed loop, the files written."""

import hashlib
import json
import platform
import subprocess
from pathlib import Path

import numpy as np

from drake_lfd.cli import main

ROOT = Path(__file__).resolve().parents[1]

SPEC = """skill: not-this-one.npz
episodes: 5
seed: 2
max_time: 1.5
objects: [plate, book]
perturbations:
  stack_yaw_deg: 3.0
  object_mass_scale: [0.8, 1.2]
  stack_stiffness_scale: [0.5, 2.0]
sensor_faults:
  noise_scale: 2.0
  force_bias_max: 1.0
  dropout_rate: 2.0
  delay: 0.003
"""


def test_a_spec_with_every_fault_runs_with_flags_over_it(tmp_path, shipped_skill_file):
    spec = tmp_path / "faults.yaml"
    spec.write_text(SPEC)
    out = tmp_path / "out"
    assert main(["campaign", "--config", str(spec), "--skill", str(shipped_skill_file), "--episodes", "2",
                 "--robot-driver", "--workers", "1", "-o", str(out)]) == 0
    results = json.loads((out / "results.json").read_text())
    header = results["spec"]
    assert header["skill"] == str(shipped_skill_file) and header["episodes"] == 2  # the flags
    assert header["command_interface"] == {"low_pass_hz": 30.0, "limit_rate": True}
    assert header["seed"] == 2 and header["sensor_faults"]["delay"] == 0.003       # the file
    episodes = results["episodes"]
    assert [e["object"] for e in episodes] == ["plate", "book"]
    for e in episodes:
        assert e["outcome"] == "duration" and abs(e["time"] - 1.5) < 0.1  # the short episode ran out
        assert e["dropouts"] and 0.8 <= e["object_mass_scale"] <= 1.2 and e["stack_yaw_deg"] != 0.0
    for name in ("campaign.md", "campaign.csv", "campaign.png"):
        assert (out / name).stat().st_size > 0
    # Provenance: the code's commit and the skill file's hash.
    assert results["complete"] is True
    head = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "HEAD"], capture_output=True, text=True).stdout.strip()
    assert results["code"]["commit"] == head
    assert results["skill"]["sha256"] == hashlib.sha256(Path(shipped_skill_file).read_bytes()).hexdigest()
    # ... and the machine and libraries (the records are bit for bit the same on the same ones).
    environment = results["environment"]
    assert environment["packages"]["numpy"] == np.__version__ and environment["packages"]["drake"] == "1.51.1"
    assert environment["python"] == platform.python_version() and environment["cpu"]
    assert all(e["wall_time"] > 0 for e in episodes)
    assert all(e["diff_ik_failures"] == [] for e in episodes)  # every diff IK step found a solution
    assert sorted(p.name for p in out.iterdir()) == ["campaign.csv", "campaign.md", "campaign.png", "results.json"]
