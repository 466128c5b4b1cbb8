"""A campaign's results.json: the provenance (commit, skill hash), the spec and every finished
episode (its draws, outcome and wall time), rewritten atomically as episodes finish, so the
file on disk is always whole and holds every episode finished so far.

{"format": "drake-lfd-campaign-results", "version": 1, "complete": bool, "code": {"commit",
 "dirty"} | null, "environment": {"python", "packages", "machine", "cpu", "blas"} (io/provenance.py;
 absent from files written before it), "skill": {"path", "sha256"}, "spec": {...}, "episodes":
 [{"index", ...}]}
"""

import json

from drake_lfd.errors import ConfigError
from drake_lfd.io.atomic import atomic_path

RESULTS_FILE = "results.json"  # in a campaign's folder
RESULTS_FORMAT = "drake-lfd-campaign-results"
RESULTS_VERSION = 1


def write_results(path, header, episodes, complete):
    """header: {"code", "environment", "skill", "spec"} (JSON values); episodes: dicts with "index", written
    in index order."""
    document = {"format": RESULTS_FORMAT, "version": RESULTS_VERSION, "complete": bool(complete), **header,
                "episodes": sorted(episodes, key=lambda e: e["index"])}
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(document, indent=1))
    return path


def read_results(path):
    """(header without the episodes, episodes) of a results file; ConfigError naming the file
    and what is wrong."""
    try:
        document = json.loads(path.read_text())
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such campaign results file") from None
    except (OSError, json.JSONDecodeError) as error:
        raise ConfigError(f"{path}: not a readable campaign results file ({error})") from None
    if not isinstance(document, dict) or (document.get("format"), document.get("version")) != (RESULTS_FORMAT, RESULTS_VERSION):
        raise ConfigError(f"{path}: expected {RESULTS_FORMAT} version {RESULTS_VERSION}")
    for field in ("spec", "skill", "episodes"):
        if field not in document:
            raise ConfigError(f"{path}: field {field!r} missing")
    episodes = document.pop("episodes")
    return document, episodes
