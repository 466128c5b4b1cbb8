"""Per-tick cost of the controller's queries vs references, in one run: one ordinary HMM
filter_step vs hmmlearn GMMHMM.score on one sample; one explicit-duration HMM (the default
switcher) filter_step and decision step vs that HMM step; one GMR query (mean and covariance)
vs gmr's GMM.predict on one query.

    /work/venv/bin/python benchmarks/online_tick.py
"""

import dataclasses
import sys
import timeit
import warnings
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "learning"))


def best_time(function, number):
    """Best of 5 repeats, seconds per call."""
    return min(timeit.repeat(function, number=number, repeat=5)) / number


def main():
    import gmr as gmr_package
    from hmmlearn.hmm import GMMHMM
    from threadpoolctl import threadpool_limits

    from drake_lfd.learning.gmm import fit_gmm
    from drake_lfd.learning.gmr import gmr
    from drake_lfd.learning.switch_thresholds import DecisionState, decision_step
    from drake_lfd.learning.training import TrainingConfig, train_switcher, training_mask
    from synthetic_scoop_dataset import make_dataset

    warnings.filterwarnings("ignore")
    dataset = make_dataset(n_demos=14, n_test=3, seed=1)
    rows = []
    with threadpool_limits(1):
        for n_features, n_mixtures in ((2, 2), (6, 3)):
            config = TrainingConfig(n_features=n_features, n_mixtures=n_mixtures, hmm_variant="joint")
            hmm, features = train_switcher(dataset, training_mask(dataset, config), config)
            x = features(dataset.wrench[-1, 200])
            belief = hmm.filter_step(None, x)
            reference = GMMHMM(3, n_mixtures, covariance_type="full", init_params="", params="")
            reference.startprob_, reference.transmat_ = hmm.startprob, hmm.transmat
            reference.weights_, reference.means_, reference.covars_ = hmm.weights, hmm.means, hmm.covariances
            sample = x[None]
            ours = best_time(lambda: hmm.filter_step(belief, x), 20000)
            theirs = best_time(lambda: reference.score(sample), 2000)
            rows.append((f"HMM filter_step ({n_features} features x {n_mixtures} mixtures)", ours, theirs,
                         "hmmlearn score(1 sample)"))
            hsmm_config = dataclasses.replace(config, hmm_variant="explicit-duration")
            hsmm, _ = train_switcher(dataset, training_mask(dataset, hsmm_config), hsmm_config)
            alpha = hsmm.filter_step(None, x)
            hsmm_step = best_time(lambda: hsmm.filter_step(alpha, x), 5000)
            rows.append((f"HSMM filter_step ({n_features} x {n_mixtures}, D = {hsmm.max_duration})", hsmm_step, ours,
                         "our HMM filter_step"))
            thresholds = np.array([0.5, 0.65])
            state = DecisionState(alpha, 2)
            decision = best_time(lambda: decision_step(hsmm, thresholds, state, x), 5000)
            rows.append((f"HSMM decision_step ({n_features} x {n_mixtures})", decision, ours, "our HMM filter_step"))
        t = np.linspace(0, 8.8, 2000)
        rng = np.random.default_rng(0)
        data = np.column_stack([t] + [np.sin((d + 1) * t / 3) for d in range(6)]) + 0.01 * rng.normal(size=(2000, 7))
        merged = fit_gmm(data, 45, tol=1e-6, max_iter=100)
        regressor = gmr(merged, [0], list(range(1, 7)))
        reference = gmr_package.GMM(45, priors=merged.weights, means=merged.means, covariances=merged.covariances)
        query = np.array([[3.3]])
        ours = best_time(lambda: regressor.predict(3.3), 20000)
        theirs = best_time(lambda: reference.predict(np.array([0]), query), 500)
        rows.append(("GMR mean+cov (45 components, 1 -> 6)", ours, theirs, "gmr GMM.predict (mean only)"))
    print("| query | ours (us) | reference (us) | ratio | reference |")
    print("|---|---|---|---|---|")
    for name, ours, theirs, label in rows:
        print(f"| {name} | {ours * 1e6:.1f} | {theirs * 1e6:.1f} | {ours / theirs:.3f} | {label} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
