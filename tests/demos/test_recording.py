"""One real simulated demo recorded as a rig would, written as a bag and read back; the record command."""

import dataclasses as dc

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from drake_lfd.cli import main
from drake_lfd.demos import recording
from drake_lfd.demos.recording import STAMP_EPOCH, demonstration_of
from drake_lfd.demos.scoop_motion import ScoopMotion
from drake_lfd.demos.scripted import run_scripted_scoop
from drake_lfd.demos.teacher import Attempt, TaughtDemo
from drake_lfd.io.rosbag.demo_bags import DEFAULT_FRAME_IDS, load_demonstration, write_demo_bag
from drake_lfd.robot.rig import TOOL_MASS
from drake_lfd.station.objects import OBJECT_SPECS
from drake_lfd.robot.panda_params import dh_forward_kinematics
from drake_lfd.station.scenario import default_scenario_path, load_scenario

T0 = STAMP_EPOCH + 100.0


@pytest.fixture(scope="module")
def taught():
    """The nominal scoop of the book, with the scenario's sensor noise: one simulation."""
    scenario = load_scenario(default_scenario_path("book"))
    motion = ScoopMotion()
    run = run_scripted_scoop(scenario, motion)
    result = run.result
    return TaughtDemo(scenario, run, [Attempt(motion, "draw", scenario.sensor.seed, result.success,
                                              result.lift_height, result.reason)])


@pytest.fixture(scope="module")
def loaded(taught, tmp_path_factory):
    path = tmp_path_factory.mktemp("recorded") / "demo_01_book.bag"
    write_demo_bag(path, demonstration_of(taught, T0, seed=0, index=1), compression="lz4")
    return load_demonstration(path)


def test_streams_have_the_rig_rates_and_frames(loaded):
    assert np.allclose(np.diff(loaded.pose_t), 0.01, atol=1e-6)
    assert np.allclose(np.diff(loaded.wrench_t), 0.001, atol=1e-6)
    assert np.allclose(np.diff(loaded.joints_t), 0.01, atol=1e-6)
    assert loaded.pose_t[0] == pytest.approx(T0, abs=1e-6)
    assert loaded.source["frame_ids"]["pose"] == DEFAULT_FRAME_IDS["pose"] == "panda_link0"
    assert loaded.source["frame_ids"]["wrench"] == DEFAULT_FRAME_IDS["wrench"]


def test_pose_is_the_forward_kinematics_of_the_joints(loaded, taught):
    assert np.array_equal(loaded.q, taught.run.state[:, :7])
    X_BF = np.array([dh_forward_kinematics(q) for q in loaded.q])
    # Independent FK: Franka's modified-DH table in numpy (the SDF is built from it).
    assert np.allclose(loaded.p_BF, X_BF[:, :3, 3], atol=1e-9)
    R_BF = Rotation.from_quat(loaded.quat_BF[:, [1, 2, 3, 0]]).as_matrix()
    assert np.allclose(R_BF, X_BF[:, :3, :3], atol=1e-9)
    # The flange moves: the recording is of the whole scoop, not a still arm.
    assert np.ptp(loaded.p_BF[:, 0]) > 0.1


def test_wrench_is_the_simulated_sensor_reading(loaded, taught):
    assert np.array_equal(loaded.F_S, taught.run.wrench)
    # Held still at the end, the sensor carries tool and book: |F| = (m_tool + m) g within
    # the noise (0.025 N per axis, averaged over 300 samples) and the holding's sway.
    holding = loaded.wrench_t > loaded.sidecar["phases"]["end"] - 0.3
    force = np.linalg.norm(loaded.F_S[holding, :3], axis=1).mean()
    assert force == pytest.approx((TOOL_MASS + OBJECT_SPECS["book"].mass) * 9.81, rel=0.01)


def test_sidecar_holds_outcome_and_true_phases_on_the_bag_clock(loaded, taught):
    sidecar = loaded.sidecar
    assert sidecar["success"] is True and sidecar["attempts"] == 1 and sidecar["object"] == "book"
    phases = sidecar["phases"]
    assert loaded.pose_t[0] < phases["approach_end"] < phases["sliding_end"] < phases["end"]
    assert phases["end"] == pytest.approx(loaded.pose_t[-1], abs=0.011)
    assert phases["approach_end"] - T0 == pytest.approx(taught.run.plan.phases["approach_end"])
    assert sidecar["scenario"] == dc.asdict(taught.scenario)
    assert ScoopMotion(**sidecar["motion"]) == taught.motion
    assert sidecar["attempt_log"][0]["kind"] == "draw"


