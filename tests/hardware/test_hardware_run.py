"""The hardware path end to end: the emulator's command gate, `drake-lfd run --hardware`
without a robot, and (slow) the emulator and the run as two processes over udpm ttl=0."""

import json
import re
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from drake import lcmt_panda_command, lcmt_panda_status
from pydrake.lcm import DrakeLcm

from drake_lfd.cli import main
from drake_lfd.errors import ConfigError
from drake_lfd.execution.command_shaping import MARGIN
from drake_lfd.robot import libfranka
from drake_lfd.app.controller import nominal_contact_pose
from drake_lfd.app.hardware_driver import StatusPacer, run_on_hardware
from drake_lfd.io.skill_file import load_skill
from drake_lfd.station.hardware.command_gate import STALE, WRONG_MODE, PandaCommandGate
from drake_lfd.station.hardware.config import HardwareConfig, load_hardware_config
from drake_lfd.station.hardware.lcm_codecs import cpp_serializer
from drake_lfd.robot.robot_model import Q_SCOOP_READY
from drake_lfd.station.scenario import default_scenario_path, load_scenario
from drake_lfd.station.sim.station import X_WK_of
from drake_lfd.station.hardware.watchdog import HardwareLinkError

NOW = 1765584000.0
REPO = Path(__file__).resolve().parents[2]
DRAKE_LFD = [sys.executable, "-m", "drake_lfd.cli"]


def command(utime, mode=lcmt_panda_status.CONTROL_MODE_POSITION, q=Q_SCOOP_READY):
    message = lcmt_panda_command()
    message.utime, message.control_mode_expected = utime, mode
    message.num_joint_position, message.joint_position = 7, list(q)
    return message


def gate_after(messages, expire_sec=0.1):
    """Feeds `messages` to a PandaCommandGate, one per 1 ms update: (accepted message, dropped)."""
    from pydrake.systems.analysis import Simulator

    gate = PandaCommandGate(period=0.001, expire_sec=expire_sec, clock=lambda: NOW)
    serializer = cpp_serializer(lcmt_panda_command)
    simulator = Simulator(gate)
    context = simulator.get_mutable_context()
    for k, message in enumerate(messages):
        value = serializer.CreateDefaultValue()
        serializer.Deserialize(message.encode(), value)
        gate.get_input_port().FixValue(context, value)
        simulator.AdvanceTo(0.001 * k + 0.0005)  # exactly one update (at k ms) sees it
    accepted = lcmt_panda_command.decode(serializer.Serialize(gate.get_output_port().EvalAbstract(context)))
    return accepted, gate.dropped(context)


def test_gate_drops_commands_whose_utime_is_far_from_the_wall_clock():
    fresh, late = command(int((NOW - 0.05) * 1e6)), command(int((NOW - 0.2) * 1e6), q=np.zeros(7))
    early = command(int((NOW + 0.2) * 1e6), q=np.ones(7))
    accepted, dropped = gate_after([fresh, late, late, early])  # `late` held 2 ms: one message
    assert accepted.utime == fresh.utime  # the last command within 0.1 s of the clock stays
    np.testing.assert_array_equal(accepted.joint_position, Q_SCOOP_READY)
    assert dropped == {STALE: 2}
    accepted, dropped = gate_after([late], expire_sec=0.5)  # the tolerance is the config's
    assert accepted.utime == late.utime and dropped == {}


def test_gate_drops_commands_not_in_position_mode():
    velocity = command(int(NOW * 1e6), mode=lcmt_panda_status.CONTROL_MODE_VELOCITY)
    accepted, dropped = gate_after([velocity])
    assert accepted.num_joint_position == 0  # nothing accepted: the receiver holds the arm
    assert dropped == {WRONG_MODE: 1}


def test_stack_pose_is_in_the_config(tmp_path):
    assert load_hardware_config().stack_pose == [0.5, 0.0, 0.4, 0.0]
    bad = tmp_path / "bad.yaml"
    bad.write_text("stack_pose: [0.5, 0.0]\n")
    with pytest.raises(ConfigError, match="stack_pose"):
        load_hardware_config(bad)


