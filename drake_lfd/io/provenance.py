"""Where a result came from: the git commit of the code and the hash of an input file."""

import hashlib
import subprocess
from pathlib import Path


def git_commit(folder=Path(__file__).parent):
    """{"commit": HEAD's hash, "dirty": uncommitted changes to tracked files} of the repository
    holding `folder` (default: this package's), or None outside a git checkout (a wheel)."""
    def git(*args):
        return subprocess.run(["git", "-C", str(folder), *args], capture_output=True, text=True, timeout=30)

    try:
        head = git("rev-parse", "HEAD")
        if head.returncode != 0:
            return None
        status = git("status", "--porcelain", "--untracked-files=no")
    except (OSError, subprocess.TimeoutExpired):
        return None
    return {"commit": head.stdout.strip(), "dirty": bool(status.stdout.strip())}


def file_sha256(path):
    """The SHA-256 of a file's bytes, hex."""
    digest = hashlib.sha256()
    with open(path, "rb") as stream:
        for block in iter(lambda: stream.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()
