"""`RigDescription`: what a recording's rig is, so other robots' recordings are read right.

Our rig (flange -> 60 deg wedge -> Schunk Gamma -> scoop gripper, `rig.py`) is the default,
built from the exact constants of `rig.py`; `models/rigs/scoop_rig.yaml` writes the same rig as a
commented file and `examples/rig_franka_state.yaml` a FrankaState recording's. The CLI loads one
with `--rig FILE` (Drake's typed YAML loader, io/yaml_config.py); this module stays Drake-free.

Frames (monogram notation): B robot base, F flange, P the frame the recorded pose is of (F or
T), S the sensor's measuring frame, T the tool frame the skill is learned in, Gcm the tool's
centre of mass.
"""

from dataclasses import asdict, dataclass, field
from typing import Optional

import numpy as np

from drake_lfd.errors import ConfigError
from drake_lfd.robot import rig

POSE_FRAMES = ("flange", "tool")
ORTHONORMAL_TOLERANCE = 1e-9


def rotation_from_rpy_deg(rpy_deg):
    """R = Rz(yaw) Ry(pitch) Rx(roll) (Drake's RollPitchYaw, an SDF <pose>'s angles), degrees."""
    r, p, y = np.radians(np.asarray(rpy_deg, dtype=float))
    Rx = np.array([[1.0, 0.0, 0.0], [0.0, np.cos(r), -np.sin(r)], [0.0, np.sin(r), np.cos(r)]])
    Ry = np.array([[np.cos(p), 0.0, np.sin(p)], [0.0, 1.0, 0.0], [-np.sin(p), 0.0, np.cos(p)]])
    Rz = np.array([[np.cos(y), -np.sin(y), 0.0], [np.sin(y), np.cos(y), 0.0], [0.0, 0.0, 1.0]])
    return Rz @ Ry @ Rx


@dataclass
class FramePose:
    """A frame's pose in its parent: translation (m) and either rpy_deg (roll, pitch, yaw in
    degrees, R = Rz Ry Rx) or rotation (3 rows of 3)."""
    translation: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    rpy_deg: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    rotation: Optional[list[list[float]]] = None

    def matrix(self):
        """The 4x4 homogeneous transform."""
        X = np.eye(4)
        X[:3, :3] = rotation_from_rpy_deg(self.rpy_deg) if self.rotation is None else np.asarray(self.rotation)
        X[:3, 3] = self.translation
        return X

    def check(self, where, name):
        def fail(expected):
            raise ConfigError(f"{where}: field '{name}': expected {expected}")
        if len(self.translation) != 3 or len(self.rpy_deg) != 3:
            fail("translation and rpy_deg of 3 numbers each")
        if self.rotation is not None and any(self.rpy_deg):
            fail("rpy_deg or rotation, not both")
        if self.rotation is not None:
            R = np.asarray(self.rotation, dtype=float)
            if R.shape != (3, 3) or not np.all(np.isfinite(R)):
                fail("rotation as 3 rows of 3 numbers")
            if np.abs(R.T @ R - np.eye(3)).max() > ORTHONORMAL_TOLERANCE or abs(np.linalg.det(R) - 1) > ORTHONORMAL_TOLERANCE:
                fail(f"a rotation matrix (orthonormal, det +1, to {ORTHONORMAL_TOLERANCE})")
        if not np.all(np.isfinite(self.matrix())):
            fail("finite numbers")


