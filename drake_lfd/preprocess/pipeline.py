"""The preprocessing pipeline: demonstrations -> `AlignedDataset` (thesis 4.2 and 4.3.1).

Order: time base; tool pose (X_FT) and T-frame wrench (tare, shift S -> T); low-pass at
the wrench's own rate (a 50 Hz cutoff is the Nyquist rate of a 100 Hz time base, so it
must run before resampling); resample the wrench onto the time base; outlier scores;
drop/split; events and labels per demo; relativize to contact; normalize; DTW onto the
reference and cubic interpolation onto its time vector.
"""

import dataclasses
from dataclasses import dataclass, field
from typing import List, Optional

import numpy as np
from scipy.spatial.transform import Rotation
from tqdm import tqdm

from drake_lfd.robot.rig_description import DEFAULT_RIG
from drake_lfd.errors import ConfigError, DemoFormatError
from drake_lfd.preprocess.aligned_dataset import FORMAT_VERSION, AlignedDataset
from drake_lfd.preprocess.config import PreprocessConfig
from drake_lfd.preprocess.dtw import choose_reference, dtw_path, warp, warping_function, window_for
from drake_lfd.preprocess.filtering import butter_lowpass, sample_rate_hz
from drake_lfd.preprocess.frames import rotation_from_wxyz, shift_wrench, tool_pose_from_flange, \
    tool_load_wrench_S
from drake_lfd.preprocess.lift_loads import empty_lift_loads, lift_load, lift_start
from drake_lfd.preprocess.normalize import fit_scales, normalize
from drake_lfd.preprocess.outliers import composite_scores, five_number_summary, flag_outliers
from drake_lfd.preprocess.relativize import relativize_pose
from drake_lfd.preprocess.segmentation import Events, component, detect_events, labels_from_events, \
    primitive_lengths
from drake_lfd.preprocess.split import split_demos
from drake_lfd.preprocess.sync import check_stamps, interpolate_pose, interval_stats, resample_linear, \
    resample_wrench, time_base, uniform_stamps
from drake_lfd.preprocess.tool_acceleration import tool_accelerations

OUTLIER_FEATURES = ("Fx", "Fy", "Fz", "Tx", "Ty", "Tz", "x", "y", "z", "noise")


@dataclass
class ConditionedDemo:
    """One demo after steps 1-3, on its time base t (T,): tool pose, filtered T-frame wrench,
    the wrench at its own rate before and after filtering (for plots), the local noise
    level |raw - filtered| of the force (T,), and which streams were resampled to a uniform rate
    because their stamps were irregular ({"pose"/"wrench": their IntervalStats as a dict})."""
    name: str
    t: np.ndarray
    p_BT: np.ndarray
    quat_BT: np.ndarray
    wrench: np.ndarray
    noise: np.ndarray
    wrench_t: np.ndarray
    wrench_raw: np.ndarray
    wrench_filtered: np.ndarray
    wrench_rate_hz: float
    sidecar: Optional[dict]
    resampled: dict = field(default_factory=dict)


@dataclass
class PipelineResult:
    """The dataset plus what the figures need: conditioned demos (kept ones), the features
    fed to DTW before alignment, the outlier summaries of every demo."""
    dataset: AlignedDataset
    demos: List[ConditionedDemo]
    events: List[Events]
    dtw_features: List[np.ndarray]
    summaries: np.ndarray
    all_names: List[str]
    config: PreprocessConfig


def _check_array(name, field, x, shape_tail, length):
    x = np.asarray(x, dtype=float)
    if x.ndim != 1 + len(shape_tail) or x.shape[1:] != shape_tail or len(x) != length:
        raise DemoFormatError(f"{name}: field '{field}': expected shape ({length}, "
                              f"{', '.join(map(str, shape_tail))}), got {x.shape}")
    if not np.all(np.isfinite(x)):
        raise DemoFormatError(f"{name}: field '{field}': expected finite values")
    return x


