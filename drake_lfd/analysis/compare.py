"""A run against each demonstration: DTW distance and pose RMSE after alignment.

All recordings are made relative to their own contact (analysis.recording), then scaled
with ONE set of max-abs scales fitted over the run and every demo together, so the DTW
distances to different demos are comparable. The DTW features are the pipeline's
(normal force, drag force, pitch torque, pose). The distance is the square root of the
DTW cost (the sum of squared feature differences along the best path), as dtaidistance
reports it. Each demo is warped onto the run's samples (`warping_function` + `warp`),
and the errors are taken per run sample: position |p_run - p_demo| in mm, orientation
the angle of R_demo^T R_run in degrees.
"""

from dataclasses import dataclass
from typing import List, Optional

import numpy as np

from drake_lfd.preprocess.dtw import dtw_path, warp, warping_function, window_for
from drake_lfd.preprocess.normalize import fit_scales, normalize
from drake_lfd.preprocess.orientation import rotations_from
from drake_lfd.preprocess.pipeline import dtw_features


@dataclass(frozen=True)
class DemoComparison:
    """One row of the comparison table."""
    demo: str
    object: Optional[str]
    dtw_distance: float
    position_rmse_mm: float
    orientation_rmse_deg: float
    duration_s: float


@dataclass(frozen=True)
class ComparisonSummary:
    """The closest demo (least DTW distance) and, when the run names its object, the means
    over the demos of that object (None when it names none or no demo matches)."""
    closest: str
    closest_distance: float
    run_object: Optional[str]
    same_object_count: int
    same_object_dtw_distance: Optional[float]
    same_object_position_rmse_mm: Optional[float]
    same_object_orientation_rmse_deg: Optional[float]


def common_scales(recordings, config):
    """One Scales over every recording's relative pose and wrench."""
    return fit_scales([r.pose for r in recordings], [r.wrench for r in recordings],
                      config.separate_force_torque_scales, config.power_of_two_scales)


def features(recording, scales, config):
    """(T, 9) DTW features of a ContactRelative, normalized with `scales`."""
    return dtw_features(normalize(recording.pose, scales.pose_vector()),
                        normalize(recording.wrench, scales.wrench_vector()), config)


def pose_errors(run_pose, demo_pose, representation):
    """Per-sample position error (m) and orientation error angle (rad) of aligned poses (T, 6)."""
    position = np.linalg.norm(run_pose[:, :3] - demo_pose[:, :3], axis=1)
    R_run = rotations_from(run_pose[:, 3:], representation)
    R_demo = rotations_from(demo_pose[:, 3:], representation)
    return position, (R_demo.inv() * R_run).magnitude()


def _rms(x):
    return float(np.sqrt(np.mean(np.square(x))))


def compare_run(run, demos, config) -> List[DemoComparison]:
    """One DemoComparison per demo (ContactRelative each), in the demos' order."""
    scales = common_scales([run, *demos], config)
    run_features = features(run, scales, config)
    rows = []
    for demo in demos:
        demo_features = features(demo, scales, config)
        cost, path = dtw_path(run_features, demo_features,
                              window_for(len(run_features), len(demo_features), config.dtw_window_fraction))
        aligned = warp(demo.pose, warping_function(path, len(run.t)))
        position, angle = pose_errors(run.pose, aligned, config.orientation_representation)
        rows.append(DemoComparison(demo.name, demo.object, float(np.sqrt(cost)), 1e3 * _rms(position),
                                   float(np.degrees(_rms(angle))), demo.duration))
    return rows


def summarize(rows, run_object=None) -> ComparisonSummary:
    closest = min(rows, key=lambda r: r.dtw_distance)
    same = [r for r in rows if run_object is not None and r.object == run_object]

    def mean(field):
        return float(np.mean([getattr(r, field) for r in same])) if same else None

    return ComparisonSummary(closest.demo, closest.dtw_distance, run_object, len(same),
                             mean("dtw_distance"), mean("position_rmse_mm"), mean("orientation_rmse_deg"))
