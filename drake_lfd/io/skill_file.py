"""The skill file: .npz arrays + a JSON header ("drake-lfd-skill", version 5).

A skill is data: the primitive switcher (an explicit-duration GmmHsmm, arrays "hsmm_*", or an
ordinary GmmHmm, "hmm_transmat", over standardized force features) and its learned decision
thresholds, the
merged pose GMM over [t, pose(6)] with its time axis, and a JSON header holding the format,
the feature names, `preprocessing` (SkillPreprocessing) and `provenance` (SkillProvenance),
every field by name. `load_skill` checks the format version, every array's presence, shape
and finiteness, probabilities (sum to one, left-to-right zeros), covariances (symmetric,
positive definite), X_FT and X_ST (rigid transforms), and every header field (the checks of
learning/skill.py); `save_skill` runs the same checks before it writes. Any defect raises
one SkillFileError naming the file and the field. No pickle; writes are atomic.

Version 2 made the header typed (version 1 held free-form dicts); version 3 added the
explicit-duration switcher and the decision thresholds; version 4 whether the wrench is free of
the tool's inertial load (`tool_inertia_compensated`) and, optional, the retry's failure model
("lift_load_model": learning/lift_check.py); version 5 the contact stiffness the demos
showed (`preprocessing.contact_stiffness`, the derived press gain's). Older files are refused
with a request to retrain.
"""

import json
from pathlib import Path

import numpy as np

from drake_lfd.errors import SkillFileError
from drake_lfd.io.npz_archive import read_npz_with_header
from drake_lfd.io.atomic import atomic_path
from drake_lfd.learning.features import ForceFeatures
from drake_lfd.learning.gmm import Gmm
from drake_lfd.learning.header_fields import SkillHeaderError, read_header_fields
from drake_lfd.learning.hmm import GmmHmm
from drake_lfd.learning.hsmm import GmmHsmm
from drake_lfd.learning.lift_check import LiftLoadModel
from drake_lfd.learning.skill import Skill, SkillPreprocessing, SkillProvenance

FORMAT = "drake-lfd-skill"
FORMAT_VERSION = 5
_HEADER_FIELDS = ("format", "format_version", "feature_names", "preprocessing", "provenance")
_PROBABILITY_TOLERANCE = 1e-9
# Of X_FT's and X_ST's rotation: |R^T R - I| and |det R - 1| at most this.
_ROTATION_TOLERANCE = 1e-6


def _arrays_of(skill):
    arrays = {
        "hmm_startprob": skill.hmm.startprob, "switch_thresholds": skill.switch_thresholds,
        "hmm_weights": skill.hmm.weights, "hmm_means": skill.hmm.means,
        "hmm_covariances": skill.hmm.covariances,
        "feature_indices": skill.features.indices, "feature_mean": skill.features.mean,
        "feature_std": skill.features.std, "feature_shift": skill.features.shift,
        "gmm_weights": skill.pose_gmm.weights, "gmm_means": skill.pose_gmm.means,
        "gmm_covariances": skill.pose_gmm.covariances,
        "time": skill.time, "primitive_lengths": skill.primitive_lengths,
        "primitive_components": skill.primitive_components, "X_FT": skill.X_FT, "X_ST": skill.X_ST,
    }
    if isinstance(skill.hmm, GmmHsmm):
        arrays.update(hsmm_next_state=skill.hmm.next_state, hsmm_hazard=skill.hmm.hazard)
    else:
        arrays["hmm_transmat"] = skill.hmm.transmat
    if skill.bic_values is not None:
        arrays["bic_n_components"] = skill.bic_n_components
        arrays["bic_values"] = skill.bic_values
    if skill.lift_load_model is not None:
        arrays["lift_load_model"] = skill.lift_load_model.as_array()
    return {name: np.asarray(value) for name, value in arrays.items()}


def save_skill(skill, path):
    """Validates `skill` (arrays and header) and writes it to `path` (.npz) atomically;
    returns the Path. An invalid skill raises SkillFileError and writes nothing."""
    path = Path(path)
    where = f"{path}: not written"
    arrays = _arrays_of(skill)
    _validate(where, arrays)
    try:
        skill.check_header()
    except SkillHeaderError as error:
        raise SkillFileError(f"{where}: {error}") from None
    header = {"format": FORMAT, "format_version": FORMAT_VERSION,
              "feature_names": list(skill.features.names),
              "preprocessing": skill.preprocessing.to_header(), "provenance": skill.provenance.to_header()}
    arrays["header"] = np.array(json.dumps(header, allow_nan=False))
    with atomic_path(path) as tmp:
        np.savez(tmp, **arrays)
        try:
            load_skill(tmp)  # the tool never writes what it cannot read back
        except SkillFileError as error:
            raise SkillFileError(f"{where}: it would not load back: {str(error).replace(str(tmp), 'the file')}") from None
    return path


