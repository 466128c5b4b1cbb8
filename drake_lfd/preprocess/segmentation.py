"""Primitive labels per sample: 1 approach, 2 contact and sliding, 3 lifting."""

from dataclasses import dataclass

import numpy as np

from drake_lfd.errors import DemoFormatError
from drake_lfd.preprocess.events import baseline, first_peak, onset, sign_reversal

APPROACH, SLIDING, LIFTING = 1, 2, 3


@dataclass(frozen=True)
class Events:
    """Sample indices on one demo's time base: impact (first sample of 2), contact (the
    first peak used to relativize poses), lift (first sample of 3)."""
    impact: int
    contact: int
    lift: int


def component(wrench_T, index, sign):
    """One wrench component by meaning (normal force, pitch torque, drag force)."""
    return sign * np.asarray(wrench_T, dtype=float)[:, index]


def event_signals(wrench_T, config):
    return {"normal_force": component(wrench_T, config.normal_force_index, config.normal_force_sign),
            "pitch_torque": component(wrench_T, config.pitch_torque_index, config.pitch_torque_sign)}


SIGNAL_UNITS = {"normal_force": "N", "pitch_torque": "N*m"}


def _with_fallback(signals, first_choice, find):
    """`find(signal)` on the chosen signal, else on the other one; None if neither has it."""
    for name in (first_choice, *(n for n in signals if n != first_choice)):
        found = find(signals[name])
        if found is not None:
            return found
    return None


def _with_evidence(signals, n_baseline, config, name):
    """The signals whose largest excursion from free air reaches the configured minimum in
    physical units (a threshold relative to a demo's own range finds "events" in noise too);
    DemoFormatError with the measured excursions when none does."""
    minimum = {"normal_force": config.min_event_force_n, "pitch_torque": config.min_event_torque_nm}
    excursion = {key: float(np.max(np.abs(s - baseline(s, n_baseline)))) for key, s in signals.items()}
    usable = {key: s for key, s in signals.items() if excursion[key] >= minimum[key]}
    if not usable:
        measured = " and ".join(f"the {key.replace('_', ' ')} by at most {excursion[key]:.3g} {SIGNAL_UNITS[key]} "
                                f"(a contact needs {minimum[key]:g})" for key in signals)
        raise DemoFormatError(f"{name}: wrench: no contact: from its free-air level {measured}; "
                              f"see min_event_force_n / min_event_torque_nm")
    return usable


def detect_events(wrench_T, sample_rate, config, name="demo"):
    """Impact, contact and lift indices from the T-frame wrench (T, 6) of one demo."""
    n_baseline = int(round(config.baseline_duration_s * sample_rate))
    signals = _with_evidence(event_signals(wrench_T, config), n_baseline, config, name)

    def first(choice):
        return choice if choice in signals else next(iter(signals))

    impact = _with_fallback(signals, first(config.impact_signal), lambda s: onset(
        s, config.event_threshold, config.onset_fraction, config.impact_sign, n_baseline))
    contact = impact if config.contact_event == "onset" else _with_fallback(
        signals, first(config.contact_signal), lambda s: first_peak(s, config.event_threshold, config.contact_sign,
                                                                    n_baseline))
    if impact is None or contact is None:
        raise DemoFormatError(f"{name}: wrench: no contact event (no excursion of the normal force "
                              f"or pitch torque above {config.event_threshold} of its scale)")
    hold = max(1, int(round(config.lift_hold_s * sample_rate)))
    start = max(contact, impact)
    lift = _with_fallback(signals, first(config.lift_signal),
                          lambda s: sign_reversal(s, start, config.lift_hysteresis, hold))
    if lift is None:
        raise DemoFormatError(f"{name}: wrench: no lift event (no sustained zero crossing of the "
                              f"pitch torque or normal force after contact); list it under 'drop'")
    if (lift - impact) / sample_rate < config.min_contact_duration_s:
        raise DemoFormatError(f"{name}: wrench: the contact lasts {(lift - impact) / sample_rate:.3f} s from impact "
                              f"to lift, under min_contact_duration_s = {config.min_contact_duration_s} s")
    return Events(impact=int(impact), contact=int(contact), lift=int(lift))


def labels_from_events(n, impact, lift):
    """(n,) labels: 1 before `impact`, 2 until before `lift`, 3 from `lift` on."""
    labels = np.full(n, SLIDING, dtype=np.int64)
    labels[:impact] = APPROACH
    labels[lift:] = LIFTING
    return labels


def primitive_lengths(labels):
    """Samples per primitive (3,)."""
    return np.bincount(np.asarray(labels, dtype=np.int64), minlength=4)[1:4]
