"""Zero-phase Butterworth low-pass of the wrench, at the wrench stream's own rate."""

import numpy as np
from scipy import signal

from drake_lfd.errors import ConfigError, DemoFormatError


def sample_rate_hz(stamps):
    """Nominal rate of a stream from the median stamp interval."""
    return 1.0 / float(np.median(np.diff(stamps)))


def butter_lowpass(x, sample_rate, cutoff_hz=50.0, order=4):
    """Low-pass `x` (T, d) along time with a Butterworth filter run forwards and backwards.

    sosfiltfilt gives zero phase lag and a magnitude response |H|^2 of the order-`order`
    design (so -6 dB, not -3 dB, at the cutoff).
    """
    nyquist = 0.5 * sample_rate
    if not 0.0 < cutoff_hz < nyquist:
        raise ConfigError(f"preprocess config: field 'filter_cutoff_hz' = {cutoff_hz}: expected a "
                          f"frequency below the wrench stream's Nyquist rate {nyquist:.1f} Hz")
    sos = signal.butter(order, cutoff_hz, btype="low", fs=sample_rate, output="sos")
    padlen = 3 * (2 * len(sos) + 1 - min((sos[:, 2] == 0).sum(), (sos[:, 5] == 0).sum()))  # sosfiltfilt's
    if len(x) <= padlen:
        raise DemoFormatError(f"wrench: {len(x)} samples, too few for the order-{order} zero-phase filter "
                              f"(it needs more than {padlen})")
    return signal.sosfiltfilt(sos, np.asarray(x, dtype=float), axis=0)
