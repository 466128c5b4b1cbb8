"""The tool's accelerations from the recorded flange poses (offline), for the inertial part of
the tool's load on the sensor (`frames.tool_load_wrench_S`).

The tool moves rigidly with the flange: its centre of mass Gcm is at p_BGcm = p_BF + R_BF
p_FGcm and it turns as the flange does. The centre's path and the flange's quaternion (made
continuous) are low-passed forwards and backwards (zero phase, Butterworth at `cutoff_hz`: a
hand-guided or commanded motion has its acceleration well below 10 Hz, and a pose stream's
jitter, amplified twice by differentiating, sits above it) and differentiated twice
(second-order central differences on the stamps): a = p'', and the angular acceleration
alpha = 2 vec(q'' conj(q)) (for a unit quaternion q' conj(q') is real). Both are interpolated
at the asked times.
"""

import numpy as np
from scipy import signal

from drake_lfd.errors import ConfigError
from drake_lfd.preprocess.filtering import sample_rate_hz
from drake_lfd.preprocess.frames import continuous_quaternions, rotation_from_wxyz


def _second_derivative(x, t, sos):
    smooth = signal.sosfiltfilt(sos, x, axis=0)
    return smooth, np.gradient(np.gradient(smooth, t, axis=0), t, axis=0)


def _interpolate(t, x, at):
    return np.column_stack([np.interp(at, t, x[:, i]) for i in range(x.shape[1])])


def tool_accelerations(pose_t, p_BF, quat_BF, p_FGcm_F, at_t, cutoff_hz, order=2):
    """(a_BGcm_B, alpha_BF_B), each (len(at_t), 3): the acceleration of the tool's centre of
    mass (at p_FGcm_F in the flange frame F), m/s^2, and the tool's angular acceleration,
    rad/s^2, both in B, from the flange poses (pose_t (N,) s, p_BF (N, 3) m, quat_BF (N, 4)
    wxyz) at the times at_t (clamped to the pose stream's span)."""
    rate = sample_rate_hz(pose_t)
    if not 0.0 < cutoff_hz < 0.5 * rate:
        raise ConfigError(f"preprocess config: field 'tool_acceleration_cutoff_hz' = {cutoff_hz}: expected a "
                          f"frequency below the pose stream's Nyquist rate {0.5 * rate:.1f} Hz")
    sos = signal.butter(order, cutoff_hz, btype="low", fs=rate, output="sos")
    p_BGcm = np.asarray(p_BF, dtype=float) + rotation_from_wxyz(quat_BF).apply(np.asarray(p_FGcm_F, dtype=float))
    _, a_BGcm = _second_derivative(p_BGcm, pose_t, sos)
    q, q_dd = _second_derivative(continuous_quaternions(np.asarray(quat_BF, dtype=float)), pose_t, sos)
    # vec(q'' conj(q)) for wxyz quaternions: w1 v2 ... with q2 = conj(q) = (w, -v).
    w1, v1, w2, v2 = q_dd[:, 0], q_dd[:, 1:], q[:, 0], -q[:, 1:]
    alpha = 2.0 * (w1[:, None] * v2 + w2[:, None] * v1 + np.cross(v1, v2)) / np.sum(q * q, axis=1)[:, None]
    at = np.clip(np.asarray(at_t, dtype=float), pose_t[0], pose_t[-1])
    return _interpolate(pose_t, a_BGcm, at), _interpolate(pose_t, alpha, at)
