"""Force events on one demo's signal, with thresholds relative to that demo's own scale.

Signals are taken by meaning (normal force, pitch torque) after the configured sign. The
sign of an event may be fixed (+1 / -1) or left free (0: the first large excursion of
either sign decides it).
"""

import numpy as np
from scipy.signal import find_peaks


def baseline(s, n_baseline):
    """Free-air level: median of the first `n_baseline` samples."""
    return float(np.median(s[:max(1, n_baseline)]))


def excursion_sign(s, threshold, sign, n_baseline):
    """(index, sign) of the first sample whose deviation from baseline exceeds `threshold`
    times the demo's largest deviation, or (None, sign) if there is none."""
    deviation = np.asarray(s, dtype=float) - baseline(s, n_baseline)
    scale = float(np.max(np.abs(deviation)))
    if scale == 0.0:
        return None, sign
    signed = np.abs(deviation) if sign == 0 else sign * deviation
    above = np.flatnonzero(signed > threshold * scale)
    if len(above) == 0:
        return None, sign
    k = int(above[0])
    return k, (int(np.sign(deviation[k])) if sign == 0 else sign)


def first_peak(s, threshold=0.3, sign=0, n_baseline=30):
    """Index of the first peak of the first large excursion (MATLAB findpeaks' first peak
    above threshold), or None."""
    k, sign = excursion_sign(s, threshold, sign, n_baseline)
    if k is None:
        return None
    deviation = sign * (np.asarray(s, dtype=float) - baseline(s, n_baseline))
    peaks, _ = find_peaks(deviation, height=threshold * float(np.max(np.abs(deviation))))
    later = peaks[peaks >= k]
    return int(later[0]) if len(later) else int(k + np.argmax(deviation[k:]))


def onset(s, threshold=0.3, onset_fraction=0.1, sign=0, n_baseline=30):
    """Start of the first large excursion: the crossing of `threshold` walked back to where
    the deviation first rose above `onset_fraction` of the scale. None if no excursion."""
    k, sign = excursion_sign(s, threshold, sign, n_baseline)
    if k is None:
        return None
    deviation = sign * (np.asarray(s, dtype=float) - baseline(s, n_baseline))
    level = onset_fraction * float(np.max(np.abs(deviation)))
    below = np.flatnonzero(deviation[:k] <= level)
    return int(below[-1] + 1) if len(below) else 0


def sign_reversal(s, start, hysteresis=0.05, hold_samples=20):
    """First zero crossing after `start` away from the sign `s` has at `start`, after which
    `s` does not come back above `hysteresis` times its scale for `hold_samples` samples.

    Returns the index of the first sample on the new side, or None. Only a sustained
    reversal counts, yet the new side may be small (a light object's weight).
    """
    s = np.asarray(s, dtype=float)
    sliding_sign = np.sign(s[start]) or 1.0
    ss = sliding_sign * s
    level = hysteresis * float(np.max(np.abs(s)))
    crossings = start + 1 + np.flatnonzero((ss[start:-1] > 0) & (ss[start + 1:] <= 0))
    for k in crossings:
        if np.all(ss[k:k + hold_samples] < level):
            return int(k)
    return None