def test_run_without_a_robot_fails_on_the_missing_status(skill):
    # The press gain is derived before the wait (it needs no robot); then no status: the link error.
    config = HardwareConfig(lcm_url="memq://", first_status_timeout=0.1)
    learned = load_skill(skill)
    X_WTc = nominal_contact_pose(learned, X_WK_of(load_scenario(default_scenario_path("book"))))
    with pytest.raises(HardwareLinkError, match="no PANDA_STATUS message on memq://"):
        run_on_hardware(config, learned, X_WTc, lcm=DrakeLcm("memq://"))


# Two processes over real LCM: udpm multicast with ttl=0 (never leaves this machine) on a
# private port. Every subprocess is bounded and killed in a finally.

@pytest.fixture(scope="module")
def skill(tmp_path_factory):
    folder = tmp_path_factory.mktemp("skill")
    demos = sorted(str(p) for p in (REPO / "data" / "demos").glob("*.bag"))
    assert main(["preprocess", *demos, "-o", str(folder / "ds.npz")]) == 0
    assert main(["train", str(folder / "ds.npz"), "-o", str(folder / "skill.npz"), "--components", "15"]) == 0
    return folder / "skill.npz"


def loopback_config(tmp_path, extra=""):
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as probe:
        probe.bind(("", 0))
        port = probe.getsockname()[1]
    config = tmp_path / "loopback.yaml"
    config.write_text(f'lcm_url: "udpm://239.255.76.67:{port}?ttl=0"\n{extra}')
    return config


def start(args, out):
    return subprocess.Popen([*DRAKE_LFD, *args], stdout=out, stderr=subprocess.STDOUT, cwd=REPO, text=True)


def stop(process):
    if process.poll() is None:
        process.kill()
        process.wait(timeout=10)


def wait_for_line(path, pattern, process, timeout):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and process.poll() is None:
        if re.search(pattern, path.read_text()):
            return True
        time.sleep(0.1)
    return False


def run_pick(tmp_path, skill, emulator_flags, run_flags, config_extra=""):
    """The emulator and `run --hardware` as two processes over udpm ttl=0 (config_extra: more
    YAML lines of the hardware config) -> (run output, emulator output, the emulator's --result JSON)."""
    config = loopback_config(tmp_path, config_extra)
    emulator_log, run_log, result = tmp_path / "emulator.txt", tmp_path / "run.txt", tmp_path / "result.json"
    with open(emulator_log, "w") as emulator_out, open(run_log, "w") as run_out:
        emulator = start(["emulate-robot", "--scenario", "models/scenarios/book.yaml", "--config", str(config),
                          "--result", str(result), *emulator_flags], emulator_out)
        run = None
        try:
            assert wait_for_line(emulator_log, "emulating the Panda", emulator, timeout=60)
            run = start(["run", "--hardware", str(config), "--skill", str(skill), "--duration", "40", *run_flags],
                        run_out)
            assert run.wait(timeout=180) == 0, run_log.read_text()
            emulator.send_signal(signal.SIGINT)  # the emulator writes its result at exit
            emulator.wait(timeout=20)
        finally:
            stop(emulator)
            if run is not None:
                stop(run)
    return run_log.read_text(), emulator_log.read_text(), json.loads(result.read_text())


@pytest.mark.slow
def test_two_processes_pick_the_book_over_udpm_in_lockstep(tmp_path, skill):
    # The emulator keeps ~0.75 of real time in contact on this machine's 2 cores: in lockstep
    # (one step per command, the run paced on status) both share the emulator's clock.
    # The emulator's gate drops a command older than command_expire_sec by the wall clock, as
    # drake-franka-driver does (0.1 s; the gate's tests above); a machine loaded by
    # other work can hold either process that long, so here it is 1 s: every command must still
    # come fresh and in position mode.
    log = tmp_path / "commands.npz"
    out, emulator_out, result = run_pick(tmp_path, skill, ["--lockstep", "--command-log", str(log)],
                                         ["--pace-on-status"], config_extra="command_expire_sec: 1.0\n")
    # The run's process starts seconds after the emulator (imports): the emulator's clock waited
    # at 0 for its first command, so the run starts where the in-process episode does, whatever
    # its start took, and picks at the first attempt.
    with np.load(log) as commands:
        assert commands["t"][0] == 0.0, commands["t"][:3]
    assert re.search(r"lift complete: attempts 1, furthest primitive 3", out), out
    # Ground truth from the emulator's plant: the book rides on the scoop, >= 5 cm up.
    assert result["lift"]["success"] and result["lift"]["on_scoop"], result
    assert result["lift"]["lift_height"] >= 0.05, result
    assert result["dropped_commands"] == {}, emulator_out  # every command fresh and in position mode


