"""The learned skill as a value, and `build_skill`: dataset -> Skill (io/skill_file reads and writes it).

A skill is data: the primitive switcher (GmmHsmm or GmmHmm over standardized force features) and its decision thresholds, the
merged pose GMM over [t, pose(6)] with its time axis, the preprocessing parameters copied
from the dataset (`SkillPreprocessing`), and where it came from (`SkillProvenance`).

The two header values are frozen dataclasses that check themselves when made: every field
present, of its one type, finite, of its shape and in its range (positive scales, a unit
contact quaternion, a known orientation representation, a cutoff below the Nyquist rate).
A defect raises `SkillHeaderError` naming the field; `Skill.check_header` adds the checks
that need the arrays too. `from_header` / `to_header` convert from and to the plain values
of the file's JSON header, field by field.
"""

import dataclasses
import datetime
import numbers
import platform
from dataclasses import dataclass
from functools import cached_property
from typing import Literal, Optional, get_args

import numpy as np

import drake_lfd
from drake_lfd.learning.contact_profile import demo_contact_stiffness, mean_contact_pose, normal_force_profile
from drake_lfd.learning.features import WRENCH_POINTS, ForceFeatures
from drake_lfd.learning.gmm import Gmm
from drake_lfd.learning.gmr import gmr
from drake_lfd.learning.header_fields import (HeaderValue, SkillHeaderError, as_boolean, as_choice, as_integer,
                                              as_iso_date, as_json_object, as_names, as_number, as_text, as_vector,
                                              read_header_fields)
from drake_lfd.learning.lift_check import LiftLoadModel, fit_lift_load_model
from drake_lfd.learning.switch_thresholds import learn_thresholds
from drake_lfd.learning.training import HMM_VARIANTS, TrainingConfig, train_pose, train_switcher, training_mask
from drake_lfd.preprocess.normalize import ScaleVectors

# The pose's orientation coordinates: preprocess.config.ORIENTATION_REPRESENTATIONS.
OrientationRepresentation = Literal["euler", "rotvec"]
# How far |q| of the contact quaternion may be from 1 (JSON keeps floats exactly).
UNIT_QUATERNION_TOLERANCE = 1e-6


@dataclass(frozen=True, eq=False)
class SkillPreprocessing(ScaleVectors, HeaderValue):
    """How the demos were conditioned, to condition the live signals the same way.

    position_scale (m), orientation_scale (rad): pose = normalized * [position]*3 +
    [orientation]*3; force_scale (N), torque_scale (N*m): wrench = normalized * [force]*3 +
    [torque]*3 (equal unless the dataset separated them); orientation_representation: the
    pose's orientation coordinates; cutoff_hz, order: the Butterworth low-pass of the wrench,
    run at sample_rate_hz (Hz) the wrench stream's rate; normal_force_index,
    pitch_torque_index: components of [Fx Fy Fz Tx Ty Tz] in T; reference_index: the demo
    whose time base the skill uses (into provenance.demo_names); contact_pose_B (7,):
    [p_BT (3) m, quat_BT (4) unit, wxyz] the demos' mean contact pose; demo_stack_pose (4,):
    [x, y, z (m), yaw (deg)] of the stack frame K in B while recording; normal_force_profile
    (S,): the demonstrated normal force, N, on the skill's time axis; tool_inertia_compensated:
    the tool's inertial load was removed from the wrench with its weight (the switcher then
    removes it online too, from the measured arm's motion); contact_stiffness: N/m, how hard
    the stack pushed back per metre the blade sank into it over the training demos' slides
    (learning.contact_profile; None: no demo showed it, the contact taken as rigid).
    """

    position_scale: float
    orientation_scale: float
    force_scale: float
    torque_scale: float
    orientation_representation: OrientationRepresentation
    cutoff_hz: float
    order: int
    sample_rate_hz: float
    normal_force_index: int
    pitch_torque_index: int
    reference_index: int
    contact_pose_B: np.ndarray
    demo_stack_pose: np.ndarray
    normal_force_profile: np.ndarray
    tool_inertia_compensated: bool
    contact_stiffness: Optional[float]

    @classmethod
    def from_header(cls, values):
        """From the header's JSON object; SkillHeaderError names the field."""
        return cls(**cls._header_fields(values))

    def _checked(self):
        v = {name: as_number(name, getattr(self, name), positive=True)
             for name in ("position_scale", "orientation_scale", "force_scale", "torque_scale",
                          "cutoff_hz", "sample_rate_hz")}
        v["orientation_representation"] = as_choice("orientation_representation", self.orientation_representation,
                                                  get_args(OrientationRepresentation))
        if not v["cutoff_hz"] < 0.5 * v["sample_rate_hz"]:
            raise SkillHeaderError("cutoff_hz", f"expected a frequency below the Nyquist rate "
                                                f"{0.5 * v['sample_rate_hz']:g} Hz of sample_rate_hz, "
                                                f"got {v['cutoff_hz']:g}")
        v["order"] = as_integer("order", self.order, low=1)
        for name in ("normal_force_index", "pitch_torque_index"):
            v[name] = as_integer(name, getattr(self, name), low=0, high=5)
        v["reference_index"] = as_integer("reference_index", self.reference_index, low=0)
        v["contact_pose_B"] = as_vector("contact_pose_B", self.contact_pose_B, length=7)
        norm = float(np.linalg.norm(v["contact_pose_B"][3:]))
        if abs(norm - 1.0) > UNIT_QUATERNION_TOLERANCE:
            raise SkillHeaderError("contact_pose_B", f"expected a unit quaternion in elements 3..6, "
                                                     f"got norm {norm:.9g}")
        v["demo_stack_pose"] = as_vector("demo_stack_pose", self.demo_stack_pose, length=4)
        v["normal_force_profile"] = as_vector("normal_force_profile", self.normal_force_profile)
        v["tool_inertia_compensated"] = as_boolean("tool_inertia_compensated", self.tool_inertia_compensated)
        v["contact_stiffness"] = (None if self.contact_stiffness is None else
                                  as_number("contact_stiffness", self.contact_stiffness, positive=True))
        return v


