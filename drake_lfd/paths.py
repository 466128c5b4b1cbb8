"""Where the repository's data folders are (the package is installed editable from a clone)."""

from pathlib import Path

REPO_DIR = Path(__file__).resolve().parent.parent
MODELS_DIR = REPO_DIR / "models"
DIAGRAMS_DIR = REPO_DIR / "diagrams"
DATA_DIR = REPO_DIR / "data"
