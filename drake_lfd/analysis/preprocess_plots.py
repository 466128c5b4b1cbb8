"""The thesis's preprocessing figures (4.4-4.11) as PNG files, with matplotlib's Agg backend."""

from pathlib import Path

import numpy as np

from drake_lfd.analysis.figures import pyplot, save_figure

WRENCH_LABELS = ("Fx", "Fy", "Fz", "Tx", "Ty", "Tz")
PHASE_COLORS = {1: "tab:green", 2: "tab:orange", 3: "tab:blue"}
PHASE_NAMES = {1: "approach", 2: "contact + sliding", 3: "lifting"}


def plot_raw_vs_filtered(demo, path):
    """Fig. 4.4: T-frame wrench at the sensor's rate, before and after the low-pass."""
    plt = pyplot()
    fig, axes = plt.subplots(6, 1, figsize=(9, 10), sharex=True)
    t = demo.wrench_t - demo.wrench_t[0]
    for k, ax in enumerate(axes):
        ax.plot(t, demo.wrench_raw[:, k], lw=0.5, color="0.6", label="raw")
        ax.plot(t, demo.wrench_filtered[:, k], lw=1.2, color="tab:red", label="filtered")
        ax.set_ylabel(WRENCH_LABELS[k] + (" [N]" if k < 3 else " [N m]"))
    axes[0].legend(loc="upper right")
    axes[0].set_title(f"{demo.name}: wrench in the tool frame T")
    axes[-1].set_xlabel("time [s]")
    return save_figure(fig, path)


def plot_feature_boxes(summaries_features, path):
    """Fig. 4.5: one box per feature, all demos pooled (each feature z-scored)."""
    plt = pyplot()
    names = list(summaries_features)
    data = [(v - v.mean()) / (v.std() or 1.0) for v in summaries_features.values()]
    fig, ax = plt.subplots(figsize=(9, 4))
    ax.boxplot(data, tick_labels=names)
    ax.set_ylabel("standardized value")
    ax.set_title("Box plots for each feature")
    return save_figure(fig, path)


def plot_demo_boxes(features_per_demo, names, scores, outlier, path):
    """Fig. 4.6: per demo, a box of its standardized samples, and its composite score."""
    plt = pyplot()
    pooled = np.vstack(features_per_demo)
    mean, std = pooled.mean(0), np.where(pooled.std(0) > 0, pooled.std(0), 1.0)
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    top.boxplot([((f - mean) / std).ravel() for f in features_per_demo], tick_labels=names)
    top.set_ylabel("standardized features")
    top.set_title("Box plots for each demonstration")
    bottom.bar(np.arange(1, len(names) + 1), scores, color=np.where(outlier, "tab:red", "tab:gray"))
    bottom.set_ylabel("composite outlier score")
    bottom.tick_params(axis="x", rotation=60)
    return save_figure(fig, path)


def plot_dtw(before, dataset, config, path, columns=((0, "normal force"), (2, "pitch torque"), (3, "x"))):
    """Fig. 4.9: DTW features of every demo before (own samples) and after alignment."""
    plt = pyplot()
    from drake_lfd.preprocess.pipeline import dtw_features
    after = [dtw_features(p, w, config) for p, w in zip(dataset.pose, dataset.wrench)]
    fig, axes = plt.subplots(len(columns), 2, figsize=(11, 2.6 * len(columns)), sharex="col")
    ref = dataset.reference_index
    for row, (col, label) in enumerate(columns):
        for i, (b, a) in enumerate(zip(before, after)):
            style = dict(color="k", lw=2, zorder=3) if i == ref else dict(lw=0.8, alpha=0.6)
            axes[row, 0].plot(b[:, col], **style)
            axes[row, 1].plot(dataset.time, a[:, col], **style)
        axes[row, 0].set_ylabel(f"{label} (normalized)")
    axes[0, 0].set_title("before DTW (own samples)")
    axes[0, 1].set_title("after DTW + cubic interpolation (reference in black)")
    axes[-1, 0].set_xlabel("sample")
    axes[-1, 1].set_xlabel("time [s]")
    return save_figure(fig, path)


def plot_segmentation(dataset, path):
    """Figs. 4.7 and 4.11: aligned normal force and pitch torque of every demo with the
    reference's primitive bands."""
    plt = pyplot()
    fig, axes = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    t, ref = dataset.time, dataset.reference_index
    labels = dataset.labels[ref]
    for ax, index, name in ((axes[0], dataset.normal_force_index, "normal force"),
                            (axes[1], dataset.pitch_torque_index, "pitch torque")):
        for phase, color in PHASE_COLORS.items():
            inside = np.flatnonzero(labels == phase)
            if len(inside):
                ax.axvspan(t[inside[0]], t[inside[-1]], color=color, alpha=0.15, label=PHASE_NAMES[phase])
        for i, w in enumerate(dataset.wrench):
            ax.plot(t, w[:, index], color="k" if i == ref else "0.5", lw=2 if i == ref else 0.6)
        ax.set_ylabel(f"{name} (normalized)")
    axes[0].legend(loc="upper right")
    axes[0].set_title("Segmentation into primitives (reference in black)")
    axes[1].set_xlabel("time [s]")
    return save_figure(fig, path)


def save_figures(result, out_dir):
    """All figures of a PipelineResult into `out_dir`; returns their paths."""
    from drake_lfd.preprocess.pipeline import OUTLIER_FEATURES, outlier_features
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    dataset = result.dataset
    per_demo = [outlier_features(d) for d in result.demos]
    pooled = np.vstack(per_demo)
    return [
        plot_raw_vs_filtered(result.demos[dataset.reference_index], out_dir / "wrench_raw_vs_filtered.png"),
        plot_feature_boxes({n: pooled[:, k] for k, n in enumerate(OUTLIER_FEATURES)},
                           out_dir / "boxplots_per_feature.png"),
        plot_demo_boxes(per_demo, list(dataset.demo_names), dataset.outlier_score, dataset.outlier,
                        out_dir / "boxplots_per_demo.png"),
        plot_dtw(result.dtw_features, dataset, result.config, out_dir / "dtw_before_after.png"),
        plot_segmentation(dataset, out_dir / "segmentation.png"),
    ]
