"""The evaluation's figures (PNG), the thesis's chapters 4-5 on our data: BIC curves, the pose
GMM's ellipses, GMR against the demos, the switcher's states on the test and the training demos
(Figs. 5.2, 5.1), the per-primitive GMRs concatenated vs the merged model (Figs. 4.16-4.19), and
the integrated HMM + GMR run on the test demos, positions and orientation (Figs. 5.5, 5.6)."""

import numpy as np

from drake_lfd.analysis.figures import pyplot, save_figure
from drake_lfd.learning.pose_model import (concatenated_and_merged, primitive_index_ranges, primitive_training_data,
                                          split_merged)

PRIMITIVE_COLORS = ["tab:blue", "tab:orange", "tab:green"]


def pose_names(skill):
    third = "roll pitch yaw" if skill.preprocessing.orientation_representation == "euler" else "o1 o2 o3"
    return ["x", "y", "z", *third.split()]


def save_evaluation_figures(out, skill, dataset, runs):
    """Writes the figures into `out` -> their file names. runs: evaluation.integrated_runs."""
    figures = []

    def save(fig, name):
        save_figure(fig, out / name)
        figures.append(name)

    train = np.flatnonzero(dataset.split == "train")
    test = np.flatnonzero(dataset.split == "test")
    names = pose_names(skill)
    if skill.bic_values is not None:
        save(bic_figure(skill), "bic_curves.png")
    save(ellipses_figure(skill, dataset, train, names), "gmm_ellipses.png")
    save(trajectories_figure(skill, dataset, runs, train, test, names), "trajectories.png")
    save(states_figure(skill, dataset, runs, list(test) or list(train)[:3], "test"), "hmm_states.png")
    save(states_figure(skill, dataset, runs, list(train), "training"), "hmm_states_train.png")
    save(concatenation_figure(skill, names), "concatenation.png")
    if len(test):
        for part, dims in (("positions", range(3)), ("orientation", range(3, 6))):
            save(integrated_figure(dataset, runs, test, names, dims, part), f"integrated_test_{part}.png")
    return figures


def bic_figure(skill):
    fig, ax = pyplot().subplots(figsize=(6, 4))
    for k, curve in enumerate(skill.bic_values, start=1):
        ax.plot(skill.bic_n_components, curve, marker=".", label=f"primitive {k}")
    ax.set(xlabel="number of Gaussians", ylabel="BIC", title="BIC evolution")
    ax.legend()
    return fig


def ellipses_figure(skill, dataset, train, names):
    data = np.concatenate(primitive_training_data(dataset.time, dataset.pose[train], dataset.labels[train],
                                                  dataset.primitive_lengths))
    fig, axes = pyplot().subplots(1, 3, figsize=(13, 3.8))
    angles = np.linspace(0, 2 * np.pi, 60)
    for d, ax in enumerate(axes, start=1):
        ax.plot(data[:, 0], data[:, d], ".", ms=1, color="0.6")
        for mean, cov in zip(skill.pose_gmm.means, skill.pose_gmm.covariances):
            values, vectors = np.linalg.eigh(cov[np.ix_([0, d], [0, d])])
            ellipse = vectors @ (2 * np.sqrt(np.maximum(values, 0))[:, None] * [np.cos(angles), np.sin(angles)])
            ax.plot(mean[0] + ellipse[0], mean[d] + ellipse[1], lw=1)
        ax.set(xlabel="t [s]", ylabel=names[d - 1], title=f"GMM (2σ) over {names[d - 1]}")
    return fig


def _primitive_bands(ax, skill):
    for k, (a, b) in enumerate(primitive_index_ranges(skill.primitive_lengths)):
        ax.axvspan(skill.time[a], skill.time[b - 1], color=PRIMITIVE_COLORS[k], alpha=0.08)


