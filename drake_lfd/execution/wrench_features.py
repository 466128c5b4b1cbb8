"""The switcher's online wrench pipeline, pure numpy/scipy (the core of PrimitiveSwitcher).

The same steps as preprocessing, one sample at a time: tare the tool's weight at the
measured sensor orientation, shift S -> T (with the lever arm), low-pass, normalize with the
skill's scales, select and standardize the features. Online there is one more step, the start
tare (`start_tare`): the sensor's own offset, measured at rest before the skill moves.

The low-pass differs from training on purpose: offline the wrench was filtered forwards and
backwards (sosfiltfilt, zero phase, |H|^2 of the design); online only the past exists, so the
same Butterworth (order, cutoff) runs once, causally (sosfilt with carried state): |H| of the
design and a group delay of a few samples (about order / (2 pi cutoff) at low frequency). Its
state starts at zero, which is the tared wrench at rest in free space.
"""

import numpy as np
from scipy import signal

from drake_lfd.robot import rig
from drake_lfd.errors import ConfigError
from drake_lfd.preprocess.frames import shift_wrench


class OnlineWrenchFeatures:
    """Sensor wrench F_S_S (6) and sensor orientation R_WS -> filtered tool wrench and features.

    skill: anything with X_ST, features (ForceFeatures) and preprocessing (a SkillPreprocessing:
    cutoff_hz, order, force_scale, torque_scale); sample_rate_hz: the rate `filter_step` is
    called at; tare_tool_weight: remove the tool's weight (rig.TOOL_MASS at rig.p_SGcm_S) as in
    preprocessing, with W's z up, and its inertial load when the skill's wrench was free of it
    (preprocessing.tool_inertia_compensated; `compensates_inertia`).
    """

    def __init__(self, skill, sample_rate_hz, tare_tool_weight=True, gravity=9.81):
        pre = skill.preprocessing
        cutoff, order = pre.cutoff_hz, pre.order
        nyquist = 0.5 * sample_rate_hz
        if not 0.0 < cutoff < nyquist:
            raise ConfigError(f"skill preprocessing: field 'cutoff_hz' = {cutoff}: expected a frequency "
                              f"below the online filter's Nyquist rate {nyquist:.1f} Hz")
        self.sos = signal.butter(order, cutoff, btype="low", fs=sample_rate_hz, output="sos")
        self.X_ST = np.asarray(skill.X_ST, dtype=float)
        # The shift S -> T as one 6x6 map of [f; tau] (shift_wrench is linear), and the tool's
        # weight moment arm: precomputed, so a sample costs a few small products.
        self._shift = shift_wrench(np.eye(6), self.X_ST).T
        self._p_SGcm_S = tuple(float(v) for v in rig.p_SGcm_S)
        self._gravity_W = np.array([0.0, 0.0, gravity])
        self.scales = pre.wrench_scale_vector
        self.features = skill.features
        self.tare_tool_weight = tare_tool_weight
        self.compensates_inertia = bool(tare_tool_weight and pre.tool_inertia_compensated)
        self.gravity = gravity

    @property
    def filter_state_size(self) -> int:
        return self.sos.shape[0] * 2 * 6

    def initial_filter_state(self):
        return np.zeros(self.filter_state_size)

    def tool_wrench(self, F_S_S, R_WS, A_WGcm_W=None):
        """Tared wrench about T's origin in T (6,), N and N*m; R_WS a 3x3 matrix; A_WGcm_W (6,)
        the tool's spatial acceleration at its centre of mass in W [alpha rad/s^2, a m/s^2]
        (read when `compensates_inertia`)."""
        return self.to_tool(self.load_free_wrench(F_S_S, R_WS, A_WGcm_W))

    def to_tool(self, F_S_S):
        """A wrench about S in S (6,) shifted to T's origin, in T (6,)."""
        return self._shift @ F_S_S

    def load_free_wrench(self, F_S_S, R_WS, A_WGcm_W=None):
        """The sensor wrench F_S_S (6,) less the tool's own load (weight, and inertial load when
        `compensates_inertia`), still about S in S (6,); the arguments as `tool_wrench`'s."""
        F_S_S = np.asarray(F_S_S, dtype=float)
        if self.tare_tool_weight:
            # tool_load_wrench_S for one sample: f_S = R_SW m (g_W - a_W), g_W = -gravity z_W,
            # tau_S = p_SGcm_S x f_S - I_SGcm_S R_SW alpha_W.
            R_WS = np.asarray(R_WS, dtype=float)
            # (Python floats for the moment's six products: numpy scalars cost more, same IEEE result.)
            if self.compensates_inertia:
                A = np.asarray(A_WGcm_W, dtype=float)
                fx, fy, fz = (R_WS.T @ (-rig.TOOL_MASS * (self._gravity_W + A[3:]))).tolist()
                spin = rig.I_SGcm_S @ (R_WS.T @ A[:3])
            else:
                fx, fy, fz = (-rig.TOOL_MASS * self.gravity * R_WS[2]).tolist()
                spin = 0.0
            px, py, pz = self._p_SGcm_S
            F_S_S = F_S_S - np.array([fx, fy, fz, py * fz - pz * fy, pz * fx - px * fz, px * fy - py * fx])
            F_S_S[3:] += spin
        return F_S_S

    def filter_step(self, wrench_T, state):
        """One causal low-pass step: (filtered (6,), new state) from state (filter_state_size,)."""
        z = np.array(state, dtype=float).reshape(self.sos.shape[0], 2, 6)
        x = np.asarray(wrench_T, dtype=float)
        for (b0, b1, b2, _, a1, a2), zi in zip(self.sos, z):  # scipy's sosfilt, one sample
            y = b0 * x + zi[0]
            zi[0] = b1 * x - a1 * y + zi[1]
            zi[1] = b2 * x - a2 * y
            x = y
        return x, z.reshape(-1)

    def __call__(self, filtered_T):
        """HMM features (D,) of a filtered tool wrench (6,) in N and N*m."""
        return self.features(np.asarray(filtered_T) / self.scales)


def start_tare(total_S, count, least_force, least_torque):
    """The sensor's offset the start tare removes, about S in S (6,): the mean of `count` load-free
    wrenches at rest summing to total_S (6,), each force component below `least_force` (N) and
    each torque component below `least_torque` (N*m) set to zero (no samples: zero).

    Why the dead band: at rest the load-free wrench is the sensor's offset plus its noise and
    the tool model's error. An offset below a few resolution counts is indistinguishable from
    those, and subtracting it would only move the noise; above them, it is a real offset (an
    untared sensor, a drifted zero, a wrong tool mass) and is removed whole.
    """
    if count <= 0:
        return np.zeros(6)
    mean = [v / count for v in np.asarray(total_S, dtype=float).tolist()]   # six floats: plain Python is the cheaper per tick
    least = (least_force,) * 3 + (least_torque,) * 3
    return np.array([m if abs(m) >= bound else 0.0 for m, bound in zip(mean, least)])
