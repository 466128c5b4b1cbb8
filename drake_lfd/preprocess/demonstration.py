"""`Demonstration`: one recorded demo as time-major numpy arrays, in the package's conventions.

Conventions (DESIGN.md): seconds as float (header stamps), quaternions (w, x, y, z),
wrench rows [Fx, Fy, Fz, Tx, Ty, Tz] in N and N*m. Streams keep their own rates; putting
them on one time base is preprocessing step 1, not the reader's job.
"""

from dataclasses import dataclass, field
from typing import Optional

import numpy as np


@dataclass(frozen=True)
class Demonstration:
    """One demonstration.

    pose_t (Np,): stamps of the flange pose, seconds.
    p_BF (Np, 3): flange (panda_link8) position in the robot base frame B, m.
    quat_BF (Np, 4): flange orientation in B, unit quaternion (w, x, y, z).
    wrench_t (Nw,): stamps of the wrench, seconds.
    F_S (Nw, 6): wrench measured by the F/T sensor, in the sensor frame S,
        [Fx, Fy, Fz, Tx, Ty, Tz] (the sign a real sensor reports).
    joints_t (Nj,) and q (Nj, 7): joint positions, when the recording has them.
    source: where it came from (path, storage, topics, message types, frame ids).
    sidecar: the JSON sidecar written beside a bag by our recorder, when present
        (object, seed, scenario, success, attempts, true phase boundaries).
    """

    pose_t: np.ndarray
    p_BF: np.ndarray
    quat_BF: np.ndarray
    wrench_t: np.ndarray
    F_S: np.ndarray
    joints_t: Optional[np.ndarray] = None
    q: Optional[np.ndarray] = None
    source: dict = field(default_factory=dict)
    sidecar: Optional[dict] = None

    @property
    def name(self) -> str:
        return str(self.source.get("name", self.source.get("path", "demo")))

    @property
    def duration(self) -> float:
        """Time spanned by the streams present (a pose-only recording has no wrench)."""
        stamps = [t for t in (self.pose_t, self.wrench_t) if len(t)]
        if not stamps:
            return 0.0
        return float(max(t[-1] for t in stamps) - min(t[0] for t in stamps))
