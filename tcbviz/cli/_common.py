"""What every command shares: argument types, the one error style, and writing outputs safely."""

from __future__ import annotations

import argparse
import os
import re
import sys
from pathlib import Path
from typing import TextIO


class _UserError(Exception):
    """One ``tcbviz: error:`` line for the user (exit code 1)."""


def _output_file(text: str) -> Path:
    """An ``--out`` file: ``-`` (standard output) or a path that does not end in a separator
    (a name ending in ``/`` means a folder, which Path would silently drop)."""
    if text.endswith(("/", os.sep)):
        raise argparse.ArgumentTypeError(
            f"{text!r} ends in {text[-1]!r}, so names a folder; give a file name"
        )
    if not text:
        raise argparse.ArgumentTypeError("an empty name; give a file name (or - for standard output)")
    return Path(text)


def _whole_number(text: str, least: int) -> int:
    """An argument that must be a whole number of at least ``least``."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < least:
        raise argparse.ArgumentTypeError(
            f"expected 0 or more, got {value}" if least == 0 else f"expected at least {least}, got {value}"
        )
    return value


def _non_negative(text: str) -> int:
    return _whole_number(text, 0)


def _number(text: str) -> float:
    """A finite number in the key files' grammar (ASCII decimal, optional sign, fraction and
    exponent): no ``1_0``, no other digits (``٠.٥``), no ``inf`` or ``nan``, which Python's
    ``float`` would take."""
    import math

    from tcbviz.keyfile import NUMBER

    if re.fullmatch(NUMBER, text) is None:
        raise argparse.ArgumentTypeError(f"expected a decimal number such as 0.5 or -1e-3, got {text!r}")
    value = float(text)
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r} is beyond float64")
    return value


def _times_list(text: str) -> list[float]:
    try:
        return [_number(x) for x in text.split(",")]
    except argparse.ArgumentTypeError:
        raise argparse.ArgumentTypeError(
            f"expected comma-separated decimal numbers such as 0,1,2.5, got {text!r}"
        ) from None


def _positive(text: str) -> int:
    return _whole_number(text, 1)


#: The most beads ``tcbviz plot --beads`` draws: far more than a figure can show apart.
MAX_BEADS = 100_000


def _at_least_two(text: str) -> int:
    value = _positive(text)
    if value < 2:
        raise argparse.ArgumentTypeError(f"expected at least 2 beads, got {value}")
    if value > MAX_BEADS:
        raise argparse.ArgumentTypeError(f"expected at most {MAX_BEADS:,} beads, got {value:,}")
    return value


def _error(message: str, stream: TextIO) -> None:
    print(f"tcbviz: error: {message}", file=stream)


def _os_error(exc: OSError, path: object) -> str:
    """One line for a file that could not be written: the path and the system's reason."""
    reason = exc.strerror or type(exc).__name__
    target = exc.filename if exc.filename is not None else path
    return f"cannot write {target}: {reason}" + (f" (writing {path})" if str(target) != str(path) else "")


STDOUT = "-"  # --out - : standard output, for every command that writes one file


def _target_problem(path: Path) -> str | None:
    """Why ``path`` cannot be an output file, or None: only a regular file is replaced, and
    a FIFO, a device (``/dev/null``, ``/dev/stdout`` in a pipe) or a folder is refused."""
    from tcbviz._files import kind

    try:
        info = os.stat(path)  # through a link: what would be replaced
    except (FileNotFoundError, NotADirectoryError):
        return None
    except OSError as exc:
        return f"cannot write {path}: {exc.strerror or exc}"
    if os.path.isdir(path):
        return f"cannot write {path}: a folder of that name exists"
    import stat

    if not stat.S_ISREG(info.st_mode):
        return (
            f"cannot write {path}: it is {kind(info.st_mode)}, and tcbviz replaces only regular "
            f"files (--out {STDOUT} writes to standard output)"
        )
    return None


def _write_outputs(files: list[tuple[Path, bytes]]) -> bool:
    """Write every ``(path, bytes)`` atomically, after checking every target first, so that
    a bad one leaves the others untouched; ``-`` is standard output. On failure say why in
    one line (and take back the files this call created) and return False."""
    from tcbviz._atomic import write_bytes_atomic

    problems = [_target_problem(path) for path, _ in files if str(path) != STDOUT]
    resolved = [os.path.realpath(path) for path, _ in files if str(path) != STDOUT]
    if len(set(resolved)) < len(resolved):
        problems.append(f"cannot write {' and '.join(str(p) for p, _ in files)}: they are one file")
    problem = next((p for p in problems if p), None)
    if problem:
        _error(problem, sys.stderr)
        return False
    written: list[tuple[Path, bool]] = []
    for path, blob in files:
        if str(path) == STDOUT:
            sys.stdout.buffer.write(blob)
            sys.stdout.flush()
            continue
        existed, folder = path.exists(), _missing_folder(path)
        try:
            write_bytes_atomic(path, blob)
        except OSError as exc:
            for earlier, was_there in written:  # half a set of files is no use: take it back
                if not was_there:
                    earlier.unlink(missing_ok=True)
            _error(_os_error(exc, path), sys.stderr)
            return False
        if folder is not None:
            print(f"tcbviz: created the folder {folder}", file=sys.stderr)
        written.append((path, existed))
    return True


def _missing_folder(path: Path) -> Path | None:
    """The outermost folder that writing ``path`` would create, or None."""
    created = None
    for parent in Path(path).parents:
        if parent.exists():
            break
        created = parent
    return created


def _written(path: Path, blob: bytes) -> bool:
    """Write one output (see :func:`_write_outputs`)."""
    return _write_outputs([(path, blob)])
