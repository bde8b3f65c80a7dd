"""Atomic file writes: a file is written under a temporary name in its folder and renamed into place.

A reader (ParaView, ``itsph resume``, a test) sees either the old file or the new one, never a
half-written one, whatever stops the writer (a signal, a full disk, an exception in `write`).
"""
from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Callable


def atomic_write(path: str | os.PathLike, write: Callable[[str], object]) -> None:
    """Call ``write(tmp)`` with a temporary path next to `path`, then rename it to `path`
    (``os.replace``, atomic on POSIX). On any error the temporary file is removed and the
    error propagates; `path` is left as it was. The file gets the permissions `open` would
    give it (0666 less the umask), not the owner-only 0600 of a temporary file."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=path.suffix)
    os.close(fd)
    try:
        write(tmp)
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _umask() -> int:
    """The process's umask (read by setting it and putting it back)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask
