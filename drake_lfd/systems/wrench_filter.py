"""The skill's causal Butterworth low-pass as Drake's C++ discrete LinearSystem (6 channels)."""

import numpy as np
from pydrake.systems.primitives import LinearSystem
from scipy import signal

from drake_lfd.errors import ConfigError


def make_wrench_filter(skill, rate_hz=None):
    """LinearSystem y = low-pass(u) of the skill's order and cutoff, sampled at rate_hz
    (default: the skill's wrench rate); the same filter as scipy's sosfilt, from rest (so the
    first ~30 ms ramp up from zero: the switcher's settle_s covers them).

    Input port (6): the sensor wrench. Output port (6): the filtered wrench.
    """
    pre = skill.preprocessing
    rate = float(pre.sample_rate_hz if rate_hz is None else rate_hz)
    cutoff, order = pre.cutoff_hz, pre.order
    if not 0.0 < cutoff < 0.5 * rate:
        raise ConfigError(f"skill preprocessing: field 'cutoff_hz' = {cutoff}: expected a frequency below "
                          f"the filter's Nyquist rate {0.5 * rate:.1f} Hz")
    A, B, C, D = signal.tf2ss(*signal.butter(order, cutoff, fs=rate, output="ba"))
    eye = np.eye(6)
    return LinearSystem(np.kron(eye, A), np.kron(eye, B), np.kron(eye, C), np.kron(eye, D),
                        time_period=1.0 / round(rate))
