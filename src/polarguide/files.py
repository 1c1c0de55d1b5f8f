"""Writing files so that nothing half-written is ever left under the final name."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path

__all__ = ["CACHE_FILE_MODE", "atomic_write"]

CACHE_FILE_MODE = 0o644
"""Permission bits of the disk caches (GZ tables, wave integrals): readable by the other
accounts of the machine that share the cache, whatever the writer's umask."""


def atomic_write(path: str | os.PathLike, write: Callable[[str], object],
                 suffix: str = ".part", mode: int | None = None) -> Path:
    """Call ``write(tmp)`` on a temporary file beside ``path``, then rename it to ``path``.

    The rename is atomic on one file system: a reader sees the old file or the whole new one.
    On any error the temporary file is removed and the error passes on.

    Parameters
    ----------
    path : str or os.PathLike
        Final file name; its folder is made if missing.
    write : callable
        Writes the whole file to the path it is given.
    suffix : str
        Ending of the temporary file's name.
    mode : int, optional
        Permission bits of the file; None: those a new file gets (the process's umask).

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=p.parent, prefix=f".{p.name}.", suffix=suffix)
    os.close(fd)
    try:
        write(tmp)
        if mode is None:
            umask = os.umask(0)
            os.umask(umask)
            mode = 0o666 & ~umask
        os.chmod(tmp, mode)
        os.replace(tmp, p)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return p
