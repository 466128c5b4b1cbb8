"""The learned skill as a value, and `build_skill`: dataset -> Skill (io/skill_file reads and writes it).

A skill is data: the primitive switcher (GmmHmm over standardized force features), the
merged pose GMM over [t, pose(6)] with its time axis, the preprocessing parameters copied
from the dataset, and provenance.
"""

import datetime
import platform
from dataclasses import dataclass, field
from functools import cached_property
from typing import Optional

import numpy as np

import drake_lfd
from drake_lfd.learning.contact_profile import mean_contact_pose, normal_force_profile
from drake_lfd.learning.features import ForceFeatures
from drake_lfd.learning.gmm import Gmm
from drake_lfd.learning.gmr import gmr
from drake_lfd.learning.hmm import GmmHmm
from drake_lfd.learning.training import train_pose, train_switcher, training_mask

_PREPROCESSING_FIELDS = ("position_scale", "orientation_scale", "wrench_scale", "force_scale", "torque_scale",
                         "orientation_representation",
                         "cutoff_hz", "order", "sample_rate_hz", "normal_force_index", "pitch_torque_index",
                         "reference_index")


@dataclass
class Skill:
    """hmm: the switcher; features: its inputs; pose_gmm: merged GMM over [t, pose(6)];
    time (S,) the reference time axis; primitive_lengths (K,) samples of each primitive on it;
    primitive_components (K,) how many of pose_gmm's components came from each primitive;
    preprocessing: scales, orientation representation, filter settings, component indices;
    X_FT, X_ST (4, 4): scoop tool frame in flange and sensor frames; provenance: demos,
    configs, versions, date; bic_n_components (n,) and bic_values (K, n) when K was chosen by BIC."""

    hmm: GmmHmm
    features: ForceFeatures
    pose_gmm: Gmm
    time: np.ndarray
    primitive_lengths: np.ndarray
    primitive_components: np.ndarray
    preprocessing: dict
    X_FT: np.ndarray
    X_ST: np.ndarray
    provenance: dict = field(default_factory=dict)
    bic_n_components: Optional[np.ndarray] = None
    bic_values: Optional[np.ndarray] = None

    @property
    def sample_period(self) -> float:
        return float(self.time[1] - self.time[0])

    @cached_property
    def primitive_offsets(self):
        """Start time of each primitive on the merged time axis, (K,)."""
        starts = np.concatenate([[0], np.cumsum(self.primitive_lengths)[:-1]]).astype(int)
        return self.time[starts]

    @cached_property
    def primitive_durations(self):
        """Duration of each primitive on the reference, s, (K,)."""
        return np.asarray(self.primitive_lengths) * self.sample_period

    @cached_property
    def pose_regressor(self):
        """GMR of pose(6) on t for the merged model."""
        return gmr(self.pose_gmm, [0], list(range(1, self.pose_gmm.dim)))

    def merged_time(self, primitive, elapsed):
        """Time on the merged axis for `elapsed` seconds into `primitive` (0-based), held at
        the primitive's last sample once it has run its reference duration."""
        offset = self.primitive_offsets[primitive]
        last = offset + (self.primitive_lengths[primitive] - 1) * self.sample_period
        return float(min(max(offset + elapsed, offset), last))


# Where the stack stood while the demos were recorded ([x, y, z] of its frame K in B, and its
# yaw in degrees): the default scenario's, where the shipped demos were made.
DEFAULT_DEMO_STACK = (0.5, 0.0, 0.40, 0.0)


def build_skill(dataset, config, progress=None, demo_stack=DEFAULT_DEMO_STACK):
    """Trains on the dataset's training demos and returns a Skill (not yet saved)."""
    mask = training_mask(dataset, config)
    hmm, features = train_switcher(dataset, mask, config)
    pose = train_pose(dataset, mask, config, progress=progress)
    curves = pose.bic_curves
    preprocessing = {name: _plain(getattr(dataset, name)) for name in _PREPROCESSING_FIELDS
                     if hasattr(dataset, name)}
    preprocessing["contact_pose_B"] = mean_contact_pose(dataset.contact_pose[mask]).tolist()
    preprocessing["demo_stack_pose"] = [float(v) for v in demo_stack]
    preprocessing["normal_force_profile"] = normal_force_profile(
        dataset.wrench[mask], getattr(dataset, "force_scale", dataset.wrench_scale),
        int(dataset.normal_force_index)).tolist()
    names = [str(n) for n in np.asarray(dataset.demo_names)]
    provenance = {
        "train_demos": [n for n, used in zip(names, mask) if used],
        "demo_names": names, "config": config.as_dict(),
        "dataset_header": getattr(dataset, "header", {}),
        "hmm_log_likelihood_trace": hmm.fit_report.log_likelihood_trace if hmm.fit_report else [],
        "drake_lfd_version": drake_lfd.__version__, "numpy_version": np.__version__,
        "python_version": platform.python_version(),
        "date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
    }
    return Skill(
        hmm=hmm, features=features, pose_gmm=pose.merged, time=np.asarray(dataset.time, dtype=float),
        primitive_lengths=np.asarray(dataset.primitive_lengths, dtype=int),
        primitive_components=np.array([g.n_components for g in pose.primitive_gmms]),
        preprocessing=preprocessing, X_FT=np.asarray(dataset.X_FT, dtype=float),
        X_ST=np.asarray(dataset.X_ST, dtype=float), provenance=provenance,
        bic_n_components=None if curves[0] is None else curves[0].n_components,
        bic_values=None if curves[0] is None else np.stack([c.bic for c in curves]))


def _plain(value):
    value = np.asarray(value)
    return value.item() if value.ndim == 0 else value.tolist()
