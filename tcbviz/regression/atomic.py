"""Atomic file writes: a reader sees the old file or the new one, never half of either."""

from __future__ import annotations

import contextlib
import errno
import os
import stat
import tempfile
from pathlib import Path


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _refuse(code: int, what: str, path: Path) -> OSError:
    return OSError(code, what, str(path))


def ensure_folder(folder: str | os.PathLike[str]) -> Path:
    """Create ``folder`` and its parents, or say clearly why it cannot be a folder.

    Raises
    ------
    OSError
        Naming the first component that is a file (``ENOTDIR``), or the folder with the
        system's reason (read-only, no space, ...).
    """
    folder = Path(folder)
    for part in reversed([folder, *folder.parents]):
        if part.exists() and not part.is_dir():
            raise _refuse(errno.ENOTDIR, "a parent on the path is not a folder", part)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise _refuse(exc.errno or errno.EIO, exc.strerror or str(exc), folder) from None
    return folder


def write_bytes_atomic(path: str | os.PathLike[str], data: bytes) -> bool:
    """Write ``data`` to ``path`` through a temporary file in the same folder and a rename.

    An interrupted write (an exception, Ctrl-C, a kill) leaves any existing file whole: the
    bytes go to a hidden temporary file that is flushed to disk and then renamed over the
    target in one step (:func:`os.replace`). The temporary file is removed on failure.

    As editors do, a symbolic link is written through (its target is replaced, the link
    stays), and an existing file keeps its permission bits; a new file gets the umask's.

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

    Raises
    ------
    OSError
        If the file cannot be written (a read-only or full file system, a folder of that
        name, a file where a folder should be); ``filename`` is the path asked for, never
        the temporary file.
    """
    asked = Path(path)
    target = Path(os.path.realpath(asked)) if asked.is_symlink() else asked
    with contextlib.suppress(OSError):
        if target.stat().st_size == len(data) and target.read_bytes() == data:
            return False
    if target.is_dir():
        raise _refuse(errno.EISDIR, "a folder of that name exists", asked)
    ensure_folder(target.parent)
    try:
        mode = stat.S_IMODE(target.stat().st_mode)
    except OSError:
        mode = 0o666 & ~_umask()  # mkstemp makes files private; honour the umask
    try:
        handle, temporary = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=".tmp")
    except OSError as exc:
        raise _refuse(exc.errno or errno.EIO, exc.strerror or str(exc), asked) from None
    try:
        os.chmod(temporary, mode)
        with os.fdopen(handle, "wb") as stream:
            stream.write(data)
            stream.flush()
            os.fsync(stream.fileno())
        os.replace(temporary, target)
    except BaseException as exc:
        with contextlib.suppress(OSError):
            os.unlink(temporary)
        if isinstance(exc, OSError):
            raise _refuse(exc.errno or errno.EIO, exc.strerror or str(exc), asked) from None
        raise
    return True