@pytest.fixture
def fake_teacher(taught, monkeypatch):
    """record_demos with the module's one simulated demo standing in for every teaching."""
    calls = []

    def teach(scenario, rng, clumsy=False, hand=None, hand_rng=None):
        calls.append((scenario.object, rng.random(), clumsy, hand, hand_rng.random()))
        return dc.replace(taught, scenario=dc.replace(taught.scenario, object=scenario.object))

    monkeypatch.setattr(recording, "teach_demo", teach)
    return calls


def test_record_command_writes_one_bag_per_demo_and_a_table(fake_teacher, tmp_path, capsys):
    out = tmp_path / "demos"
    assert main(["demos", "record", "--objects", "book,plate", "--per-object", "2", "--seed", "7",
                 "--out", str(out)]) == 0
    names = ["demo_01_book.bag", "demo_02_book.bag", "demo_03_plate.bag", "demo_04_plate.bag"]
    assert sorted(p.name for p in out.glob("*.bag")) == names
    assert [clumsy for _, _, clumsy, _, _ in fake_teacher] == [True, False, True, False]
    assert all(hand is None for _, _, _, hand, _ in fake_teacher)      # the steady teacher by default
    table = capsys.readouterr().out.splitlines()
    assert table[0].split() == ["demo", "object", "attempts", "success", "lift", "[cm]"]
    assert table[3].split()[:4] == ["demo_03_plate.bag", "plate", "1", "yes"]
    demo = load_demonstration(out / "demo_03_plate.bag")
    assert demo.pose_t[0] == pytest.approx(STAMP_EPOCH + 300.0, abs=1e-6)
    assert demo.sidecar["object"] == "plate" and demo.sidecar["seed"] == 7
    # The same seed draws the same demos, whichever other objects are recorded.
    draws = list(fake_teacher)
    fake_teacher.clear()
    main(["demos", "record", "--objects", "plate", "--per-object", "1", "--seed", "7",
          "--out", str(tmp_path / "again")])
    assert fake_teacher[0] == draws[2]
    # The human teacher: the same motion draws, and its hand from a stream of its own.
    fake_teacher.clear()
    main(["demos", "record", "--objects", "plate", "--per-object", "1", "--seed", "7", "--teacher", "human",
          "--out", str(tmp_path / "human")])
    (obj, motion_draw, clumsy, hand, hand_draw), = fake_teacher
    assert (obj, motion_draw, clumsy, hand_draw) == (draws[2][0], draws[2][1], draws[2][2], draws[2][4])
    assert hand == recording.TEACHERS["human"] and hand is not None


def test_a_deliberate_miss_is_recorded_as_an_empty_lift(tmp_path):
    from drake_lfd.preprocess.config import PreprocessConfig
    from drake_lfd.preprocess.lift_loads import lift_load, lift_start
    from drake_lfd.preprocess.pipeline import condition

    rows = recording.record_misses(tmp_path, ["book"], per_object=1, seed=0, progress=False)
    assert [row["path"].name for row in rows] == ["miss_01_book.bag"] and not rows[0]["success"]
    miss = load_demonstration(rows[0]["path"])
    assert miss.sidecar["success"] is False and miss.sidecar["kind"] == "miss"
    assert miss.sidecar["reason"] == "object not on the scoop"
    assert miss.sidecar["failure"] == "empty lift" and miss.sidecar["object_rise_m"] < 0.003
    assert miss.pose_t[0] == pytest.approx(recording.MISS_EPOCH + 100.0, abs=1e-6)
    # The slide beside the book lifts nothing: the tared load is the scoop's inertia alone.
    c = condition(miss, PreprocessConfig())
    assert abs(lift_load(c, lift_start(c), PreprocessConfig())) < 0.5


def test_record_command_writes_ros2_folders(fake_teacher, tmp_path):
    assert main(["demos", "record", "--objects", "clamp", "--per-object", "1", "--storage", "mcap",
                 "--out", str(tmp_path)]) == 0
    assert load_demonstration(tmp_path / "demo_01_clamp").sidecar["object"] == "clamp"


@pytest.mark.parametrize("argv, message", [
    (["--objects", "book,spoon"], "--objects 'book,spoon': expected 'all' or"),
    (["--per-object", "0"], "--per-object 0: expected 1 or more"),
    (["--storage", "sqlite3", "--compression", "lz4"], "--compression lz4: only ros1 bags are chunk-compressed"),
    (["--misses-per-object", "2"], "--misses-per-object: give --failures-out DIR for them"),
    (["--misses-per-object", "-1", "--failures-out", "x"], "--misses-per-object -1: expected 0 or more"),
])
def test_record_command_rejects_bad_options_in_one_line(fake_teacher, tmp_path, capsys, argv, message):
    assert main(["demos", "record", "--out", str(tmp_path)] + argv) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1
    assert not list(tmp_path.iterdir())