def condition(demo, config, rig=DEFAULT_RIG):
    """Steps 1-3 on one Demonstration: time base, tool frame, tare, filter, resample, with the
    transforms, sign and tool load of the recording's `rig` (a RigDescription)."""
    name = demo.name
    pose_t = check_stamps(name, "pose_t", demo.pose_t)
    wrench_t = check_stamps(name, "wrench_t", demo.wrench_t)
    p_BP = _check_array(name, "p_BF", demo.p_BF, (3,), len(pose_t))
    quat_BP = _check_array(name, "quat_BF", demo.quat_BF, (4,), len(pose_t))
    W_S = _check_array(name, "F_S", demo.F_S, (6,), len(wrench_t))
    if rig.wrench_sign != 1:
        W_S = rig.wrench_sign * W_S
    resampled = {}
    wrench_timing = interval_stats(wrench_t)
    if wrench_timing.jitter > config.max_stamp_jitter:  # the Butterworth below assumes one rate
        uniform = uniform_stamps(wrench_t)
        wrench_t, W_S = uniform, resample_linear(wrench_t, W_S, uniform)
        resampled["wrench"] = dataclasses.asdict(wrench_timing)
    rate_hz = config.time_base_rate_hz
    pose_timing = interval_stats(pose_t)
    if rate_hz == 0 and pose_timing.jitter > config.max_stamp_jitter:  # events and DTW assume one rate
        rate_hz = pose_timing.mean_rate_hz
        resampled["pose"] = dataclasses.asdict(pose_timing)
    t = time_base(pose_t, wrench_t, rate_hz)
    if len(t) < 4:
        raise DemoFormatError(f"{name}: fields 'pose_t'/'wrench_t': the streams overlap in fewer "
                              f"than 4 samples")
    X_PS = rig.X_PS()
    p_BT, quat_BT = tool_pose_from_flange(*interpolate_pose(pose_t, p_BP, quat_BP, t), rig.X_PT())
    if config.tare_tool_weight and not rig.wrench_load_compensated:
        _, quat_BP_w = interpolate_pose(pose_t, p_BP, quat_BP, np.clip(wrench_t, pose_t[0], pose_t[-1]))
        R_BS = rotation_from_wxyz(quat_BP_w) * Rotation.from_matrix(X_PS[:3, :3])
        p_SGcm_S = np.asarray(rig.p_SGcm_S, dtype=float)
        a_BGcm = alpha_BS = None
        if config.compensate_tool_inertia:
            p_PGcm_P = X_PS[:3, :3] @ p_SGcm_S + X_PS[:3, 3]
            a_BGcm, alpha_BS = tool_accelerations(pose_t, p_BP, quat_BP, p_PGcm_P, wrench_t,
                                                  config.tool_acceleration_cutoff_hz)
        W_S = W_S - tool_load_wrench_S(R_BS, rig.tool_mass_kg, p_SGcm_S, config.gravity, a_BGcm, alpha_BS,
                                       np.asarray(rig.I_SGcm_S, dtype=float))
    raw = shift_wrench(W_S, rig.tool_in_sensor())
    rate = sample_rate_hz(wrench_t)
    try:
        filtered = butter_lowpass(raw, rate, config.filter_cutoff_hz, config.filter_order)
    except (ConfigError, DemoFormatError) as error:
        raise type(error)(f"{demo.source.get('path', name)}: {error}") from None
    wrench = resample_wrench(wrench_t, filtered, t, config.wrench_resampling)
    noise = resample_wrench(wrench_t, np.linalg.norm(raw[:, :3] - filtered[:, :3], axis=1)[:, None], t,
                            config.wrench_resampling)[:, 0]
    return ConditionedDemo(name, t, p_BT, quat_BT, wrench, noise, wrench_t, raw, filtered, rate,
                           demo.sidecar, resampled)


def outlier_features(demo):
    """(T, 10) OUTLIER_FEATURES of one conditioned demo."""
    return np.column_stack([demo.wrench, demo.p_BT, demo.noise])


