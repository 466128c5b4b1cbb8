import numpy as np
import pytest

from drake_lfd.errors import ConfigError, DemoFormatError
from drake_lfd.preprocess.filtering import butter_lowpass, sample_rate_hz


def _gain_and_lag(x, y, f, t):
    # Project both on sin/cos at frequency f: amplitude ratio and phase difference.
    basis = np.column_stack([np.sin(2 * np.pi * f * t), np.cos(2 * np.pi * f * t)])
    cx, cy = (np.linalg.lstsq(basis, s, rcond=None)[0] for s in (x, y))
    gain = np.hypot(*cy) / np.hypot(*cx)
    phase = np.arctan2(cy[1], cy[0]) - np.arctan2(cx[1], cx[0])
    return gain, phase


def test_removes_200hz_keeps_5hz_without_phase_lag():
    fs = 1000.0
    t = np.arange(0, 4.0, 1 / fs)
    slow, fast = np.sin(2 * np.pi * 5 * t + 0.3), 0.8 * np.sin(2 * np.pi * 200 * t)
    y = butter_lowpass(np.column_stack([slow + fast, 2 * slow]), sample_rate_hz(t), 50.0, 4)
    inner = slice(500, -500)   # away from the edges
    gain5, phase5 = _gain_and_lag(slow[inner], y[inner, 0], 5, t[inner])
    assert gain5 == pytest.approx(1.0, abs=0.01)
    assert abs(phase5) < 1e-3                        # rad: zero phase
    gain200, _ = _gain_and_lag(fast[inner], y[inner, 0] - slow[inner], 200, t[inner])
    assert gain200 < 0.01
    # Analytic: forward-backward order 4 at 200 Hz -> |H|^2 = 1 / (1 + 4^8) ~ 1.5e-5.
    assert gain200 < 1e-4
    assert np.allclose(y[inner, 1], 2 * slow[inner], atol=0.02)


def test_cutoff_above_nyquist_is_a_config_error():
    with pytest.raises(ConfigError, match="filter_cutoff_hz"):
        butter_lowpass(np.zeros((200, 1)), 100.0, 50.0, 4)


def test_too_short_a_stream_is_a_named_error_not_scipys():
    with pytest.raises(DemoFormatError, match=r"wrench: 15 samples, too few for the order-4 zero-phase filter "
                                              r"\(it needs more than 15\)"):
        butter_lowpass(np.zeros((15, 6)), 20.0, 5.0, 4)
    assert butter_lowpass(np.zeros((16, 6)), 20.0, 5.0, 4).shape == (16, 6)  # scipy's own bound


def test_the_nyquist_error_names_the_file():
    import dataclasses

    from drake_lfd.preprocess.config import PreprocessConfig
    from drake_lfd.preprocess.pipeline import condition
    from drake_lfd.preprocess.synthetic import synthetic_demonstration

    demo = dataclasses.replace(synthetic_demonstration(), source={"name": "slow_sensor", "path": "/data/slow_sensor.bag"})
    with pytest.raises(ConfigError, match=r"^/data/slow_sensor\.bag: preprocess config: field 'filter_cutoff_hz' = 600"):
        condition(demo, PreprocessConfig(filter_cutoff_hz=600.0))