def trajectories_figure(skill, dataset, runs, train, test, names):
    mean, cov = skill.pose_regressor.predict(skill.time)
    std = np.sqrt(np.diagonal(cov, axis1=1, axis2=2))
    fig, axes = pyplot().subplots(2, 3, figsize=(14, 7), sharex=True)
    for d, ax in enumerate(axes.ravel()):
        _primitive_bands(ax, skill)
        for n in train:
            ax.plot(dataset.time, dataset.pose[n, :, d], color="0.75", lw=0.6)
        for n in test:
            ax.plot(dataset.time, dataset.pose[n, :, d], color="k", lw=0.9)
            ax.plot(dataset.time, runs[n][2][:, d], "--", color="tab:red", lw=0.9)
        ax.plot(skill.time, mean[:, d], color="tab:blue", lw=1.5)
        ax.fill_between(skill.time, mean[:, d] - 2 * std[:, d], mean[:, d] + 2 * std[:, d], alpha=0.2)
        ax.set(title=names[d], xlabel="t [s]")
    fig.suptitle("GMR mean ±2σ (blue), train demos (grey), test demos (black), integrated (red dashed)")
    return fig


def states_figure(skill, dataset, runs, shown, which):
    fig, axes = pyplot().subplots(len(shown), 1, figsize=(9, 1.9 * len(shown) + 0.6), squeeze=False)
    for ax, n in zip(axes[:, 0], shown):
        features = skill.features(dataset.wrench[n])
        ax.plot(dataset.time, dataset.labels[n], "k", lw=2, label="labels")
        if np.asarray(dataset.true_labels)[n].min() > 0:
            ax.plot(dataset.time, dataset.true_labels[n], color="tab:green", lw=1, ls=":", label="true phase")
        ax.plot(dataset.time, runs[n][0], "tab:red", lw=1, label="online filter")
        ax.plot(dataset.time, skill.hmm.viterbi(features)[0] + 1, "tab:blue", lw=1, ls="--", label="Viterbi")
        ax.set(ylabel="primitive", title=str(np.asarray(dataset.demo_names)[n]), yticks=[1, 2, 3])
    axes[0, 0].legend(loc="lower right", fontsize="small")
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle(f"Switcher states, {which} demos")
    return fig


def concatenation_figure(skill, names):
    naive, merged, edges = concatenated_and_merged(split_merged(skill.pose_gmm, skill.primitive_components),
                                                   skill.pose_gmm, skill.time, skill.primitive_lengths)
    t = skill.time[:len(naive)]
    fig, axes = pyplot().subplots(2, 3, figsize=(14, 6.5), sharex=True)
    for d, ax in enumerate(axes.ravel()):
        _primitive_bands(ax, skill)
        ax.plot(t, naive[:, d], color="tab:red", lw=1.2, label="per-primitive GMRs concatenated")
        ax.plot(t, merged[:, d], color="tab:blue", lw=1.2, ls="--", label="merged GMM")
        for e in edges:
            ax.axvline(t[e], color="0.5", lw=0.6)
        ax.set(title=names[d], xlabel="t [s]")
    axes[0, 0].legend(fontsize="small")
    fig.suptitle("GMR of each primitive's GMM concatenated (jumps at the boundaries) vs the merged GMM")
    return fig


def integrated_figure(dataset, runs, test, names, dims, part):
    fig, axes = pyplot().subplots(1, 3, figsize=(14, 3.8), sharex=True)
    for ax, d in zip(axes, dims):
        for k, n in enumerate(test):
            color = f"C{k % 10}"
            label = str(np.asarray(dataset.demo_names)[n])
            ax.plot(dataset.time, dataset.pose[n, :, d], color=color, lw=1.0, label=label)
            ax.plot(dataset.time, runs[n][2][:, d], color=color, lw=1.0, ls="--")
        ax.set(title=names[d], xlabel="t [s]")
    axes[0].legend(fontsize="small")
    fig.suptitle(f"Integrated HMM + GMR on the test demos, {part}: demonstrated (solid) vs predicted (dashed)")
    return fig