def outlier_summaries(demos):
    """(N, 10, 5) five-number summaries of OUTLIER_FEATURES per demo."""
    return np.stack([five_number_summary(outlier_features(d)) for d in demos])


def dtw_features(pose, wrench, config):
    """(T, 9) normalized [normal force, drag force, pitch torque, pose] that DTW aligns on."""
    return np.column_stack([component(wrench, config.normal_force_index, config.normal_force_sign),
                            component(wrench, config.drag_force_index, config.drag_force_sign),
                            component(wrench, config.pitch_torque_index, config.pitch_torque_sign),
                            pose])


def _true_event_times(sidecar):
    phases = (sidecar or {}).get("phases") or {}
    return [float(phases.get(key, np.nan)) for key in ("approach_end", "sliding_end")]


def true_labels(t, sidecar):
    """(len(t),) the teacher's phases 1, 2, 3 at the stamps t (from the sidecar's approach_end
    and sliding_end), or zeros when the sidecar does not have them."""
    ends = _true_event_times(sidecar)
    if not np.all(np.isfinite(ends)):
        return np.zeros(len(t), dtype=np.int64)
    return labels_from_events(len(t), *(int(np.searchsorted(t, end)) for end in ends))


def segment_durations(t, events):
    """[approach, slide, lift] durations (s) of one demo from its stamps t and its events."""
    return [t[events.impact] - t[0], t[events.lift] - t[events.impact], t[-1] - t[events.lift]]


def _reference_index(names, split, features, config):
    if config.reference:
        if config.reference not in names:
            raise ConfigError(f"preprocess config: field 'reference' = {config.reference!r}: expected "
                              f"one of the kept demos {names}")
        return names.index(config.reference)
    candidates = np.flatnonzero(split == "train")
    index, _ = choose_reference([features[i] for i in candidates], window_fraction=config.dtw_window_fraction)
    return int(candidates[index])


