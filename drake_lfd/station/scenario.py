"""The scenario: everything that varies between simulated episodes, loaded from YAML.

Loaded with Drake's typed YAML loader into dataclasses (like Drake's hardware_sim example);
every field has a default, so a YAML file only states what it changes. Lengths in metres,
angles in degrees where the name says so, time in seconds.
"""

import dataclasses as dc
import math
from pathlib import Path

from drake_lfd.errors import ConfigError, ScenarioError
from drake_lfd.io.yaml_config import load_typed_yaml
from drake_lfd.paths import MODELS_DIR

OBJECTS = ("book", "notebook", "clamp", "plate", "wooden_block")


@dc.dataclass
class ContactConfig:
    # "hydroelastic_with_fallback" or "hydroelastic" (MultibodyPlantConfig.contact_model).
    contact_model: str = "hydroelastic_with_fallback"
    # "similar", "lagged" or "sap": SAP-family solvers that honour the plant's joint PD.
    discrete_contact_approximation: str = "similar"
    # "polygon" (about 2x cheaper) or "triangle".
    contact_surface_representation: str = "polygon"


@dc.dataclass
class SensorModel:
    # White noise on each force component, N (Schunk Gamma SI-65-5 resolution: 1/40 N).
    force_noise_std: float = 0.025
    # White noise on each torque component, N*m (Gamma resolution: 1/800 N*m).
    torque_noise_std: float = 0.00125
    # Constant offset added to [Fx, Fy, Fz], N (an untared sensor).
    force_bias: list[float] = dc.field(default_factory=lambda: [0.0, 0.0, 0.0])
    # Constant offset added to [Tx, Ty, Tz], N*m.
    torque_bias: list[float] = dc.field(default_factory=lambda: [0.0, 0.0, 0.0])
    # Time constant of the sensor's first-order low-pass, s; 0 = none.
    lowpass_time_constant: float = 0.0
    # Seed of the noise generator (the same seed gives the same noise).
    seed: int = 0
    # Transport delay of the wrench, s: a whole number of time steps; 0 = none.
    delay: float = 0.0
    # Dropouts, [start, duration] pairs in s: the wrench holds its last value over each
    # (a reader whose messages stop coming); empty = none.
    dropouts: list[list[float]] = dc.field(default_factory=list)

    def validate(self, where, time_step):
        steps = self.delay / time_step
        if self.delay < 0 or abs(steps - round(steps)) > 1e-6:
            raise ScenarioError(f"{where}: sensor.delay must be a whole number of time steps "
                                f"({time_step} s) >= 0, got {self.delay}")
        for window in self.dropouts:
            if len(window) != 2 or window[0] < 0 or window[1] <= 0:
                raise ScenarioError(f"{where}: sensor.dropouts: expected [start >= 0, duration > 0] "
                                    f"pairs, got {window}")
        for name in ("force_noise_std", "torque_noise_std", "lowpass_time_constant"):
            if getattr(self, name) < 0:
                raise ScenarioError(f"{where}: sensor.{name} must be >= 0, got {getattr(self, name)}")


@dc.dataclass
class CommandInterface:
    # What the robot's driver does to each joint position command before the servo
    # (station/sim/driver_command_path.py): drake-franka-driver's low-pass, Hz (its
    # --low_pass_freq, 30 on the robot by default; >= 1000 = none, as in libfranka) ...
    low_pass_hz: float = 1000.0
    # ... and libfranka's rate limiter of the velocity, acceleration and jerk (the driver
    # always turns it on). The defaults: neither, the command reaches the servo as sent.
    limit_rate: bool = False

    def active(self):
        return self.low_pass_hz < NO_LOW_PASS_HZ or self.limit_rate

    def low_pass_time_constant(self):
        """The low-pass's time constant 1 / (2 pi f_c), s (0: none)."""
        return 1.0 / (2.0 * math.pi * self.low_pass_hz) if self.low_pass_hz < NO_LOW_PASS_HZ else 0.0


# libfranka: a low-pass cutoff at or above this (its kMaxCutoffFrequency) is none, Hz.
NO_LOW_PASS_HZ = 1000.0
# The robot's driver as it runs by default (drake-franka-driver: --low_pass_freq 30, limit_rate).
ROBOT_DRIVER = CommandInterface(low_pass_hz=30.0, limit_rate=True)


