"""`drake-lfd emulate-robot`: the simulated Panda behind the hardware station's LCM protocol.
`drake-lfd run --hardware`: a learned skill on the robot (or the emulator) over LCM."""

import dataclasses as dc
import sys
from pathlib import Path

import numpy as np


def register(subparsers):
    emulate = subparsers.add_parser(
        "emulate-robot", help="run the sim station as a stand-in for the Panda, its F/T sensor "
                              "and gripper on LCM, in real time")
    emulate.add_argument("--scenario", type=Path, help="scenario YAML (default: the book's)")
    emulate.add_argument("--config", type=Path,
                         help="hardware config YAML (default: models/hardware/default.yaml)")
    emulate.add_argument("--duration", type=float, default=float("inf"),
                         help="seconds to run (default: until interrupted)")
    emulate.add_argument("--lockstep", action="store_true",
                         help="wait for the controller: one control period per received command "
                              "(pair it with `run --pace-on-status` when this machine cannot keep "
                              "real time); its clock waits at 0 for the first command (the status "
                              "of time 0 published again meanwhile), and runs on by the wall clock "
                              "once none came for 1 s")
    emulate.add_argument("--result", type=Path, metavar="FILE",
                         help="when it stops (duration or Ctrl-C/SIGINT), write FILE (JSON): time, "
                              "real-time factor, dropped commands and the ground truth of the pick "
                              "(lifted on the scoop?)")
    emulate.add_argument("--silent-after", type=float, metavar="T",
                         help="with --lockstep, a fault: T s (emulator time) after the first command, "
                              "publish no status and no wrench (a lost link) while still executing every "
                              "command received")
    emulate.add_argument("--command-log", type=Path, metavar="FILE",
                         help="with --lockstep: when it stops, write FILE (.npz): every command applied, "
                              "t (emulator time, s) and q (rad)")
    emulate.set_defaults(func=run_emulate_robot)

    run = subparsers.add_parser(
        "run", help="run a learned skill on the Panda over LCM (drake-franka-driver or emulate-robot)",
        description="Builds the hardware station and the controller, waits for the first "
                    "PANDA_STATUS, runs in real time until the lift completes, the supervisor "
                    "stops or --duration; exits non-zero if the robot or the F/T sensor goes "
                    "silent for longer than the config's stale_abort_after.")
    run.add_argument("--hardware", required=True, type=Path, metavar="CONFIG",
                     help="hardware config YAML (e.g. models/hardware/default.yaml)")
    run.add_argument("--skill", required=True, type=Path, help="skill file (drake-lfd train)")
    run.add_argument("--stack", type=float, nargs=4, metavar=("X", "Y", "Z", "YAW_DEG"),
                     help="believed stack pose in the base frame (default: the config's stack_pose)")
    run.add_argument("--duration", type=float, help="stop after this many seconds (default: no limit)")
    run.add_argument("--realtime-rate", type=float, default=1.0,
                     help="target real-time rate (default 1; ignored with --pace-on-status)")
    run.add_argument("--pace-on-status", action="store_true",
                     help="advance on the PANDA_STATUS stamps instead of the wall clock: for an "
                          "emulator slower than real time (a real Panda needs no pacing)")
    run.add_argument("--log", type=Path, metavar="DIR", help="write DIR/run.npz (every logged signal) and DIR/run.bag (the demos' topics)")
    run.set_defaults(func=run_hardware)


def run_emulate_robot(args):
    from drake_lfd.errors import ConfigError
    from drake_lfd.station.emulator.loop import run_emulator, write_command_log, write_emulator_result
    from drake_lfd.station.hardware.config import load_hardware_config
    from drake_lfd.station.scenario import load_scenario

    if args.command_log and not args.lockstep:
        raise ConfigError("--command-log: only with --lockstep (the emulator logs the commands it steps on)")
    if args.silent_after is not None and not args.silent_after >= 0:
        raise ConfigError(f"--silent-after: expected a time >= 0 s, got {args.silent_after}")
    scenario = load_scenario(args.scenario)
    config = load_hardware_config(args.config)
    result = run_emulator(scenario, config, args.duration, args.lockstep, silent_after=args.silent_after,
                          on_ready=lambda: print(
        f"emulating the Panda on {config.lcm_url}: commands on {config.panda_command_channel}, "
        f"status on {config.panda_status_channel}, wrench on {config.ft_channel}, gripper on "
        f"{config.gripper_command_channel}{' in lockstep' if args.lockstep else ''} "
        "(Ctrl-C or SIGTERM stops)", flush=True))
    print(f"stopped at t = {result.time:.2f} s, real-time factor {result.real_time_factor:.2f}")
    dropped = result.dropped_commands
    print("dropped commands: " + (", ".join(f"{n} ({why})" for why, n in sorted(dropped.items()))
                                  if dropped else "none"), flush=True)
    if result.lift is not None:
        print(f"ground truth: {result.lift.reason} (rise {result.lift.lift_height * 100:.1f} cm)", flush=True)
    if args.result:
        print(f"wrote {write_emulator_result(result, args.result)}", flush=True)
    if args.command_log:
        print(f"wrote {write_command_log(result, args.command_log)}", flush=True)
    return 0


def run_hardware(args):
    from pydrake.math import RigidTransform, RotationMatrix

    from drake_lfd.app.controller import nominal_contact_pose
    from drake_lfd.app.run_loop import event_lines, save_run_files
    from drake_lfd.io.skill_file import load_skill
    from drake_lfd.station.hardware.config import load_hardware_config
    from drake_lfd.app.hardware_driver import run_on_hardware

    config = load_hardware_config(args.hardware)
    skill = load_skill(args.skill)
    x, y, z, yaw_deg = args.stack if args.stack else config.stack_pose
    X_WK = RigidTransform(RotationMatrix.MakeZRotation(np.radians(yaw_deg)), [x, y, z])
    print(f"waiting for {config.panda_status_channel} on {config.lcm_url} ...", flush=True)
    run = run_on_hardware(config, skill, nominal_contact_pose(skill, X_WK), duration=args.duration,
                          realtime_rate=args.realtime_rate, pace_on_status=args.pace_on_status,
                          on_start=lambda q: print(
                              f"running from q = {np.round(q, 3).tolist()}", flush=True))
    if args.log:
        header = {"hardware_config": dc.asdict(config), "skill": str(args.skill), "stack_pose": [x, y, z, yaw_deg]}
        for path in save_run_files(run, args.log, header):
            print(f"wrote {path}")
    if run.outcome == "stale":
        silent = ", ".join(f"{name} for {age:.2f} s" for name, age in run.stale.items())
        print(f"STALE: no new message on {silent} (limit {config.stale_abort_after} s): held the "
              f"arm at its last command and gave up at t = {run.time:.2f} s", file=sys.stderr, flush=True)
        return 2
    print(f"{run.outcome}: attempts {run.attempts}, furthest primitive {run.highest_primitive}, "
          f"{run.time:.2f} s in {run.wall_time:.1f} s wall")
    for line in event_lines(run):
        print(line)
    return 0
