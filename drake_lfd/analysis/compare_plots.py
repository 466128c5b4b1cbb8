"""Figures of a run against the demos (PNG, Agg): pose and wrench relative to contact,
demos coloured by object, the run in black over its executed-primitive bands, and a strip
of phase bands per recording (the run's executed primitives, the demos' true phases)."""

from pathlib import Path

from drake_lfd.analysis.figures import pyplot, save_figure
from drake_lfd.analysis.preprocess_plots import PHASE_COLORS, PHASE_NAMES

POSE_CHANNELS = ((0, "x [mm]"), (1, "y [mm]"), (2, "z [mm]"))


def _object_colors(demos):
    objects = sorted({str(d.object) for d in demos})
    cmap = pyplot().get_cmap("tab10")
    return {name: cmap(i % 10) for i, name in enumerate(objects)}


def _phase_strip(ax, run, demos):
    """One row of phase bands per recording: the run on top, then the demos."""
    recordings = [run, *demos]
    for row, recording in enumerate(recordings):
        for primitive, start, end in recording.bands:
            ax.broken_barh([(start, end - start)], (row - 0.4, 0.8), color=PHASE_COLORS[primitive])
    ax.set_yticks(range(len(recordings)))
    ax.set_yticklabels([f"{run.name} (executed)", *(d.name for d in demos)], fontsize=6)
    ax.invert_yaxis()
    ax.set_xlabel("time from contact [s]")
    handles = [pyplot().Rectangle((0, 0), 1, 1, color=PHASE_COLORS[p]) for p in PHASE_COLORS]
    ax.legend(handles, [PHASE_NAMES[p] for p in PHASE_COLORS], loc="lower right", bbox_to_anchor=(1.0, 1.0),
              ncol=3, fontsize=6, frameon=False)


def _overlay(run, demos, channels, title, path):
    """channels: (label, function of a ContactRelative -> (T,) values), one axis each."""
    plt = pyplot()
    fig, axes = plt.subplots(len(channels) + 1, 1, figsize=(10, 2.3 * len(channels) + 0.25 * len(demos) + 1.5),
                             sharex=True, gridspec_kw={"height_ratios": [3] * len(channels) + [1 + 0.12 * len(demos)]})
    colors = _object_colors(demos)
    for ax, (label, values) in zip(axes, channels):
        for primitive, start, end in run.bands:
            ax.axvspan(start, end, color=PHASE_COLORS[primitive], alpha=0.12, lw=0)
        for demo in demos:
            ax.plot(demo.t, values(demo), lw=0.8, alpha=0.7, color=colors[str(demo.object)])
        ax.plot(run.t, values(run), lw=2.0, color="k")
        ax.axvline(0.0, color="0.3", lw=0.6, ls="--")
        ax.set_ylabel(label)
    lines = [plt.Line2D([], [], color="k", lw=2.0)] + [plt.Line2D([], [], color=c) for c in colors.values()]
    axes[0].legend(lines, [f"{run.name} ({run.object or 'run'})", *colors], fontsize=7, loc="upper left", ncol=3)
    axes[0].set_title(title)
    _phase_strip(axes[-1], run, demos)
    return save_figure(fig, path)


def plot_pose(run, demos, path):
    """Tool position relative to contact (x, y, z in B, mm) of the run over the demos."""
    channels = [(label, lambda r, k=k: 1e3 * r.pose[:, k]) for k, label in POSE_CHANNELS]
    return _overlay(run, demos, channels, "tool position relative to contact", path)


def plot_wrench(run, demos, config, path):
    """Normal force, drag force and pitch torque in T of the run over the demos."""
    from drake_lfd.preprocess.segmentation import component

    channels = [(f"{name} [{unit}]", lambda r, i=i, s=s: component(r.wrench, i, s))
                for name, unit, i, s in (
                    ("normal force", "N", config.normal_force_index, config.normal_force_sign),
                    ("drag force", "N", config.drag_force_index, config.drag_force_sign),
                    ("pitch torque", "N m", config.pitch_torque_index, config.pitch_torque_sign))]
    return _overlay(run, demos, channels, "wrench in the tool frame T (tared, filtered)", path)


def save_comparison_figures(run, demos, config, out_dir):
    """compare_pose.png and compare_wrench.png in out_dir; returns their paths."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    return [plot_pose(run, demos, out_dir / "compare_pose.png"),
            plot_wrench(run, demos, config, out_dir / "compare_wrench.png")]
