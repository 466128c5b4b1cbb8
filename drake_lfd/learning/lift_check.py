"""The retry's failure model: is the lift empty? Learned from recorded lifts, loaded (the demos)
and empty (failed attempts: a missed slide, a dropped object).

The load early in the lift (preprocess/lift_loads.py) is modelled per class as a Gaussian:
mean and standard deviation of the recordings' loads, the spread floored at MIN_LOAD_STD. The
posterior of an empty lift (monotone in the load: below the empty mean it is the mean's), with
prior `empty_prior` (½: a closed-loop failure rate is not
what the teacher's recordings say), is what the supervisor compares with ½: a retry when the
lift is more likely empty than loaded. `decision_load` is the load where the two are equal
(between the means), for reports.
"""

from typing import NamedTuple

import numpy as np

# The least spread a class's load may have, N: twice the F/T sensor's force resolution (1/40 N).
MIN_LOAD_STD = 0.05


class LiftLoadModel(NamedTuple):
    """loaded_mean, loaded_std, empty_mean, empty_std (N); empty_prior (0..1)."""
    loaded_mean: float
    loaded_std: float
    empty_mean: float
    empty_std: float
    empty_prior: float = 0.5

    def as_array(self):
        return np.array(self, dtype=float)

    @classmethod
    def from_array(cls, values):
        return cls(*(float(v) for v in values))


def fit_lift_load_model(loaded, empty, empty_prior=0.5):
    """The LiftLoadModel of loaded (N,) and empty (M,) lift loads, N; ValueError when a class
    has fewer than 2 recordings or the empty mean is not below the loaded one."""
    loaded, empty = np.asarray(loaded, dtype=float), np.asarray(empty, dtype=float)
    if len(loaded) < 2 or len(empty) < 2:
        raise ValueError(f"the lift's failure model needs at least 2 loaded and 2 empty lifts, got {len(loaded)} "
                         f"and {len(empty)}")
    model = LiftLoadModel(float(loaded.mean()), max(float(loaded.std(ddof=1)), MIN_LOAD_STD),
                          float(empty.mean()), max(float(empty.std(ddof=1)), MIN_LOAD_STD), float(empty_prior))
    if not (model.empty_mean < model.loaded_mean and empty_posterior(model, model.empty_mean) > 0.5
            > empty_posterior(model, model.loaded_mean)):
        raise ValueError(f"the lift's failure model cannot decide: empty lifts {model.empty_mean:.3f} +- "
                         f"{model.empty_std:.3f} N, loaded {model.loaded_mean:.3f} +- {model.loaded_std:.3f} N")
    return model


def slide_press_model(slide_forces, lift_model):
    """The failure model turned on the slide (the supervisor's empty-slide check): a LiftLoadModel
    of the slide's normal force F_T[normal] (N, pressing into the stack positive) whose loaded
    class is the demos' slide (the mean and spread of `slide_forces`, the skill's profile over its
    slide) and whose empty class is the failed attempts' free-air reading (`lift_model`'s empty
    lifts: their load, -F_T[normal], negated; the same spread and prior)."""
    forces = np.asarray(slide_forces, dtype=float)
    return LiftLoadModel(float(forces.mean()), max(float(forces.std(ddof=1)), MIN_LOAD_STD),
                         -lift_model.empty_mean, lift_model.empty_std, lift_model.empty_prior)


def _log_normal(x, mean, std):
    return -0.5 * ((x - mean) / std) ** 2 - np.log(std)


def empty_posterior(model, load):
    """P(the lift is empty | its load, N) under the model. A load below the empty lifts' mean is
    taken at that mean: the blade still pressed up by the stack (a negative load) is no load,
    whatever the wider Gaussian's tail would say there."""
    load = max(float(load), model.empty_mean)
    log_empty = np.log(model.empty_prior) + _log_normal(load, model.empty_mean, model.empty_std)
    log_loaded = np.log1p(-model.empty_prior) + _log_normal(load, model.loaded_mean, model.loaded_std)
    return float(1.0 / (1.0 + np.exp(np.clip(log_loaded - log_empty, -700.0, 700.0))))


def decision_load(model):
    """The load between the two means where the posterior of an empty lift is ½, N."""
    from scipy import optimize  # here: it imports scipy.stats (~0.5 s), which `drake-lfd --help` needs not

    return float(optimize.brentq(lambda x: empty_posterior(model, x) - 0.5, model.empty_mean, model.loaded_mean))
