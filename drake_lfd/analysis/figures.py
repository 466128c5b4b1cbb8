"""The one figure saver: matplotlib headless (Agg), every figure written atomically as PNG."""

from drake_lfd.io.atomic import atomic_path


def pyplot():
    """matplotlib.pyplot on the Agg backend (no display needed)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def save_figure(fig, path, dpi=110):
    """Lays out `fig`, writes it to `path` (PNG) through a temporary file, closes it; returns path."""
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png", dpi=dpi)
    pyplot().close(fig)
    return path
