"""The retry's failure model: Gaussian classes of the lift's load, their posterior and the load
that decides (against scipy's normal densities and the equal-spread closed form)."""

import numpy as np
import pytest
from scipy import stats

from drake_lfd.learning.lift_check import (MIN_LOAD_STD, LiftLoadModel, decision_load, empty_posterior,
                                           fit_lift_load_model)


def test_the_posterior_is_bayes_rule_on_the_two_gaussians():
    model = LiftLoadModel(2.0, 0.8, 0.1, 0.15, 0.3)
    for load in (0.1, 0.35, 0.6, 2.5):
        empty = 0.3 * stats.norm.pdf(load, 0.1, 0.15)
        loaded = 0.7 * stats.norm.pdf(load, 2.0, 0.8)
        assert empty_posterior(model, load) == pytest.approx(empty / (empty + loaded), rel=1e-12)
    # Far beyond the loaded mean the log odds exceed a float's exponent: clipped, not overflowed.
    assert 0.0 <= empty_posterior(model, 1e4) < 1e-300
    # Below the empty mean (the blade pressed up by the stack) the lift stays empty, though the
    # loaded class's wider tail would win there.
    assert empty_posterior(model, -10.0) == empty_posterior(model, 0.1) > 0.97


def test_equal_spreads_and_priors_decide_at_the_midpoint():
    model = LiftLoadModel(3.0, 0.5, 1.0, 0.5, 0.5)
    assert decision_load(model) == pytest.approx(2.0, abs=1e-9)
    assert empty_posterior(model, 1.99) > 0.5 > empty_posterior(model, 2.01)


def test_fit_takes_each_class_mean_and_spread_with_a_floor():
    loaded = np.array([4.2, 1.8, 0.8, 2.5])
    empty = np.array([0.01, 0.02, 0.015])
    model = fit_lift_load_model(loaded, empty)
    assert model.loaded_mean == pytest.approx(loaded.mean()) and model.loaded_std == pytest.approx(loaded.std(ddof=1))
    assert model.empty_mean == pytest.approx(empty.mean()) and model.empty_std == MIN_LOAD_STD
    assert model.empty_prior == 0.5
    assert model.empty_mean < decision_load(model) < loaded.min()


def test_too_few_or_inseparable_recordings_are_refused():
    with pytest.raises(ValueError, match="at least 2 loaded and 2 empty lifts, got 3 and 1"):
        fit_lift_load_model([1.0, 2.0, 3.0], [0.0])
    with pytest.raises(ValueError, match="cannot decide"):
        fit_lift_load_model([0.1, 0.2], [1.0, 1.2])


def test_the_slide_press_model_is_the_demos_slide_against_the_failed_attempts_free_air():
    from drake_lfd.learning.lift_check import slide_press_model

    forces = np.array([5.0, 6.0, 7.5, 6.5])
    lift = LiftLoadModel(1.7, 1.2, 0.29, 0.08, 0.4)
    model = slide_press_model(forces, lift)
    assert model == pytest.approx((forces.mean(), forces.std(ddof=1), -0.29, 0.08, 0.4), rel=1e-15)
    # A slide pressing the demos' force is a slide; one pressing nothing (or pulled up) is free air.
    assert empty_posterior(model, 6.0) < 1e-6 and empty_posterior(model, 0.0) > 0.999
    assert empty_posterior(model, -3.0) == empty_posterior(model, -0.29)
    # A flat profile still has the sensor's least spread.
    assert slide_press_model([6.0, 6.0], lift).loaded_std == MIN_LOAD_STD
