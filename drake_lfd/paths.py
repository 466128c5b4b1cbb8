"""Where the package's data folders are, in an editable install and in a wheel alike.

The repository keeps `models/` and `data/demos/` at top level; `drake_lfd/_data/models` and
`drake_lfd/_data/demos` are symlinks to them, and the wheel carries them as package data (see
[tool.setuptools.package-data] in pyproject.toml). Everything the library writes goes to the
current folder or to the folder given on the command line, never into the package.
"""

from importlib.resources import files
from pathlib import Path

# A regular (not zipped) package: files() is a pathlib.Path, usable by Drake's parsers.
DATA_DIR = Path(str(files("drake_lfd") / "_data"))
MODELS_DIR = DATA_DIR / "models"
DEMOS_DIR = DATA_DIR / "demos"  # the shipped demonstrations, also reachable as DATA_DIR / "demos"
FAILED_ATTEMPTS_DIR = DATA_DIR / "failed_attempts"  # the shipped failed attempts (empty lifts)
THESIS_PUBLISHED = DATA_DIR / "thesis" / "published.yaml"  # the thesis's chapter-5 numbers, by table


def demo_bags(folder):
    """The ROS1 .bag files in `folder`, sorted, as strings; ConfigError naming the folder when it has none."""
    from drake_lfd.errors import ConfigError

    bags = sorted(str(p) for p in Path(folder).glob("*.bag"))
    if not bags:
        raise ConfigError(f"{folder}: no .bag files (expected a folder of recorded demos)")
    return bags