def _integer_in(name, value, choices):
    value = as_integer(name, value)
    if value not in choices:
        raise SkillHeaderError(name, f"expected one of {', '.join(map(str, choices))}, got {value}")
    return value


def _components(name, value):
    if isinstance(value, str) and value == "auto":
        return value
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < 1:
        raise SkillHeaderError(name, f"expected 'auto' or an integer >= 1, got {value!r:.60}")
    return int(value)


def _candidates(name, value):
    if not isinstance(value, (list, tuple)) or not value:
        raise SkillHeaderError(name, f"expected a non-empty list of component counts, got {value!r:.60}")
    return tuple(as_integer(name, v, low=1) for v in value)


# TrainingConfig in the header: one check per field (a test asserts every field has one).
_CONFIG_CHECKS = {
    "n_features": lambda n, v: _integer_in(n, v, (2, 3, 6)),
    "n_mixtures": lambda n, v: as_integer(n, v, low=1),
    "components": _components,
    "candidates": _candidates,
    "hmm_variant": lambda n, v: as_choice(n, v, HMM_VARIANTS),
    "drop_outliers": as_boolean,
    "wrench_point": lambda n, v: as_choice(n, v, WRENCH_POINTS),
    "gmm_reg_covar": lambda n, v: as_number(n, v, minimum=0.0),
    "gmm_tol": lambda n, v: as_number(n, v, positive=True),
    "gmm_max_iter": lambda n, v: as_integer(n, v, low=1),
    "gmm_n_init": lambda n, v: as_integer(n, v, low=1),
    "hmm_reg_covar": lambda n, v: as_number(n, v, minimum=0.0),
    "hmm_tol": lambda n, v: as_number(n, v, positive=True),
    "hmm_max_iter": lambda n, v: as_integer(n, v, low=1),
    "seed": lambda n, v: as_integer(n, v, low=0),
    "threshold_tolerance": lambda n, v: as_number(n, v, minimum=0.0),
}
# Fields a skill file may lack, read as the rule before them: written before the field existed.
_CONFIG_DEFAULTS = {"threshold_tolerance": 0.0}


def _training_config(name, value):
    """A checked TrainingConfig, from one or from its header object (every field by name)."""
    names = [f.name for f in dataclasses.fields(TrainingConfig)]
    try:
        values = vars(value) if isinstance(value, TrainingConfig) else read_header_fields(value, names, _CONFIG_DEFAULTS)
        return TrainingConfig(**{n: _CONFIG_CHECKS[n](n, values[n]) for n in names})
    except SkillHeaderError as error:
        raise error.within(name) from None


