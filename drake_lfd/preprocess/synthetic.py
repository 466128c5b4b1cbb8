"""Synthetic scooping demonstrations with known phases, for tests and benchmarks.

The tool tip approaches the stack top, touches it (a normal-force step with an impact
transient), slides along it (drag and a pitch torque from the contact patch behind the
tip), then lifts (the stack's reaction gives way to the object's weight on the blade: the
normal force and pitch torque cross zero). The contact wrench is built in the tool frame
T, moved to the sensor frame S, and the tool's own weight and white noise are added, as a
sensor reports them. The sidecar holds the true phase boundaries.
"""

import numpy as np
from scipy.spatial.transform import Rotation

from drake_lfd.robot import rig
from drake_lfd.preprocess.demonstration import Demonstration
from drake_lfd.preprocess.frames import inverse_transform, shift_wrench, tool_load_wrench_S, \
    wxyz_from_rotation


def _min_jerk(u):
    u = np.clip(u, 0.0, 1.0)
    return u ** 3 * (10 - 15 * u + 6 * u ** 2)


def synthetic_demonstration(name="synthetic", seed=0, durations=(1.8, 2.4, 1.8), normal_force=8.0,
                            object_weight=2.0, noise_std=0.3, pose_rate=100.0, wrench_rate=1000.0,
                            start_time=100.0):
    """One Demonstration. durations = (approach, sliding, lifting) in s; forces in N."""
    rng = np.random.default_rng(seed)
    t_approach, t_slide, t_lift = durations
    t1, t2, t_end = t_approach, t_approach + t_slide, t_approach + t_slide + t_lift
    pitch0 = np.deg2rad(12.0 + rng.normal(0, 1.5))
    p_contact = np.array([0.5, 0.0, 0.40]) + rng.normal(0, 0.01, 3)

    def tool_pose(t):
        a, s, lift = _min_jerk(t / t1), _min_jerk((t - t1) / t_slide), _min_jerk((t - t2) / t_lift)
        p = (p_contact + np.outer(1 - a, [-0.15, 0.0, 0.10]) + np.outer(s, [0.12, 0.0, 0.0])
             + np.outer(lift, [0.02, 0.0, 0.10]))
        pitch = pitch0 * (1 - 0.5 * s) - np.deg2rad(8.0) * lift
        return p, Rotation.from_euler("y", pitch[:, None])

    def contact_wrench_T(t):
        ramp = np.clip((t - t1) / 0.01, 0.0, 1.0)
        fz = normal_force * ramp * (1.0 + 1.0 * np.exp(-np.maximum(t - t1, 0.0) / 0.06))
        slide = np.column_stack([-0.3 * fz, 0 * fz, fz, 0 * fz, 0.04 * fz, 0 * fz])
        lift = np.tile([0.0, 0.0, -object_weight, 0.0, -0.05 * object_weight, 0.0], (len(t), 1))
        blend = np.clip((t - t2 + 0.03) / 0.06, 0.0, 1.0)[:, None]
        return (1 - blend) * slide + blend * lift

    pose_t = np.arange(0.0, t_end, 1.0 / pose_rate)
    wrench_t = np.arange(-0.05, t_end + 0.05, 1.0 / wrench_rate)
    p_BT, R_BT = tool_pose(pose_t)
    X_TF = inverse_transform(rig.X_FT)
    R_BF = R_BT * Rotation.from_matrix(X_TF[:3, :3])
    p_BF = p_BT + R_BT.apply(X_TF[:3, 3])
    _, R_BT_w = tool_pose(wrench_t)
    R_BS = R_BT_w * Rotation.from_matrix(rig.X_ST[:3, :3].T)
    F_S = (shift_wrench(contact_wrench_T(wrench_t), inverse_transform(rig.X_ST))
           + tool_load_wrench_S(R_BS, rig.TOOL_MASS, rig.p_SGcm_S)
           + rng.normal(0.0, noise_std, (len(wrench_t), 6)) * np.repeat([1.0, 0.02], 3))
    return Demonstration(pose_t=pose_t + start_time, p_BF=p_BF, quat_BF=wxyz_from_rotation(R_BF),
                         wrench_t=wrench_t + start_time, F_S=F_S, source={"name": name, "synthetic": True},
                         sidecar={"phases": {"approach_end": start_time + t1, "sliding_end": start_time + t2}})


def synthetic_demonstrations(n=15, seed=0, noisy=(), noisy_std=6.0):
    """n demos with varied phase durations and forces; indices in `noisy` get heavy noise."""
    rng = np.random.default_rng(seed)
    return [synthetic_demonstration(
        name=f"demo{i + 1:02d}", seed=seed * 1000 + i,
        durations=(rng.uniform(1.5, 2.2), rng.uniform(2.0, 2.8), rng.uniform(1.5, 2.0)),
        normal_force=rng.uniform(6.0, 10.0), object_weight=rng.uniform(0.5, 4.0),
        noise_std=noisy_std if i in noisy else 0.3) for i in range(n)]
