"""Choosing the number of GMM components by the Bayesian information criterion."""

from dataclasses import dataclass

import numpy as np

from drake_lfd.learning.gmm import fit_gmm


@dataclass(frozen=True)
class BicCurve:
    """The sweep: component counts (n,), BIC (n,), log-likelihoods (n,), for plotting."""

    n_components: np.ndarray
    bic: np.ndarray
    log_likelihood: np.ndarray


def select_by_bic(X, candidates=range(3, 36), *, progress=None, **fit_options):
    """Fits one GMM per candidate count and returns (the lowest-BIC Gmm, BicCurve).

    `progress` optionally wraps the candidate iterable (e.g. functools.partial(tqdm, desc=...)).
    `fit_options` go to fit_gmm (reg_covar, tol, max_iter, n_init, seed).
    """
    candidates = [int(k) for k in candidates]
    iterable = progress(candidates) if progress is not None else candidates
    best, best_bic = None, np.inf
    bics, log_likelihoods = [], []
    for k in iterable:
        model = fit_gmm(X, k, **fit_options)
        bic = -2.0 * model.log_likelihood + model.n_parameters * np.log(len(X))
        bics.append(bic)
        log_likelihoods.append(model.log_likelihood)
        if bic < best_bic:
            best, best_bic = model, bic
    return best, BicCurve(np.array(candidates), np.array(bics), np.array(log_likelihoods))
