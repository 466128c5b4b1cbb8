"""`drake-lfd emulate-robot`: the simulated Panda behind the hardware station's LCM protocol."""

from pathlib import Path


def register(subparsers):
    emulate = subparsers.add_parser(
        "emulate-robot", help="run the sim station as a stand-in for the Panda, its F/T sensor "
                              "and gripper on LCM, in real time")
    emulate.add_argument("--scenario", type=Path, help="scenario YAML (default: the book's)")
    emulate.add_argument("--config", type=Path,
                         help="hardware config YAML (default: models/hardware/default.yaml)")
    emulate.add_argument("--duration", type=float, default=float("inf"),
                         help="seconds to run (default: until interrupted)")
    emulate.set_defaults(func=run_emulate_robot)


def run_emulate_robot(args):
    from pydrake.lcm import DrakeLcm
    from pydrake.systems.analysis import Simulator

    from drake_lfd.station.emulator import build_emulator
    from drake_lfd.station.hardware_config import load_hardware_config
    from drake_lfd.station.scenario import load_scenario

    scenario = load_scenario(args.scenario)
    config = load_hardware_config(args.config)
    emulator = build_emulator(scenario, config, DrakeLcm(config.lcm_url))
    simulator = Simulator(emulator)
    simulator.set_target_realtime_rate(1.0)
    simulator.Initialize()
    print(f"emulating the Panda on {config.lcm_url}: commands on {config.panda_command_channel}, "
          f"status on {config.panda_status_channel}, wrench on {config.ft_channel}, gripper on "
          f"{config.gripper_command_channel} (Ctrl-C stops)", flush=True)
    try:
        simulator.AdvanceTo(args.duration)
    except KeyboardInterrupt:
        pass
    context = simulator.get_context()
    print(f"stopped at t = {context.get_time():.2f} s, real-time factor "
          f"{simulator.get_actual_realtime_rate():.2f}")
    return 0
