"""Atomic file writes: a reader sees the old file or the new one, never half of either."""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

__all__ = ["write_bytes_atomic"]


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def write_bytes_atomic(path: str | os.PathLike[str], data: bytes) -> bool:
    """Write ``data`` to ``path`` through a temporary file in the same folder and a rename.

    An interrupted write (an exception, Ctrl-C, a kill) leaves any existing file whole: the
    bytes go to a hidden temporary file that is flushed to disk and then renamed over the
    target in one step (:func:`os.replace`). The temporary file is removed on failure.

    Parameters
    ----------
    path : path-like
        The file to write; missing parent folders are created.
    data : bytes

    Returns
    -------
    bool
        ``False`` if the file already held exactly ``data`` (it is then left untouched,
        keeping its timestamp), ``True`` if it was written.
    """
    target = Path(path)
    with contextlib.suppress(OSError):
        if target.stat().st_size == len(data) and target.read_bytes() == data:
            return False
    target.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=".tmp")
    try:
        os.chmod(temporary, 0o666 & ~_umask())  # mkstemp makes files private; honour the umask
        with os.fdopen(handle, "wb") as stream:
            stream.write(data)
            stream.flush()
            os.fsync(stream.fileno())
        os.replace(temporary, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(temporary)
        raise
    return True