@pytest.mark.slow
def test_no_command_reaches_the_arm_after_the_watchdog_gives_up(tmp_path, skill):
    """The robot's link falls silent mid-approach (the emulator stops status and wrench 1 s after
    the first command and keeps executing what it receives, logging each command with its own
    clock). From the emulator's log, never the wall clock: once the watchdog's status_timeout
    has passed, every command that reaches the arm is the held one (it is commanded nowhere
    new), and none reaches it after the run's stale_abort_after, checked at the paced run's steps.

    In lockstep the emulator's clock advances one control period per command that reaches it.
    Up to the cut the run is paced on its status (one command per status: none lost). After it
    the run, no longer paced, steps one tick per PACED_RESEND of silence, then, past
    PACED_SILENCE, a tenth of a second of commands at a time, of which Drake's LCM
    subscription keeps only some: the emulator's clock then runs behind the run's, never
    ahead, so both bounds below hold for a run that obeys them, and a run that kept commanding
    would push the emulator's clock past the second without end."""
    from drake_lfd.app.hardware_driver import PACED_RESEND

    config = loopback_config(tmp_path)
    hardware = load_hardware_config(config)
    silent_after, log = 1.0, tmp_path / "commands.npz"
    emulator_log, run_log = tmp_path / "emulator.txt", tmp_path / "run.txt"
    with open(emulator_log, "w") as emulator_out, open(run_log, "w") as run_out:
        # In lockstep, paced on status: the emulator's clock is the controller's command count.
        emulator = start(["emulate-robot", "--scenario", "models/scenarios/book.yaml", "--config", str(config),
                          "--lockstep", "--silent-after", str(silent_after), "--command-log", str(log)], emulator_out)
        run = None
        try:
            assert wait_for_line(emulator_log, "emulating the Panda", emulator, timeout=60)
            run = start(["run", "--hardware", str(config), "--skill", str(skill), "--duration", "60",
                         "--pace-on-status"], run_out)
            code = run.wait(timeout=300)  # a bound on a hang, not on the property
            emulator.send_signal(signal.SIGINT)  # it writes the log at exit
            emulator.wait(timeout=60)
        finally:
            stop(emulator)
            if run is not None:
                stop(run)
    out = run_log.read_text()
    assert code != 0, out
    assert re.search(r"STALE: no new message on PANDA_STATUS for [0-9.]+ s", out), out
    with np.load(log) as commands:
        t, q = commands["t"], commands["q"]
    period = hardware.control_period
    # One step per command received; the first, at time 0 (the emulator's clock waited for it),
    # drives the steps at 0 and 1 ms, as every lockstep's first tick.
    assert t[0] == 0.0 and t[1] == pytest.approx(1.5 * period, abs=1e-9)
    np.testing.assert_allclose(np.diff(t[1:]), period, atol=1e-9)
    cut = t[0] + silent_after
    assert np.max(np.abs(np.diff(q[t < cut], axis=0))) > 0  # the arm was moving before the cut
    # The last status left at cut - 1 ms; the watchdog's update and the limiter's take a period
    # each: from then on the command brakes to rest (the hardware station's limiter: at most
    # v / a + a / j of the run's time from the velocity v it has then, at its margin of
    # libfranka's acceleration a and jerk j; its limits are tests/hardware/test_hardware_station.py's:
    # here the run's clock jumps between the commands the emulator's counts), and is then held,
    # exactly. (At most status_timeout / period moving commands follow the cut, each one period
    # of the emulator's clock.)
    braking = t >= cut + hardware.status_timeout + 3 * period
    first = int(np.argmax(braking))
    a_max, j_max = MARGIN * libfranka.A_LIMIT, MARGIN * libfranka.J_LIMIT
    v = np.abs(q[first] - q[first - 1]) / period
    held = t >= t[first] + np.max(v / a_max + a_max / j_max) + 2 * period
    assert np.count_nonzero(held) > 100
    np.testing.assert_array_equal(q[held], np.repeat(q[held][:1], np.count_nonzero(held), axis=0))
    # The run gives up after stale_abort_after of stale, checked after each PACED_RESEND jump of
    # its clock (the status no longer paces it): then nothing reaches the arm.
    last = cut + hardware.status_timeout + hardware.stale_abort_after + 2 * PACED_RESEND + 3 * period
    assert t[-1] <= last, (t[-1], last)


