"""Full skill training (HMM + three BIC sweeps + merge) vs scikit-learn + hmmlearn doing the
same work in the same run, on 11 synthetic demos x 440 samples (or a dataset file).

    /work/venv/bin/python benchmarks/train_vs_references.py [--quick] [--dataset dataset.npz]

Both sides: full covariances, k-means initialization, one init per K, reg_covar 1e-8,
max_iter 500, tolerance 1e-10 (ours relative on the total log-likelihood, scikit-learn
absolute on the per-sample mean); HMM: 2 force features, 2 mixtures, left-to-right start.
BLAS/OpenMP pools are limited to one thread for both (the machine is shared).
"""

import argparse
import sys
import time
import warnings
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_limits

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "learning"))


def ours(dataset, config):
    from drake_lfd.learning.training import train_pose, train_switcher, training_mask

    mask = training_mask(dataset, config)
    hmm, features = train_switcher(dataset, mask, config)
    pose = train_pose(dataset, mask, config)
    return hmm, features, pose


def references(dataset, config, features):
    from hmmlearn.hmm import GMMHMM
    from sklearn.mixture import GaussianMixture

    from drake_lfd.learning.pose_model import primitive_training_data
    from drake_lfd.learning.training import training_mask

    mask = training_mask(dataset, config)
    data = primitive_training_data(dataset.time, dataset.pose[mask], dataset.labels[mask],
                                   dataset.primitive_lengths)
    sweeps, chosen = [], []
    for rows in data:
        lls, bics = [], []
        for k in config.candidates:
            model = GaussianMixture(k, covariance_type="full", reg_covar=config.gmm_reg_covar,
                                    tol=config.gmm_tol, max_iter=config.gmm_max_iter, random_state=config.seed)
            model.fit(rows)
            lls.append(model.score(rows) * len(rows))
            bics.append(model.bic(rows))
        sweeps.append(np.array(lls))
        chosen.append(config.candidates[int(np.argmin(bics))])
    X = [features(w) for w in dataset.wrench[mask]]
    hmm = GMMHMM(3, config.n_mixtures, covariance_type="full", n_iter=config.hmm_max_iter,
                 tol=1e-3, init_params="mcw", params="tmcw", random_state=config.seed)
    hmm.startprob_ = np.array([1.0, 0.0, 0.0])
    hmm.transmat_ = np.array([[0.99, 0.01, 0.0], [0.0, 0.99, 0.01], [0.0, 0.0, 1.0]])
    hmm.fit(np.concatenate(X), [len(x) for x in X])
    return sweeps, chosen, hmm, X


def main(argv=None):
    from drake_lfd.learning.training import TrainingConfig

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="sweep 3..8 instead of 3..35")
    parser.add_argument("--dataset", help="an aligned dataset .npz instead of synthetic demos")
    args = parser.parse_args(argv)
    if args.dataset:
        from drake_lfd.io.dataset_file import load_dataset
        dataset = load_dataset(args.dataset)
    else:
        from synthetic_scoop_dataset import make_dataset
        dataset = make_dataset(n_demos=14, n_test=3, seed=1)          # 11 train x 440
    # The ordinary HMM (hmm_variant "joint"): the one hmmlearn is the reference of.
    config = TrainingConfig(candidates=tuple(range(3, 9 if args.quick else 36)), hmm_variant="joint")
    warnings.filterwarnings("ignore")
    with threadpool_limits(1):
        start = time.perf_counter()
        hmm, features, pose = ours(dataset, config)
        ours_s = time.perf_counter() - start
        start = time.perf_counter()
        sweeps, chosen, reference_hmm, X = references(dataset, config, features)
        reference_s = time.perf_counter() - start
    our_sweeps = [c.log_likelihood for c in pose.bic_curves]
    better = sum(int(np.sum(o >= r - 1e-6 * np.abs(r))) for o, r in zip(our_sweeps, sweeps))
    total = sum(len(r) for r in sweeps)
    our_hmm_ll = sum(hmm.log_likelihood(x) for x in X)
    reference_hmm_ll = reference_hmm.score(np.concatenate(X), [len(x) for x in X])
    print(f"training on {int(np.sum(dataset.split == 'train'))} demos x {dataset.pose.shape[1]} samples, "
          f"sweep {config.candidates[0]}..{config.candidates[-1]}")
    print("| | ours | sklearn + hmmlearn | ratio |")
    print("|---|---|---|---|")
    print(f"| wall time (s) | {ours_s:.2f} | {reference_s:.2f} | {ours_s / reference_s:.2f} |")
    print(f"| GMM sweep log-lik, sum over all K | {sum(map(np.sum, our_sweeps)):.1f} | "
          f"{sum(map(np.sum, sweeps)):.1f} | ours >= ref for {better}/{total} K |")
    print(f"| HMM train log-lik | {our_hmm_ll:.1f} | {reference_hmm_ll:.1f} | "
          f"diff {our_hmm_ll - reference_hmm_ll:+.1f} |")
    print(f"| chosen K per primitive | {[g.n_components for g in pose.primitive_gmms]} | {chosen} | |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
