"""benchmarks/profile_split.py's reading of py-spy's raw stacks: each sample under the timed
runs' AdvanceTo counted once, for the plant's step, the innermost system callback, or Drake's
framework, and the shares put in units of the plant's step."""

import importlib.util
from pathlib import Path

import pytest

_PATH = Path(__file__).resolve().parents[2] / "benchmarks" / "profile_split.py"
_spec = importlib.util.spec_from_file_location("profile_split", _PATH)
profile = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(profile)

ADVANCE = "<module> (x.py:1);run_episode (drake_lfd/app/sim_driver.py:80);AdvanceTo (libdrake.so)"
PLANT = "drake::systems::Simulator<double>::HandleUnrestrictedUpdate (libdrake.so);drake::multibody::internal::DiscreteUpdateManager<double>::CalcDiscreteUpdate (libdrake.so)"
WITNESS = ("drake::systems::Simulator<double>::IntegrateContinuousState (libdrake.so);"
           "drake::systems::Simulator<double>::RedetermineActiveWitnessFunctionsIfNecessary (libdrake.so)")
# The force stop's callback pulls the wrench sensor's output: the sample is the sensor's.
NESTED = ("_update (drake_lfd/systems/force_stop.py:64);norm (drake_lfd/execution/force_stop.py:10);"
          "_calc_wrench (drake_lfd/systems/ft_sensor.py:41);dot (numpy/core.py:1)")


def write(tmp_path, name, lines):
    path = tmp_path / name
    path.write_text("\n".join(f"{stack} {n}" for stack, n in lines) + "\n")
    return path


def test_a_python_stack_counts_for_its_innermost_system_callback():
    frames = NESTED.split(";")
    assert profile.classify(frames) == "python: systems/ft_sensor"
    assert profile.classify(frames[:2]) == "python: systems/force_stop"  # its pure function is its own
    assert profile.classify(PLANT.split(";")) == "plant step"
    assert profile.classify(WITNESS.split(";")) == "framework"


def test_only_the_timed_runs_count_and_the_report_is_in_units_of_the_plant_step(tmp_path):
    recording = ADVANCE.replace("run_episode", "record_commands;run_skill")
    closed = write(tmp_path, "closed.txt", [(f"{ADVANCE};{PLANT}", 50), (f"{ADVANCE};{WITNESS}", 20),
                                            (f"{ADVANCE};{NESTED}", 30), (f"{recording};{PLANT}", 999),
                                            ("<module> (x.py:1);load_skill (drake_lfd/io/skill_file.py:3)", 77)])
    replay_advance = ADVANCE.replace("run_episode (drake_lfd/app/sim_driver.py:80)", "replay_rtf (closed_loop.py:90)")
    replay = write(tmp_path, "replay.txt", [(f"{replay_advance};{PLANT}", 40), (f"{replay_advance};{WITNESS}", 8),
                                            (f"{ADVANCE};{PLANT}", 500)])  # the replay's reference run: untimed
    counts, phases = profile.shares(closed, "run_episode")
    assert counts == {"plant step": 50, "framework": 20, "python: systems/ft_sensor": 30}
    assert sum(phases.values()) == 20
    text = profile.report(closed, replay)
    # closed: (50 + 20 + 30) / 50 = 2.0 P; replay: (40 + 8) / 40 = 1.2 P; predicted 1.2 / 2.0.
    assert "total: closed loop 2.000 P, replay 1.200 P: predicted closed loop / replay 0.600" in text
    assert "Python 0.600 P, framework 0.200 P" in text


def test_a_sample_without_the_plant_step_is_one_clear_error(tmp_path):
    empty = write(tmp_path, "closed.txt", [(f"{ADVANCE};{WITNESS}", 5)])
    with pytest.raises(SystemExit, match="closed.txt: no samples of the plant's step"):
        profile.shares(empty, "run_episode")