def load_skill(path):
    """Reads and validates a skill file; SkillFileError on any defect."""
    path = Path(path)
    arrays, header = read_npz_with_header(path, SkillFileError, "skill")
    _check_format(path, header)
    _validate(path, arrays)
    emissions = (arrays["hmm_weights"], arrays["hmm_means"], arrays["hmm_covariances"])
    if "hsmm_hazard" in arrays:
        hmm = GmmHsmm(arrays["hmm_startprob"], arrays["hsmm_next_state"], arrays["hsmm_hazard"], *emissions)
    else:
        hmm = GmmHmm(arrays["hmm_startprob"], arrays["hmm_transmat"], *emissions)
    features = ForceFeatures(arrays["feature_indices"], arrays["feature_mean"], arrays["feature_std"],
                             arrays["feature_shift"])
    try:
        read_header_fields(header, _HEADER_FIELDS)
        if header["feature_names"] != features.names:
            raise SkillHeaderError("feature_names", f"expected {features.names} (of feature_indices), "
                                                    f"got {header['feature_names']!r:.80}")
        preprocessing = _part(header, "preprocessing", SkillPreprocessing.from_header)
        provenance = _part(header, "provenance", SkillProvenance.from_header)
        skill = Skill(
            hmm=hmm, switch_thresholds=arrays["switch_thresholds"], features=features,
            pose_gmm=Gmm(arrays["gmm_weights"], arrays["gmm_means"], arrays["gmm_covariances"]),
            time=arrays["time"], primitive_lengths=arrays["primitive_lengths"],
            primitive_components=arrays["primitive_components"],
            preprocessing=preprocessing, X_FT=arrays["X_FT"], X_ST=arrays["X_ST"], provenance=provenance,
            bic_n_components=arrays.get("bic_n_components"), bic_values=arrays.get("bic_values"),
            lift_load_model=(LiftLoadModel.from_array(arrays["lift_load_model"])
                             if "lift_load_model" in arrays else None))
        skill.check_header()
    except SkillHeaderError as error:
        raise SkillFileError(f"{path}: {error}") from None
    return skill


def _part(header, name, from_header):
    try:
        return from_header(header[name])
    except SkillHeaderError as error:
        raise error.within(name) from None


def _check_format(path, header):
    """The header's format and version, first: a file of another version fails on that alone."""
    for name in ("format", "format_version"):
        if name not in header:
            raise SkillFileError(f"{path}: field '{name}': missing")
    if header["format"] != FORMAT:
        raise SkillFileError(f"{path}: field 'format': expected '{FORMAT}', got {header['format']!r:.60}")
    version = header["format_version"]
    if version != FORMAT_VERSION:
        raise SkillFileError(f"{path}: skill file format version {version!r:.20}, expected {FORMAT_VERSION}: "
                             f"retrain with `drake-lfd train`")


