"""Atomic file writes: a reader sees the old file or the new one, never half of either."""

from __future__ import annotations

import contextlib
import errno
import os
import stat
import tempfile
from pathlib import Path

from tcbviz._files import FileRefused, confined, kind, read_regular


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


def write_bytes_atomic(path: str | os.PathLike[str], data: bytes, *, follow_symlinks: bool = True) -> bool:
    """Write ``data`` to ``path`` through a temporary file in the same folder and a rename.

    An interrupted write (an exception, Ctrl-C, a kill) leaves any existing file whole: the
    bytes go to a hidden temporary file that is flushed to disk and then renamed over the
    target in one step (:func:`os.replace`). The temporary file is removed on failure.

    Only a regular file is ever replaced: a FIFO, a device, a socket or a folder at the
    target is refused (renaming over ``/dev/null`` would destroy it). As editors do, a
    symbolic link to a regular file is written through (its target is replaced, the link
    stays) unless ``follow_symlinks`` is False, when the link is refused; an existing file
    keeps its permission bits, a new file gets the umask's.

    Parameters
    ----------
    path : path-like
        The file to write; missing parent folders are created.
    data : bytes
    follow_symlinks : bool
        False where the folder is not the user's to trust (a baseline store, a results
        folder): a link at ``path`` is then refused, never written through.

    Returns
    -------
    bool
        ``False`` if the file already held exactly ``data`` (it is then left untouched,
        keeping its timestamp), ``True`` if it was written.

    Raises
    ------
    OSError
        If the file cannot be written (a read-only or full file system, a folder, FIFO or
        device of that name, a file where a folder should be, a refused link);
        ``filename`` is the path asked for, never the temporary file.
    """
    asked = Path(path)
    target, info = _target(asked, follow_symlinks)
    if info is not None and info.st_size == len(data):
        with contextlib.suppress(OSError, ValueError):  # unreadable: write it anew
            if read_regular(target, len(data)) == data:
                return False
    ensure_folder(target.parent)
    mode = stat.S_IMODE(info.st_mode) if info is not None else 0o666 & ~_umask()  # mkstemp: private
    _replace(asked, target, data, mode)
    return True


def _target(asked: Path, follow_symlinks: bool) -> tuple[Path, os.stat_result | None]:
    """The file a write of ``asked`` replaces (through a link, if followed) and its status
    (None: none yet); refuses a link not followed and anything but a regular file."""
    if asked.is_symlink() and not follow_symlinks:
        raise _refuse(errno.ELOOP, "is a symbolic link; tcbviz writes through none here", asked)
    target = Path(os.path.realpath(asked)) if asked.is_symlink() else asked
    try:
        info = os.stat(target)
    except (FileNotFoundError, NotADirectoryError):  # ensure_folder names a file on the path
        return target, None
    except OSError as exc:
        raise _refuse(exc.errno or errno.EIO, exc.strerror or str(exc), asked) from None
    if stat.S_ISDIR(info.st_mode):
        raise _refuse(errno.EISDIR, "a folder of that name exists", asked)
    if not stat.S_ISREG(info.st_mode):
        raise _refuse(
            errno.EEXIST,
            f"is {kind(info.st_mode)}, not a regular file; tcbviz replaces regular files only",
            asked,
        )
    return target, info


def _replace(asked: Path, target: Path, data: bytes, mode: int) -> None:
    """Write ``data`` to a temporary file beside ``target``, flush it, rename it over."""
    try:
        handle, temporary = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=".tmp")
    except OSError as exc:
        reason = exc.strerror or str(exc)
        if exc.errno == errno.ENOENT and target.parent.is_dir():  # /proc: the folder is there
            reason = f"the folder {target.parent} takes no new file ({reason})"
        raise _refuse(exc.errno or errno.EIO, reason, asked) from None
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


def write_inside(root: str | os.PathLike[str], path: str | os.PathLike[str], data: bytes) -> bool:
    """:func:`write_bytes_atomic` for a folder that is not the user's to trust (a baseline
    store, a results folder): no link at ``path`` or at any folder from ``root`` down to it
    is followed, and nothing but a regular file is replaced (OSError, as a failed write)."""
    check_inside(root, path)
    return write_bytes_atomic(path, data, follow_symlinks=False)


def check_inside(root: str | os.PathLike[str], path: str | os.PathLike[str]) -> None:
    """Refuse, as a failed write would (OSError), a ``path`` reached through a link or a
    non-folder from ``root`` down (:func:`tcbviz._files.confined`)."""
    try:
        confined(Path(root), Path(path))
    except FileRefused as exc:
        raise OSError(errno.ELOOP, exc.reason, str(exc.path)) from None
