"""Writing files so that nothing half-written is ever left under the final name."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path

__all__ = ["atomic_write"]


def atomic_write(path: str | os.PathLike, write: Callable[[str], object],
                 suffix: str = ".part") -> Path:
    """Call ``write(tmp)`` on a temporary file beside ``path``, then rename it to ``path``.

    The rename is atomic on one file system: a reader sees the old file or the whole new one.
    On any error the temporary file is removed and the error passes on. The file gets the
    permissions a new file would get (the process's umask).

    Parameters
    ----------
    path : str or os.PathLike
        Final file name; its folder is made if missing.
    write : callable
        Writes the whole file to the path it is given.
    suffix : str
        Ending of the temporary file's name.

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
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, p)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return p