@dataclass(frozen=True, eq=False)
class SkillProvenance(HeaderValue):
    """Where a skill came from (recorded; only `config` is read back, by `drake-lfd evaluate`).

    train_demos: the demos it was trained on, a subset of demo_names (all of the dataset's
    demos, in order); config: the TrainingConfig; dataset_header: the dataset's own JSON
    header (its preprocess config and sources); hmm_log_likelihood_trace (n,): Baum-Welch's
    log-likelihood per iteration (empty when not fitted by EM); drake_lfd_version,
    numpy_version, python_version; date: ISO 8601 with time zone.
    """

    train_demos: tuple
    demo_names: tuple
    config: TrainingConfig
    dataset_header: dict
    hmm_log_likelihood_trace: np.ndarray
    drake_lfd_version: str
    numpy_version: str
    python_version: str
    date: str

    @classmethod
    def from_header(cls, values):
        """From the header's JSON object; SkillHeaderError names the field."""
        return cls(**cls._header_fields(values))

    @classmethod
    def of_training(cls, train_demos, demo_names, config, dataset_header, hmm_log_likelihood_trace):
        """This run's provenance: the versions installed and the date now (UTC)."""
        return cls(train_demos=tuple(train_demos), demo_names=tuple(demo_names), config=config,
                   dataset_header=dataset_header, hmm_log_likelihood_trace=hmm_log_likelihood_trace,
                   drake_lfd_version=drake_lfd.__version__, numpy_version=np.__version__,
                   python_version=platform.python_version(),
                   date=datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"))

    def _checked(self):
        v = {"demo_names": as_names("demo_names", self.demo_names),
             "train_demos": as_names("train_demos", self.train_demos)}
        if len(set(v["demo_names"])) != len(v["demo_names"]):
            raise SkillHeaderError("demo_names", "expected distinct names")
        unknown = [n for n in v["train_demos"] if n not in v["demo_names"]]
        if unknown:
            raise SkillHeaderError("train_demos", f"expected names from demo_names, got {unknown[0]!r}")
        v["config"] = _training_config("config", self.config)
        v["dataset_header"] = as_json_object("dataset_header", self.dataset_header)
        v["hmm_log_likelihood_trace"] = as_vector("hmm_log_likelihood_trace", self.hmm_log_likelihood_trace,
                                                min_length=0)
        for name in ("drake_lfd_version", "numpy_version", "python_version"):
            v[name] = as_text(name, getattr(self, name))
        v["date"] = as_iso_date("date", self.date)
        return v


@dataclass
class Skill:
    """hmm: the switcher (GmmHsmm or GmmHmm); switch_thresholds (K-1,): the belief of having
    reached primitive j+1 at which it starts (learning/switch_thresholds.py); features: its inputs; pose_gmm: merged GMM over [t, pose(6)];
    time (S,) the reference time axis; primitive_lengths (K,) samples of each primitive on it;
    primitive_components (K,) how many of pose_gmm's components came from each primitive;
    preprocessing: scales, orientation representation, filter settings, component indices,
    contact pose and force profile; X_FT, X_ST (4, 4): scoop tool frame in flange and sensor
    frames; provenance: demos, config, versions, date; bic_n_components (n,) and bic_values
    (K, n) when K was chosen by BIC; lift_load_model: the retry's failure model
    (learning/lift_check.py) when the dataset held recorded failed attempts, else None."""

    hmm: object
    switch_thresholds: np.ndarray
    features: ForceFeatures
    pose_gmm: Gmm
    time: np.ndarray
    primitive_lengths: np.ndarray
    primitive_components: np.ndarray
    preprocessing: SkillPreprocessing
    X_FT: np.ndarray
    X_ST: np.ndarray
    provenance: SkillProvenance
    bic_n_components: Optional[np.ndarray] = None
    bic_values: Optional[np.ndarray] = None
    lift_load_model: Optional[LiftLoadModel] = None

    @property
    def sample_period(self) -> float:
        return float(np.median(np.diff(self.time)))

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

    def check_header(self):
        """SkillHeaderError (field dotted from the header: 'preprocessing.cutoff_hz') unless
        preprocessing and provenance are valid header values that agree with the arrays."""
        for name, kind in (("preprocessing", SkillPreprocessing), ("provenance", SkillProvenance)):
            value = getattr(self, name)
            if not isinstance(value, kind):
                raise SkillHeaderError(name, f"expected a {kind.__name__}, got {type(value).__name__}")
            try:
                value.validate()
            except SkillHeaderError as error:
                raise error.within(name) from None
        samples = len(np.asarray(self.time))
        profile = self.preprocessing.normal_force_profile
        if profile.shape != (samples,):
            raise SkillHeaderError("preprocessing.normal_force_profile",
                                   f"expected one force per sample of 'time' ({samples}), got {len(profile)}")
        demos = len(self.provenance.demo_names)
        if self.preprocessing.reference_index >= demos:
            raise SkillHeaderError("preprocessing.reference_index",
                                   f"expected an index into provenance.demo_names ({demos} demos), "
                                   f"got {self.preprocessing.reference_index}")


# Where the stack stood while the demos were recorded ([x, y, z] of its frame K in B, and its
# yaw in degrees): the default scenario's, where the shipped demos were made.
DEFAULT_DEMO_STACK = (0.5, 0.0, 0.40, 0.0)


def build_skill(dataset, config, progress=None, demo_stack=DEFAULT_DEMO_STACK):
    """Trains on the dataset's training demos and returns a Skill (not yet saved).

    dataset: an AlignedDataset (or anything with its fields; `header` optional). A dataset
    value the skill cannot hold (a NaN scale, a cutoff above the Nyquist rate) raises
    SkillHeaderError, a ValueError naming the field."""
    mask = training_mask(dataset, config)
    hmm, features = train_switcher(dataset, mask, config)
    pose = train_pose(dataset, mask, config, progress=progress)
    curves = pose.bic_curves
    preprocessing = SkillPreprocessing(
        position_scale=_scalar(dataset.position_scale), orientation_scale=_scalar(dataset.orientation_scale),
        force_scale=_scalar(dataset.force_scale), torque_scale=_scalar(dataset.torque_scale),
        orientation_representation=str(dataset.orientation_representation),
        cutoff_hz=_scalar(dataset.cutoff_hz), order=_scalar(dataset.order),
        sample_rate_hz=_scalar(dataset.sample_rate_hz), normal_force_index=_scalar(dataset.normal_force_index),
        pitch_torque_index=_scalar(dataset.pitch_torque_index), reference_index=_scalar(dataset.reference_index),
        contact_pose_B=mean_contact_pose(dataset.contact_pose[mask]),
        demo_stack_pose=np.asarray(demo_stack, dtype=float),
        normal_force_profile=normal_force_profile(dataset.wrench[mask], float(dataset.force_scale),
                                                  int(dataset.normal_force_index)),
        tool_inertia_compensated=bool(dataset.tool_inertia_compensated),
        contact_stiffness=demo_contact_stiffness(
            dataset.pose[mask], dataset.wrench[mask], dataset.labels[mask], float(dataset.position_scale),
            float(dataset.force_scale), int(dataset.normal_force_index)))
    names = [str(n) for n in np.asarray(dataset.demo_names)]
    provenance = SkillProvenance.of_training(
        train_demos=[n for n, used in zip(names, mask) if used], demo_names=names, config=config,
        dataset_header=getattr(dataset, "header", {}),
        hmm_log_likelihood_trace=hmm.fit_report.log_likelihood_trace if hmm.fit_report else [])
    sequences = [features(w) for w in dataset.wrench[mask]]
    choice = learn_thresholds(hmm, sequences, np.asarray(dataset.labels)[mask], tolerance=config.threshold_tolerance)
    skill = Skill(
        hmm=hmm, switch_thresholds=choice.thresholds, features=features, pose_gmm=pose.merged, time=np.asarray(dataset.time, dtype=float),
        primitive_lengths=np.asarray(dataset.primitive_lengths, dtype=int),
        primitive_components=np.array([g.n_components for g in pose.primitive_gmms]),
        preprocessing=preprocessing, X_FT=np.asarray(dataset.X_FT, dtype=float),
        X_ST=np.asarray(dataset.X_ST, dtype=float), provenance=provenance,
        bic_n_components=None if curves[0] is None else curves[0].n_components,
        bic_values=None if curves[0] is None else np.stack([c.bic for c in curves]),
        lift_load_model=_lift_load_model(dataset, mask))
    skill.check_header()
    return skill


def _lift_load_model(dataset, mask):
    """The retry's failure model from the training demos' lift loads and every recorded failed
    attempt's (None without any: the supervisor keeps its hand threshold). ValueError when it
    cannot be fit."""
    empty = np.asarray(getattr(dataset, "empty_lift_loads", np.zeros(0)), dtype=float)
    if not len(empty):
        return None
    return fit_lift_load_model(np.asarray(dataset.lift_loads, dtype=float)[mask], empty)


def _scalar(value):
    """A dataset's 0-d value (a numpy scalar or 0-d array after loading) as a Python one."""
    return np.asarray(value).item()
