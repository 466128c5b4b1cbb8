"""The hardware station's LCM settings (channels, URL, rates, timeouts), loaded from YAML.

Loaded with Drake's typed YAML loader into a dataclass; every field has a default, so a
file only states what it changes (`models/hardware/default.yaml` states them all). Time
in seconds. The same config is read by the hardware station and by the robot emulator,
so both ends agree on the channels.
"""

import dataclasses as dc

from drake_lfd.errors import ConfigError
from drake_lfd.io.yaml_config import load_typed_yaml
from drake_lfd.paths import MODELS_DIR
from drake_lfd.station.scenario import CommandInterface

DEFAULT_HARDWARE_CONFIG = MODELS_DIR / "hardware" / "default.yaml"


@dc.dataclass
class HardwareConfig:
    # LCM URL shared with the driver. The default multicast group with ttl=0 never leaves
    # this machine; a real Panda's driver host needs ttl=1 on the robot's network.
    lcm_url: str = "udpm://239.255.76.67:7667?ttl=0"
    # Channel of lcmt_panda_command (position mode), read by drake-franka-driver.
    panda_command_channel: str = "PANDA_COMMAND"
    # Channel of lcmt_panda_status, published by drake-franka-driver at 1 kHz.
    panda_status_channel: str = "PANDA_STATUS"
    # Channel of lcmt_force_torque: the F/T sensor's wrench in its own frame S, N and N*m.
    ft_channel: str = "FT_SENSOR_WRENCH"
    # Channel of lcmt_robot_state carrying the gripper closure (one joint named
    # "scoop_gripper_closure", 0 open ... 1 closed).
    gripper_command_channel: str = "SCOOP_GRIPPER_COMMAND"
    # Period of the arm command (publishing, rate limit and watchdog ticks), s.
    control_period: float = 0.001
    # Period of the gripper command, s.
    gripper_command_period: float = 0.01
    # No new PANDA_STATUS for longer than this: brake the command to rest and raise watchdog.stale, s.
    status_timeout: float = 0.05
    # No new wrench message for longer than this: the same, s.
    wrench_timeout: float = 0.05
    # How long Simulator.Initialize waits for the first PANDA_STATUS before failing, s.
    first_status_timeout: float = 5.0
    # watchdog.stale held this long (the arm holding all the while): `drake-lfd run --hardware`
    # gives up and exits non-zero, s.
    stale_abort_after: float = 1.0
    # The joint stiffness the Panda's position interface runs at, N*m/rad (libfranka's
    # setJointImpedance; these are libfranka's examples' setDefaultBehavior), and its damping,
    # N*m*s/rad (Franka does not publish it: these are critical for each joint's own inertia at
    # the ready pose, 2 sqrt(K M_ii)): the servo the controller's press gain is derived
    # for (ControllerOptions.derive_press_gain). Set them to what your driver runs.
    joint_stiffness: list[float] = dc.field(default_factory=lambda: [3000.0, 3000.0, 3000.0, 2500.0, 2500.0,
                                                                      2000.0, 2000.0])
    joint_damping: list[float] = dc.field(default_factory=lambda: [80.0, 120.0, 90.0, 100.0, 22.0, 24.0, 8.5])
    # Where the stack of boxes is believed to be, [x, y, z, yaw_deg] in the robot base frame
    # (m, degrees): the skill's nominal contact pose moves with it. Measure it on the rig;
    # `drake-lfd run --stack X Y Z YAW_DEG` overrides it. Default: the book scenario's stack.
    stack_pose: list[float] = dc.field(default_factory=lambda: [0.5, 0.0, 0.4, 0.0])
    # Emulator: drop commands whose utime is further than this from the wall clock, s
    # (drake-franka-driver's --expire_sec, default 0.1).
    command_expire_sec: float = 0.1
    # The driver's low-pass of the position command, Hz (drake-franka-driver's --low_pass_freq,
    # default 30; at least 1000 turns it off, as in libfranka): the press gain's derivation
    # counts its lag, and the emulator runs it. Set it to what your driver runs ...
    driver_low_pass_hz: float = 30.0
    # ... and libfranka's rate limiter of it (velocity, acceleration and jerk; drake-franka-driver
    # always turns it on), which the emulator runs.
    driver_limit_rate: bool = True
    # Emulator: period of its PANDA_STATUS messages, s (the driver's rate is 1 kHz).
    status_publish_period: float = 0.001
    # Emulator: period of its wrench messages, s.
    wrench_publish_period: float = 0.001

    def driver_interface(self):
        """The driver's processing of the command, as a scenario's CommandInterface."""
        return CommandInterface(self.driver_low_pass_hz, self.driver_limit_rate)

    def validate(self, where="hardware config"):
        channels = [self.panda_command_channel, self.panda_status_channel, self.ft_channel,
                    self.gripper_command_channel]
        if any(not channel for channel in channels) or len(set(channels)) != len(channels):
            raise ConfigError(f"{where}: the four channels must be non-empty and distinct, "
                              f"got {channels}")
        for name in ("control_period", "gripper_command_period", "status_timeout",
                     "wrench_timeout", "first_status_timeout", "stale_abort_after",
                     "command_expire_sec", "status_publish_period", "wrench_publish_period"):
            if not getattr(self, name) > 0.0:
                raise ConfigError(f"{where}: {name} must be > 0 s, got {getattr(self, name)}")
        for name in ("status_timeout", "wrench_timeout"):
            if getattr(self, name) < 2 * self.control_period:
                raise ConfigError(f"{where}: {name} must be at least two control periods "
                                  f"({2 * self.control_period} s), got {getattr(self, name)}")
        if not self.driver_low_pass_hz > 0.0:
            raise ConfigError(f"{where}: driver_low_pass_hz must be > 0 Hz (>= 1000: no low-pass), "
                              f"got {self.driver_low_pass_hz}")
        if len(self.stack_pose) != 4:
            raise ConfigError(f"{where}: stack_pose must be [x, y, z, yaw_deg], got {self.stack_pose}")
        for name, unit in (("joint_stiffness", "N*m/rad"), ("joint_damping", "N*m*s/rad")):
            values = getattr(self, name)
            if len(values) != 7 or not all(v > 0.0 for v in values):
                raise ConfigError(f"{where}: {name} must be 7 positive numbers ({unit}), got {values}")
        if not self.lcm_url.startswith(("udpm://", "memq://")):
            raise ConfigError(f"{where}: lcm_url must be udpm://... or memq://, got {self.lcm_url!r}")
        return self


def load_hardware_config(path=None) -> HardwareConfig:
    """Loads a hardware config YAML (default: models/hardware/default.yaml); unknown or
    mistyped fields are errors."""
    path = path if path is not None else DEFAULT_HARDWARE_CONFIG
    return load_typed_yaml(path, HardwareConfig, ConfigError,
                           what=f"hardware config (default: {DEFAULT_HARDWARE_CONFIG})")
