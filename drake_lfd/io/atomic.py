"""Atomic file writing: write to a temporary file beside the target, then rename."""

import contextlib
import os
import tempfile
from pathlib import Path


@contextlib.contextmanager
def atomic_path(target):
    """Yields a temporary path in the target's folder; renames it onto `target` on success.

    On any exception the temporary file is removed and `target` is left untouched, so a
    crash never leaves half a file. The temporary name keeps the target's suffix, since
    some writers (numpy's savez) append one otherwise.
    """
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=target.suffix or ".tmp",
                               dir=target.parent)
    os.close(fd)
    tmp = Path(tmp)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; the result is an ordinary file
    try:
        yield tmp
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            if tmp.is_dir():
                import shutil
                shutil.rmtree(tmp)
            else:
                tmp.unlink()
        raise