def _status_message(utime):
    status = lcmt_panda_status()
    status.utime, status.num_joints = utime, 7
    for field in ("joint_position", "joint_position_desired", "joint_velocity", "joint_velocity_desired",
                  "joint_acceleration_desired", "joint_torque", "joint_torque_desired", "joint_torque_external"):
        setattr(status, field, [0.0] * 7)
    return status.encode()


def test_a_paced_run_starts_from_the_newest_status_not_the_first():
    # The run is built between the first status and its first step (the press gain's
    # derivation: ~0.3 s); the statuses of that wait are the robot's time at rest. The first
    # target anchors the newest one, and the next status is one control period later.
    lcm = DrakeLcm("memq://")
    first = 1_000_000
    pacer = StatusPacer(lcm, "PANDA_STATUS", first, silence_after=0.5, tick=0.001)
    for k in range(1, 301):          # 0.3 s of statuses at 1 kHz, queued while the run was built
        lcm.Publish("PANDA_STATUS", _status_message(first + 1000 * k))
    pacer.anchor()
    assert pacer.next_target(0.0) == 0.0
    lcm.Publish("PANDA_STATUS", _status_message(first + 301_000))
    assert pacer.next_target(0.0) == pytest.approx(0.001 + 0.0005, abs=1e-9)


class _WallClock:
    """A wall clock that moves on by `step` s each time it is read."""

    def __init__(self, step):
        self.now, self.step = 0.0, step

    def __call__(self):
        self.now += self.step
        return self.now


def test_a_paced_run_whose_robot_fell_behind_still_steps_one_tick_per_status():
    # After a silence the run's clock ran ahead of a lockstep robot's: the statuses that come
    # then stand for times the run has passed. Each still moves it one tick on (one command, so
    # one step of the robot), where a target behind the run's time stalled both until the next
    # silence: the run then outpaced the robot a silence at a time.
    lcm = DrakeLcm("memq://")
    pacer = StatusPacer(lcm, "PANDA_STATUS", 1_000_000, silence_after=0.5, tick=0.001, clock=_WallClock(1e-4))
    pacer.anchor()
    assert pacer.next_target(2.0) == 2.0
    lcm.Publish("PANDA_STATUS", _status_message(1_001_000))
    assert pacer.next_target(2.0) == pytest.approx(2.0015, abs=1e-9)   # in step
    lcm.Publish("PANDA_STATUS", _status_message(1_002_000))
    assert pacer.next_target(2.6015) == pytest.approx(2.6025, abs=1e-9)   # the robot 0.6 s behind


def test_a_silent_robot_gets_one_tick_per_resend_then_the_wall_clock():
    lcm = DrakeLcm("memq://")
    clock = _WallClock(1e-3)
    pacer = StatusPacer(lcm, "PANDA_STATUS", 1_000_000, silence_after=0.5, tick=0.001, resend_after=0.1, clock=clock)
    pacer.anchor()
    now = pacer.next_target(0.0005)
    targets = []
    for _ in range(8):               # no status: each call waits resend_after of wall time
        now = pacer.next_target(now)
        targets.append(now)
    steps = np.diff([0.0005] + targets)
    # Within the silence's first half second: one tick each (a lost command or status restarts
    # a robot in lockstep); past it the diagram time follows the wall clock, so the watchdog
    # sees the silence and the run ends as stale.
    np.testing.assert_allclose(steps[:4], 0.001)
    np.testing.assert_allclose(steps[5:], 0.1)
    assert clock.now == pytest.approx(0.8, abs=0.02)   # each call waited about 0.1 s
