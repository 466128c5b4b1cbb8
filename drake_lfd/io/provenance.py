"""Where a result came from: the git commit of the code, the machine and libraries it ran on, and
the hash of an input file."""

import hashlib
import platform
import subprocess
from importlib import metadata
from pathlib import Path

# The packages whose numerics a campaign's records depend on.
NUMERIC_PACKAGES = ("drake", "numpy", "scipy")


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


def environment():
    """{"python", "packages": {name: version}, "machine", "cpu", "blas": {"library", "version",
    "architecture"} | None} of this process. The same code and inputs give the same records, bit
    for bit, on the same CPU and libraries; OpenBLAS picks its kernels by CPU (its "architecture"),
    and those sum in another order elsewhere (README, "Reproducing the results")."""
    from threadpoolctl import threadpool_info
    import numpy  # noqa: F401  (loads the BLAS threadpool_info reports)

    blas = next((pool for pool in threadpool_info() if pool.get("user_api") == "blas"), None)
    return {"python": platform.python_version(),
            "packages": {name: metadata.version(name) for name in NUMERIC_PACKAGES},
            "machine": platform.machine(), "cpu": _cpu_model(),
            "blas": blas and {"library": blas.get("internal_api"), "version": blas.get("version"),
                              "architecture": blas.get("architecture")}}


def _cpu_model():
    """The CPU's model name (Linux's /proc/cpuinfo; elsewhere what platform says)."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def file_sha256(path):
    """The SHA-256 of a file's bytes, hex."""
    digest = hashlib.sha256()
    with open(path, "rb") as stream:
        for block in iter(lambda: stream.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()