def _validate(where, arrays):
    """The arrays' presence, shapes, values and consistency; SkillFileError on the first
    defect, its message starting with `where` (the file)."""
    def fail(name, expected):
        raise SkillFileError(f"{where}: field '{name}': expected {expected}")

    def get(name, ndim, kind="f"):
        if name not in arrays:
            raise SkillFileError(f"{where}: field '{name}': missing")
        a = arrays[name]
        if a.ndim != ndim or a.dtype.kind not in (kind + ("i" if kind == "f" else "")):
            fail(name, f"a {ndim}-D {'float' if kind == 'f' else 'integer'} array, got {a.dtype} {a.shape}")
        if kind == "f" and not np.all(np.isfinite(a)):
            fail(name, "finite values")
        return a

    def shape(name, a, expected):
        if a.shape != expected:
            fail(name, f"shape {expected}, got {a.shape}")

    def probabilities(name, a):
        if np.any(a < 0) or not np.allclose(a.sum(axis=-1), 1.0, rtol=0, atol=_PROBABILITY_TOLERANCE):
            fail(name, "non-negative probabilities summing to one")

    def covariances(name, a):
        if not np.allclose(a, np.swapaxes(a, -1, -2), rtol=1e-9, atol=1e-12):
            fail(name, "symmetric covariance matrices")
        try:
            np.linalg.cholesky(a)
        except np.linalg.LinAlgError:
            fail(name, "positive definite covariance matrices")

    startprob = get("hmm_startprob", 1)
    n_states = len(startprob)
    if "hsmm_hazard" in arrays or "hsmm_next_state" in arrays:
        transmat = get("hsmm_next_state", 2)
        shape("hsmm_next_state", transmat, (n_states, n_states))
        hazard = get("hsmm_hazard", 2)
        if hazard.shape[0] != n_states or hazard.shape[1] < 1 or np.any((hazard < 0) | (hazard > 1)):
            fail("hsmm_hazard", f"({n_states}, D) probabilities in [0, 1], got {hazard.shape}")
        transition_name = "hsmm_next_state"
    else:
        transmat = get("hmm_transmat", 2)
        shape("hmm_transmat", transmat, (n_states, n_states))
        transition_name = "hmm_transmat"
    if "lift_load_model" in arrays:
        model = get("lift_load_model", 1)
        shape("lift_load_model", model, (5,))
        if not (model[1] > 0 and model[3] > 0 and 0 < model[4] < 1 and model[2] < model[0]):
            fail("lift_load_model", "[loaded mean, loaded std > 0, empty mean below the loaded, empty std > 0, "
                                    "empty prior in (0, 1)]")
    thresholds = get("switch_thresholds", 1)
    shape("switch_thresholds", thresholds, (n_states - 1,))
    if np.any((thresholds <= 0) | (thresholds >= 1)):
        fail("switch_thresholds", "probabilities strictly between 0 and 1")
    weights = get("hmm_weights", 2)
    n_mixtures = weights.shape[1]
    shape("hmm_weights", weights, (n_states, n_mixtures))
    indices = get("feature_indices", 1, "i")
    dim = len(indices)
    shape("hmm_means", get("hmm_means", 3), (n_states, n_mixtures, dim))
    shape("hmm_covariances", get("hmm_covariances", 4), (n_states, n_mixtures, dim, dim))
    probabilities("hmm_startprob", startprob)
    probabilities(transition_name, transmat)
    if np.any(np.tril(transmat, -1) != 0):
        fail(transition_name, "zeros below the diagonal (left-to-right topology)")
    probabilities("hmm_weights", weights)
    covariances("hmm_covariances", arrays["hmm_covariances"])

    if np.any((indices < 0) | (indices > 5)):
        fail("feature_indices", "wrench component indices in 0..5")
    shape("feature_mean", get("feature_mean", 1), (dim,))
    std = get("feature_std", 1)
    shape("feature_std", std, (dim,))
    if np.any(std <= 0):
        fail("feature_std", "positive standard deviations")
    shape("feature_shift", get("feature_shift", 2), (6, 6))

    gmm_weights = get("gmm_weights", 1)
    n_components = len(gmm_weights)
    gmm_means = get("gmm_means", 2)
    shape("gmm_means", gmm_means, (n_components, 7))
    shape("gmm_covariances", get("gmm_covariances", 3), (n_components, 7, 7))
    probabilities("gmm_weights", gmm_weights)
    covariances("gmm_covariances", arrays["gmm_covariances"])

    time = get("time", 1)
    if len(time) < 2 or np.any(np.diff(time) <= 0):
        fail("time", "a strictly increasing time vector of at least 2 samples")
    lengths = get("primitive_lengths", 1, "i")
    shape("primitive_lengths", lengths, (n_states,))
    if np.any(lengths < 1) or lengths.sum() > len(time):
        fail("primitive_lengths", f"positive lengths summing to at most {len(time)} samples")
    components = get("primitive_components", 1, "i")
    shape("primitive_components", components, (n_states,))
    if np.any(components < 1) or components.sum() != n_components:
        fail("primitive_components", f"positive counts summing to {n_components}")
    for name in ("X_FT", "X_ST"):
        X = get(name, 2)
        shape(name, X, (4, 4))
        R = X[:3, :3]
        if not np.array_equal(X[3], [0.0, 0.0, 0.0, 1.0]) or \
                np.max(np.abs(R.T @ R - np.eye(3))) > _ROTATION_TOLERANCE or \
                abs(np.linalg.det(R) - 1.0) > _ROTATION_TOLERANCE:
            fail(name, "a rigid transform: an orthonormal rotation (det +1) and last row 0 0 0 1")
    if ("bic_values" in arrays) != ("bic_n_components" in arrays):
        fail("bic_values", "present together with bic_n_components")
    if "bic_values" in arrays:
        ks = get("bic_n_components", 1, "i")
        shape("bic_values", get("bic_values", 2), (n_states, len(ks)))
