"""A campaign's spec: what is run (skill, objects, episodes, seed), how each episode is
perturbed, the sensor faults, the robot driver's command processing, injected misses and the
ablation. Loaded from YAML with Drake's
typed loader (`load_campaign_spec`); every field has a default, so a file states only what it
changes, and the defaults are the standard campaign. Lengths in m, angles in degrees, time in s.
`examples/campaigns/*.yaml` has a comment per field.
"""

import dataclasses as dc
import json
import tempfile
from pathlib import Path
from typing import Optional

from drake_lfd.app.ablations import ablation_error
from drake_lfd.errors import ConfigError
from drake_lfd.io.yaml_config import load_typed_yaml
from drake_lfd.station.scenario import OBJECTS, CommandInterface


@dc.dataclass
class Perturbations:
    # The stack moved uniformly within +- this in x and y, m.
    stack_xy: float = 0.03
    # ... and in height, m.
    stack_height: float = 0.02
    # ... and turned about the vertical within +- this, degrees.
    stack_yaw_deg: float = 0.0
    # The object moved within +- this (gap to the stack's near edge, and lateral), m.
    object_xy: float = 0.01
    # The object turned within +- this, degrees.
    object_yaw_deg: float = 10.0
    # The user's measurement error of the stack's x/y (the controller is told the measured
    # x/y and the nominal height: it finds the height by contact), m.
    believed_stack_xy: float = 0.005
    # The user's measurement error of the stack's yaw, degrees.
    believed_stack_yaw_deg: float = 0.0
    # The object never overhangs the stack's near edge by less than this gap, m.
    min_edge_gap: float = 0.005
    # The object's mass (and inertia) x a factor drawn uniformly in [lo, hi].
    object_mass_scale: list[float] = dc.field(default_factory=lambda: [1.0, 1.0])
    # Every contact's friction x a factor drawn uniformly in [lo, hi].
    friction_scale: list[float] = dc.field(default_factory=lambda: [1.0, 1.0])
    # The stack's hydroelastic modulus x a factor drawn log-uniformly in [lo, hi].
    stack_stiffness_scale: list[float] = dc.field(default_factory=lambda: [1.0, 1.0])


@dc.dataclass
class SensorFaults:
    # The scenario's sensor noise (std of each component) x this.
    noise_scale: float = 1.0
    # An untared force bias: each episode draws a direction uniformly on the sphere and a
    # magnitude uniformly in [0, this], N.
    force_bias_max: float = 0.0
    # Dropouts per second of the episode (a Poisson process over the first DROPOUT_HORIZON s).
    dropout_rate: float = 0.0
    # Each dropout's duration, drawn uniformly in [lo, hi], s.
    dropout_duration: list[float] = dc.field(default_factory=lambda: [0.02, 0.05])
    # Transport delay of the wrench, s (whole time steps of the scenario, 1 ms).
    delay: float = 0.0
    # The sensor's low-pass time constant, s; unset = the scenario's (0: none).
    lowpass_time_constant: Optional[float] = None


@dc.dataclass
class CampaignSpec:
    # The skill file (drake-lfd train), relative to the current folder.
    skill: str = ""
    # The objects, in turn (balanced): names of OBJECTS.
    objects: list[str] = dc.field(default_factory=lambda: list(OBJECTS))
    # Number of episodes.
    episodes: int = 20
    # Seed of the draws: episode i's draws depend only on (seed, i) and this spec.
    seed: int = 0
    # Simulated time per episode, s; 0 = the skill's motion plus every retry.
    max_time: float = 0.0
    # Shift every first slide beside the object (measures the retry).
    inject_miss: bool = False
    # The controller with one hand rule removed or put back (app/ablations.py; several joined
    # by "+", applied in that order).
    ablation: str = "full"
    # How each episode's scene is drawn.
    perturbations: Perturbations = dc.field(default_factory=Perturbations)
    # Faults of the F/T sensor's signal.
    sensor_faults: SensorFaults = dc.field(default_factory=SensorFaults)
    # What the robot's driver does to the joint command before the servo, in every episode
    # (the scenario's command_interface; default: nothing, the command as sent).
    command_interface: CommandInterface = dc.field(default_factory=CommandInterface)

    def validate(self, where="campaign spec"):
        unknown = [name for name in self.objects if name not in OBJECTS]
        if unknown or not self.objects:
            raise ConfigError(f"{where}: objects: expected names of {', '.join(OBJECTS)}, got {self.objects}")
        if self.seed < 0:
            raise ConfigError(f"{where}: seed: expected a number >= 0, got {self.seed}")
        if self.episodes < 1:
            raise ConfigError(f"{where}: episodes: expected a positive number, got {self.episodes}")
        if ablation_error(self.ablation):
            raise ConfigError(f"{where}: ablation: {ablation_error(self.ablation)}")
        if self.max_time < 0:
            raise ConfigError(f"{where}: max_time must be >= 0 s, got {self.max_time}")
        _check_ranges(self.perturbations, where, "perturbations")
        _check_ranges(self.sensor_faults, where, "sensor_faults")
        if self.perturbations.stack_stiffness_scale[0] <= 0:
            raise ConfigError(f"{where}: perturbations.stack_stiffness_scale must be > 0, "
                              f"got {self.perturbations.stack_stiffness_scale}")
        if not self.command_interface.low_pass_hz > 0:
            raise ConfigError(f"{where}: command_interface.low_pass_hz must be > 0 Hz, "
                              f"got {self.command_interface.low_pass_hz}")
        if self.sensor_faults.dropout_duration[0] <= 0:
            raise ConfigError(f"{where}: sensor_faults.dropout_duration must be > 0 s, "
                              f"got {self.sensor_faults.dropout_duration}")
        return self


def _check_ranges(section, where, name):
    """Every number of `section` >= 0 (None: unset), every [lo, hi] with 0 <= lo <= hi."""
    for field in dc.fields(section):
        value = getattr(section, field.name)
        if isinstance(value, list):
            if len(value) != 2 or not 0 <= value[0] <= value[1]:
                raise ConfigError(f"{where}: {name}.{field.name}: expected [lo, hi] with 0 <= lo <= hi, got {value}")
        elif value is not None and value < 0:
            raise ConfigError(f"{where}: {name}.{field.name} must be >= 0, got {value}")


def load_campaign_spec(path):
    """A CampaignSpec from YAML; unknown or mistyped fields and bad values are ConfigErrors
    naming the file and the field."""
    return load_typed_yaml(path, CampaignSpec, ConfigError, what="campaign spec")


def with_overrides(spec, where="command line", **fields):
    """The spec with the given fields replaced (those that are not None), validated."""
    return dc.replace(spec, **{name: value for name, value in fields.items() if value is not None}).validate(where)


def spec_of_results(results, skill=None, ablation=None):
    """The CampaignSpec a campaign's results.json (loaded: a dict) ran, validated as a spec file;
    `skill`, `ablation` (when given) in place of its own (a skill trained again, an ablation
    renamed since)."""
    fields = {**results["spec"], **({"ablation": ablation} if ablation else {})}
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "spec.yaml"
        path.write_text(json.dumps(fields))  # JSON is YAML
        spec = load_campaign_spec(path)
    return dc.replace(spec, skill=skill) if skill else spec