def run_pipeline(demos, config=None, progress=False, failures=(), rig=DEFAULT_RIG):
    """All steps; returns a PipelineResult (the dataset plus intermediates for plots).
    failures: Demonstrations of failed attempts (empty lifts), conditioned the same way for the
    lift loads of the retry's failure model (preprocess/lift_loads.py). rig: the recordings'
    RigDescription (robot/rig_description.py; ours by default)."""
    config = (config or PreprocessConfig()).validate()
    if len(demos) < 2:
        raise ConfigError(f"preprocess: expected at least 2 demonstrations, got {len(demos)}")
    names = [d.name for d in demos]
    if len(set(names)) != len(names):
        raise ConfigError(f"preprocess: demo names must be unique, got {names}")
    unknown = sorted(set(config.drop) - set(names))
    if unknown:
        raise ConfigError(f"preprocess config: field 'drop': unknown demo names {unknown}")
    rig = rig.validate()
    conditioned = [condition(d, config, rig) for d in tqdm(demos, desc="conditioning", disable=not progress)]
    empty_loads, dropped_failures = empty_lift_loads([condition(d, config, rig) for d in failures], config)
    summaries = outlier_summaries(conditioned)
    scores = composite_scores(summaries)
    flagged = flag_outliers(scores, config.outlier_fence)
    keep = np.array([n not in config.drop and not (config.drop_outliers and f) for n, f in zip(names, flagged)])
    kept = [d for d, k in zip(conditioned, keep) if k]
    kept_names = [d.name for d in kept]
    objects = [str((d.sidecar or {}).get("object", "")) for d in kept]
    split = split_demos(kept_names, flagged[keep], config.test_fraction, config.seed, config.train, config.test,
                        config.split, objects, config.test_object)

    events, poses, contact_poses = [], [], []
    for d in kept:
        e = detect_events(d.wrench, 1.0 / float(np.median(np.diff(d.t))), config, d.name)
        pose, contact_pose = relativize_pose(d.p_BT, d.quat_BT, e.contact, config.orientation_representation)
        events.append(e)
        poses.append(pose)
        contact_poses.append(contact_pose)
    wrenches = [d.wrench for d in kept]
    scales = fit_scales(poses, wrenches, config.separate_force_torque_scales, config.power_of_two_scales)
    poses = [normalize(p, scales.pose_vector()) for p in poses]
    wrenches = [normalize(w, scales.wrench_vector()) for w in wrenches]
    features = [dtw_features(p, w, config) for p, w in zip(poses, wrenches)]

    ref = _reference_index(kept_names, split, features, config)
    n_ref = len(kept[ref].t)
    aligned_pose, aligned_wrench, aligned_labels, aligned_truth = [], [], [], []
    for i, d in enumerate(tqdm(kept, desc="aligning", disable=not progress)):
        _, path = dtw_path(features[ref], features[i],
                           window_for(len(features[ref]), len(features[i]), config.dtw_window_fraction))
        j_of_i = warping_function(path, n_ref)
        labels = labels_from_events(len(d.t), events[i].impact, events[i].lift)
        aligned_pose.append(warp(poses[i], j_of_i))
        aligned_wrench.append(warp(wrenches[i], j_of_i))
        aligned_labels.append(labels[np.floor(j_of_i + 0.5).astype(int)])
        aligned_truth.append(true_labels(d.t, d.sidecar)[np.floor(j_of_i + 0.5).astype(int)])

    dataset = AlignedDataset(
        time=kept[ref].t - kept[ref].t[0],
        pose=np.stack(aligned_pose), wrench=np.stack(aligned_wrench), labels=np.stack(aligned_labels),
        split=split, outlier_score=scores[keep], outlier=flagged[keep],
        position_scale=scales.position, orientation_scale=scales.orientation,
        wrench_scale=max(scales.force, scales.torque), force_scale=scales.force, torque_scale=scales.torque,
        contact_pose=np.stack(contact_poses), reference_index=ref,
        primitive_lengths=primitive_lengths(aligned_labels[ref]),
        orientation_representation=config.orientation_representation,
        demo_names=np.array(kept_names), objects=np.array(objects),
        event_times=np.array([[d.t[e.impact], d.t[e.lift]] for d, e in zip(kept, events)]),
        true_event_times=np.array([_true_event_times(d.sidecar) for d in kept]),
        segment_durations=np.array([segment_durations(d.t, e) for d, e in zip(kept, events)]),
        true_labels=np.stack(aligned_truth),
        lift_loads=np.array([lift_load(d, lift_start(d, d.t[e.lift]), config) for d, e in zip(kept, events)]),
        empty_lift_loads=empty_loads,
        cutoff_hz=config.filter_cutoff_hz, order=config.filter_order,
        sample_rate_hz=float(np.median([d.wrench_rate_hz for d in kept])),
        normal_force_index=config.normal_force_index, pitch_torque_index=config.pitch_torque_index,
        tool_inertia_compensated=bool(rig.wrench_load_compensated or
                                      (config.tare_tool_weight and config.compensate_tool_inertia)),
        X_FT=np.array(rig.X_FT()), X_ST=np.array(rig.tool_in_sensor()),
        header={"format_version": FORMAT_VERSION, "config": config.to_dict(), "rig": rig.to_dict(),
                "demo_names": kept_names,
                "dropped": [n for n, k in zip(names, keep) if not k],
                **({"failed_attempts_not_empty": dropped_failures} if dropped_failures else {}),
                "resampled_to_uniform_rate": {d.name: d.resampled for d in kept if d.resampled},
                "provenance": {"sources": [dict(d.source) for d, k in zip(demos, keep) if k],
                               "outlier_features": list(OUTLIER_FEATURES)}})
    return PipelineResult(dataset, kept, events, features, summaries, names, config)


def preprocess_demonstrations(demos, config=None, progress=False, failures=(), rig=DEFAULT_RIG):
    """Demonstrations (and failed attempts' recordings) -> AlignedDataset with the given (or
    default) PreprocessConfig, for recordings of `rig`."""
    return run_pipeline(demos, config, progress, failures, rig).dataset