@dataclass
class RigDescription:
    # What the rig is, in a few words (it goes into the dataset's header).
    name: str = "drake-lfd scoop rig: Panda flange, 60 deg wedge, Schunk Gamma, scoop gripper"
    # What the recorded pose is the pose of: "flange" (the arm's flange F; the transforms below
    # give the tool) or "tool" (already the tool frame T, used as is).
    pose_of: str = "flange"
    # The sensor's measuring frame S in the flange frame F (None: ours, rig.X_FS).
    X_FS: Optional[FramePose] = None
    # The tool frame T in S (None: ours, rig.X_ST): origin at the point of contact (our blade
    # tip), x along the sliding direction, z normal to the face objects rest on.
    X_ST: Optional[FramePose] = None
    # +1: the wrench is the load applied to the sensor's tool side (ours; FrankaState's
    # K_F_ext_hat_K); -1: the sensor reports the opposite sign.
    wrench_sign: int = 1
    # True when the recorded wrench already has the tool's own weight and inertia removed
    # (FrankaState's external wrench estimate): then nothing is tared.
    wrench_load_compensated: bool = False
    # Everything outboard of the sensor: mass (kg), centre of mass in S (m), rotational inertia
    # about it in S (kg m^2, 3 rows of 3); used to tare the tool's load.
    tool_mass_kg: float = rig.TOOL_MASS
    p_SGcm_S: list[float] = field(default_factory=lambda: rig.p_SGcm_S.tolist())
    I_SGcm_S: list[list[float]] = field(default_factory=lambda: rig.I_SGcm_S.tolist())
    # The sensor's measuring range per axis: |Fx| |Fy| |Fz| in N, |Tx| |Ty| |Tz| in N*m (the Gamma's
    # SI-130-10 calibration: our demos' impacts reach 46 N and 9.2 N*m at the sensor, which would
    # saturate SI-65-5's 5 N*m). A reading beyond it is not a measurement (saturated or corrupt).
    force_range_N: list[float] = field(default_factory=lambda: [130.0, 130.0, 400.0])
    torque_range_Nm: list[float] = field(default_factory=lambda: [10.0, 10.0, 10.0])
    # Header frame ids the bag's messages must carry ("" = not checked): the pose's parent (the
    # base frame), the pose's child (checked on TransformStamped / TF poses), the wrench's.
    pose_frame_id: str = "panda_link0"
    pose_child_frame_id: str = "panda_link8"
    wrench_frame_id: str = "ft_sensor"
    # Plausibility: the fastest the recorded frame can move (m/s, rad/s; a Panda's Cartesian
    # limits are 1.7 m/s and 2.5 rad/s), judged per sample over max(interval, the median
    # interval); a stamp gap longer than this many median intervals is refused.
    max_speed_m_s: float = 3.0
    max_angular_speed_rad_s: float = 6.0
    max_stamp_gap_periods: float = 25.0

    def validate(self, where="rig description"):
        """Raises ConfigError naming the first bad field (and `where`: the file)."""
        def fail(name, expected):
            raise ConfigError(f"{where}: field '{name}' = {getattr(self, name)!r}: expected {expected}")
        if self.pose_of not in POSE_FRAMES:
            fail("pose_of", f"one of {POSE_FRAMES}")
        for name in ("X_FS", "X_ST"):
            if getattr(self, name) is not None:
                getattr(self, name).check(where, name)
        if self.wrench_sign not in (-1, 1):
            fail("wrench_sign", "+1 or -1")
        if not self.tool_mass_kg >= 0:
            fail("tool_mass_kg", "a mass >= 0")
        if np.shape(self.p_SGcm_S) != (3,):
            fail("p_SGcm_S", "3 numbers")
        inertia = np.asarray(self.I_SGcm_S, dtype=float)
        if inertia.shape != (3, 3) or not np.allclose(inertia, inertia.T) or np.linalg.eigvalsh(inertia).min() < 0:
            fail("I_SGcm_S", "a symmetric positive semi-definite 3x3 matrix")
        for name in ("force_range_N", "torque_range_Nm"):
            values = getattr(self, name)
            if len(values) != 3 or not all(v > 0 for v in values):
                fail(name, "3 positive numbers")
        for name in ("max_speed_m_s", "max_angular_speed_rad_s"):
            if not getattr(self, name) > 0:
                fail(name, "a positive speed")
        if not self.max_stamp_gap_periods > 1:
            fail("max_stamp_gap_periods", "a number of intervals > 1")
        return self

    # The transforms the pipeline applies, from the recorded pose's frame P.
    def X_PT(self):
        """The tool frame T in the recorded pose's frame P."""
        return self.X_FT() if self.pose_of == "flange" else np.eye(4)

    def X_PS(self):
        """The sensor frame S in the recorded pose's frame P."""
        if self.pose_of == "flange":
            return self.sensor_in_flange()
        X_ST = self.tool_in_sensor()
        X_TS = np.eye(4)
        X_TS[:3, :3] = X_ST[:3, :3].T
        X_TS[:3, 3] = -X_ST[:3, :3].T @ X_ST[:3, 3]
        return X_TS

    def X_FT(self):
        return self.sensor_in_flange() @ self.tool_in_sensor()

    def sensor_in_flange(self):
        """X_FS (4, 4)."""
        return rig.X_FS if self.X_FS is None else self.X_FS.matrix()

    def tool_in_sensor(self):
        """X_ST (4, 4)."""
        return rig.X_ST if self.X_ST is None else self.X_ST.matrix()

    def wrench_range(self):
        """(6,) the sensor's range per wrench component [Fx Fy Fz Tx Ty Tz]."""
        return np.concatenate([self.force_range_N, self.torque_range_Nm]).astype(float)

    def to_dict(self):
        return asdict(self)


DEFAULT_RIG = RigDescription()
