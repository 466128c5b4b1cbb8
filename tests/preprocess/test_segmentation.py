"""Events and labels on synthetic signals with known boundaries, of either sign."""

import numpy as np
import pytest

from drake_lfd.errors import DemoFormatError
from drake_lfd.preprocess.config import PreprocessConfig
from drake_lfd.preprocess.events import first_peak, onset, sign_reversal
from drake_lfd.preprocess.segmentation import detect_events, labels_from_events, primitive_lengths


def _wrench(n=600, impact=180, lift=430, normal=8.0, weight=1.0, sign=1.0, seed=0, noise=0.05):
    """T-frame wrench at 100 Hz: free air, a step with an impact transient, then a swing
    to minus the object's weight; normal force Fz, pitch torque Ty = lever * Fz."""
    rng = np.random.default_rng(seed)
    k = np.arange(n)
    fz = np.where(k >= impact, normal * (1 + np.exp(-(k - impact) / 6.0)), 0.0)
    fz = np.where(k >= lift, -weight, fz)
    W = np.zeros((n, 6))
    W[:, 2] = sign * fz
    W[:, 4] = sign * 0.05 * fz
    W[:, 0] = -0.3 * np.abs(fz) * (k < lift)
    return W + rng.normal(0, noise, W.shape) * np.repeat([1.0, 0.05], 3)


@pytest.mark.parametrize("sign", [1.0, -1.0])
@pytest.mark.parametrize("impact, lift", [(180, 430), (95, 300), (250, 520)])
def test_events_recover_known_boundaries_within_two_samples(sign, impact, lift):
    W = _wrench(impact=impact, lift=lift, sign=sign)
    events = detect_events(W, 100.0, PreprocessConfig())
    assert abs(events.impact - impact) <= 2
    assert abs(events.lift - lift) <= 2
    assert impact <= events.contact <= impact + 3   # the transient's first peak
    labels = labels_from_events(len(W), events.impact, events.lift)
    assert np.all(np.diff(labels) >= 0) and set(labels) == {1, 2, 3}
    assert primitive_lengths(labels).tolist() == [events.impact, events.lift - events.impact,
                                                  len(W) - events.lift]


def test_fixed_sign_ignores_excursions_of_the_other_sign():
    s = np.zeros(300)
    s[50:60] = -5.0     # a negative blip first
    s[120:] = 4.0
    assert onset(s, sign=+1) == 120
    assert onset(s, sign=0) == 50
    assert first_peak(s, sign=-1) in range(50, 60)


def test_brief_sign_dip_during_sliding_is_not_a_lift():
    s = np.full(500, 1.0)
    s[:100] = 0.0
    s[200:205] = -0.2    # a momentary dip
    s[400:] = -0.03      # lifting: small but sustained
    assert sign_reversal(s, 110, hysteresis=0.05, hold_samples=20) == 400


def test_a_recording_without_contact_is_refused_with_its_figures():
    """Relative thresholds find 'events' in anything; a normal force that moves by 1e-5 N is no
    contact, and the error says how little each signal moved."""
    W = _wrench(normal=1e-5, weight=2e-6, noise=1e-8)
    with pytest.raises(DemoFormatError, match=r"quiet: wrench: no contact: from its free-air level the normal force "
                                              r"by at most 2e-05 N \(a contact needs 1\) and the pitch torque by "
                                              r"at most 1e-06 N\*m \(a contact needs 0\.05\)"):
        detect_events(W, 100.0, PreprocessConfig(), "quiet")
    assert detect_events(W, 100.0, PreprocessConfig(min_event_force_n=1e-5, min_event_torque_nm=1e-6)).impact > 0


def test_a_contact_shorter_than_the_minimum_is_refused():
    W = _wrench(impact=180, lift=186)
    with pytest.raises(DemoFormatError, match=r"brief: wrench: the contact lasts 0\.0[5-7]\d s from impact to lift, "
                                              r"under min_contact_duration_s = 0\.1 s"):
        detect_events(W, 100.0, PreprocessConfig(), "brief")