@dc.dataclass
class Scenario:
    # The object on the stack: one of OBJECTS, or "" for an empty stack.
    object: str = "book"
    # Position of the stack frame K (centre of the top face's near edge) in the world
    # (= robot base) frame, m. The default: near face 0.5 m from the base, 0.40 m tall.
    stack_position: list[float] = dc.field(default_factory=lambda: [0.5, 0.0, 0.40])
    # Rotation of the stack about the vertical, degrees.
    stack_yaw_deg: float = 0.0
    # Distance from the stack's near edge to the object's near edge, m.
    object_edge_gap: float = 0.02
    # Lateral offset of the object's centre from the stack's centre line, m.
    object_lateral_offset: float = 0.0
    # Rotation of the object about the vertical, relative to the stack, degrees.
    object_yaw_deg: float = 0.0
    # The object's mass x this (its rotational inertia too: the same density).
    object_mass_scale: float = 1.0
    # Every collision geometry's friction coefficients x this; Drake combines a pair's as
    # 2ab/(a+b), so every contact pair's friction is scaled by the same factor.
    friction_scale: float = 1.0
    # The stack's hydroelastic modulus x this (1e7 Pa in models/stack/box_stack.sdf).
    stack_stiffness_scale: float = 1.0
    # Initial arm configuration, rad (7); empty = the station's ready pose.
    q_initial: list[float] = dc.field(default_factory=list)
    # Initial finger closure, 0 open ... 1 closed.
    gripper_initial: float = 0.0
    # Plant time step, s (the Panda's control interface runs at 1 kHz).
    time_step: float = 0.001
    # Contact model settings.
    contact: ContactConfig = dc.field(default_factory=ContactConfig)
    # The F/T sensor's noise, bias and bandwidth.
    sensor: SensorModel = dc.field(default_factory=SensorModel)
    # The robot driver's processing of the joint command (default: none).
    command_interface: CommandInterface = dc.field(default_factory=CommandInterface)

    def validate(self, where="scenario"):
        if self.object not in OBJECTS + ("",):
            raise ScenarioError(f"{where}: object {self.object!r} is not one of {', '.join(OBJECTS)}")
        if len(self.stack_position) != 3:
            raise ScenarioError(f"{where}: stack_position needs 3 numbers, got {self.stack_position}")
        if self.q_initial and len(self.q_initial) != 7:
            raise ScenarioError(f"{where}: q_initial needs 7 joint angles, got {len(self.q_initial)}")
        if not 0.0 <= self.gripper_initial <= 1.0:
            raise ScenarioError(f"{where}: gripper_initial must be in [0, 1], got {self.gripper_initial}")
        if not 0.0 < self.time_step <= 0.01:
            raise ScenarioError(f"{where}: time_step must be in (0, 0.01] s, got {self.time_step}")
        for name in ("object_mass_scale", "friction_scale", "stack_stiffness_scale"):
            if not getattr(self, name) > 0:
                raise ScenarioError(f"{where}: {name} must be > 0, got {getattr(self, name)}")
        self.sensor.validate(where, self.time_step)
        if not self.command_interface.low_pass_hz > 0:
            raise ScenarioError(f"{where}: command_interface.low_pass_hz must be > 0 Hz "
                                f"(>= {NO_LOW_PASS_HZ:g}: none), got {self.command_interface.low_pass_hz}")
        if self.command_interface.active() and abs(self.time_step - 0.001) > 1e-12:
            raise ScenarioError(f"{where}: command_interface runs at libfranka's 1 kHz: it needs "
                                f"time_step 0.001 s, got {self.time_step}")
        return self


DEFAULT_SCENARIOS_DIR = MODELS_DIR / "scenarios"


def default_scenario_path(object_name="book") -> Path:
    return DEFAULT_SCENARIOS_DIR / f"{object_name}.yaml"


def load_scenario(path=None) -> Scenario:
    """Loads a scenario YAML (default: the book's); unknown or mistyped fields are errors."""
    path = path if path is not None else default_scenario_path()
    return load_typed_yaml(path, Scenario, ScenarioError, what=f"scenario (defaults: {DEFAULT_SCENARIOS_DIR})")


def parse_objects(text):
    """"all" or "book,plate" -> a tuple of object names, checked against OBJECTS."""
    if text == "all":
        return OBJECTS
    names = tuple(name.strip() for name in text.split(",") if name.strip())
    unknown = [name for name in names if name not in OBJECTS]
    if unknown or not names:
        raise ConfigError(f"--objects {text!r}: expected 'all' or a comma-separated list of "
                          f"{', '.join(OBJECTS)}")
    return names
