"""The committed figures as regression baselines: where each file lives, how it is written.

For a figure ``NAME`` the folder (``figures/`` by default) holds

- ``NAME.png``: the figure itself, what readers see and what the image test compares;
- ``graphics/NAME.png``: the same figure with every text hidden, compared strictly, since
  font rendering cannot change it;
- ``data/NAME.json``: the numbers and strings it draws, compared with a tight tolerance;
- ``NAME.svg`` / ``NAME.pdf`` when asked for (not baselines);
- ``MANIFEST.json``: for every figure, the software stack that rendered it and a SHA-256 of
  each of its files, so that a mismatch can be told apart from a regression.

:class:`Baselines` is that folder as one object, and the one API to it: where files live, what
the manifest records, reading a figure's files once (:meth:`Baselines.load`, the
comparison's input: see :func:`tcbviz.regression.judge`), writing, and the files
nobody owns. The module's functions are the guarded reading every part shares
(:func:`read_stored`) and the data files' encoding (:func:`data_bytes`).

Every file is written atomically (:func:`tcbviz._atomic.write_bytes_atomic`). The manifest is
changed under a lock on the folder, so that two runs into one folder merge their entries,
and a figure's entry is removed before its files are rewritten and restored after: however
a run is interrupted, every entry describes the files present.
"""

from __future__ import annotations

import contextlib
import errno
import hashlib
import json
import os
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tcbviz._advice import DEFAULT_BASELINES
from tcbviz._atomic import check_inside, ensure_folder, write_inside
from tcbviz._files import FileRefused, confined, read_regular
from tcbviz._stacks import for_kind
from tcbviz.errors import TCBVizError
from tcbviz.regression._datadiff import canonical, compare_data, to_json
from tcbviz.regression._rendered import Rendered

DEFAULT_ROOT = DEFAULT_BASELINES  # the one default, in tcbviz._advice
MANIFEST = "MANIFEST.json"
#: The largest baseline file read (a 6000×6000 px PNG is some 5 MB).
MAX_BYTES = 512 * 2**20


class BaselineError(TCBVizError):
    """A baseline file that exists but cannot be read; the message names the file."""


@dataclass(frozen=True)
class BaselinePaths:
    """The baseline files of one figure."""

    png: Path
    graphics: Path
    data: Path

    def all(self) -> tuple[Path, Path, Path]:
        return self.png, self.graphics, self.data


@dataclass(frozen=True)
class StoredBaseline:
    """What the baseline folder holds for one figure, read once: the comparison's input.

    Attributes
    ----------
    name : str
    paths : BaselinePaths
    entry : dict or None
        The figure's manifest entry (its stack and the SHA-256 of each file).
    png, graphics : bytes or None
        The baseline images, None where the file does not exist.
    data : dict or None
        The data baseline, None where it does not exist or cannot be read.
    data_error : str or None
        Why the data baseline cannot be read (a :class:`BaselineError`'s message).
    manifest_error : str or None
        Why the manifest cannot be read, when it exists but is not readable JSON.
    """

    name: str
    paths: BaselinePaths
    entry: dict[str, Any] | None
    png: bytes | None
    graphics: bytes | None
    data: dict[str, Any] | None
    data_error: str | None = None
    manifest_error: str | None = None

    @property
    def hash_only(self) -> bool:
        """Whether the manifest keeps only the SHA-256 of the two images (no PNG files)."""
        return isinstance(self.entry, dict) and self.entry.get("hash_only") is True

    @property
    def missing(self) -> tuple[Path, ...]:
        """The baseline files that do not exist (the PNGs are not files in hash-only mode)."""
        present = (
            self.png is not None or self.hash_only,
            self.graphics is not None or self.hash_only,
            self.data is not None or self.data_error is not None,
        )
        return tuple(p for p, here in zip(self.paths.all(), present, strict=True) if not here)

    @property
    def stack(self) -> dict[str, Any] | None:
        """The stack that rendered these files, as the manifest records it."""
        return entry_stack(self.entry)


class Baselines:
    """The baseline folder of a project (``figures/`` by default).

    Parameters
    ----------
    root : path
        The folder; it is created when something is written into it.
    """

    def __init__(self, root: Path | str = DEFAULT_ROOT) -> None:
        self.root = Path(root)

    def __repr__(self) -> str:
        return f"Baselines({str(self.root)!r})"

    def paths(self, name: str) -> BaselinePaths:
        """Where the baseline files of figure ``name`` live."""
        return BaselinePaths(
            self.root / f"{name}.png",
            self.root / "graphics" / f"{name}.png",
            self.root / "data" / f"{name}.json",
        )

    def read_manifest(self) -> dict[str, Any]:
        """The manifest (``{"figures": {name: entry}}``), or an empty one.

        An unreadable manifest counts as empty here (it is rebuilt figure by figure as they are
        written); a figure check, which needs its record, fails instead (see
        :attr:`StoredBaseline.manifest_error`).
        """
        return _manifest(self.root)[0]

    def figure_stack(self, name: str) -> dict[str, Any] | None:
        """The stack recorded for figure ``name``'s baselines, or None."""
        return entry_stack(self.read_manifest()["figures"].get(name))

    def load_data(self, name: str) -> dict[str, Any]:
        """Figure ``name``'s data baseline (raises :class:`BaselineError` when unreadable)."""
        return _load_data(self.paths(name).data)

    def load(self, name: str) -> StoredBaseline:
        """Read figure ``name``'s baseline files and manifest entry, once.

        Every file is read through ``read_stored``: no symbolic link is followed, and a
        FIFO, device or folder in a file's place is refused before it is read.

        Raises
        ------
        BaselineError
            Naming the first file that is there but must not be read.
        """
        where = self.paths(name)
        data, error = None, None
        blob = read_stored(self.root, where.data)
        if blob is not None:
            try:
                data = parse_data(blob, where.data)
            except BaselineError as exc:
                error = str(exc)
        manifest, manifest_error = _manifest(self.root)
        return StoredBaseline(
            name,
            where,
            manifest["figures"].get(name),
            read_stored(self.root, where.png),
            read_stored(self.root, where.graphics),
            data,
            error,
            manifest_error,
        )

    def write(self, rendered: Rendered, *, restamp: bool = False, hash_only: bool = False) -> dict[Path, str]:
        """Write a rendered figure's files under the folder and its manifest entry.

        A data file that already holds the same numbers within the data layer's tolerance is
        left as it is, so that a re-render whose last bits differ (another CPU) changes no
        file. The entry's stack stays the one that rendered the files, unless a file changed
        or ``restamp`` says this run's stack reproduced them all. With ``hash_only`` the two
        images are kept as their SHA-256 in the manifest, not as files (a PNG left from
        before is removed): the data layer stays a file, as numbers.

        Returns
        -------
        dict
            Each path, mapped to ``"new"``, ``"changed"``, ``"unchanged"`` or ``"removed"``.
        """
        return _write(self.root, rendered, restamp=restamp, hash_only=hash_only)

    def write_formats(self, rendered: Rendered) -> dict[Path, str]:
        """Write a rendered figure's other formats (SVG, PDF: not baselines); each path
        mapped to ``"new"``, ``"changed"`` or ``"unchanged"``."""
        return _write_formats(self.root, rendered)

    def remove(self, name: str) -> list[Path]:
        """Remove one figure's baselines: its manifest entry first (a removal cut short
        leaves files that the next run reports as owned by no figure), then its files.
        Returns the files removed."""
        root = self.root
        _update_manifest(root, name, None)
        where = self.paths(name)
        candidates = [*where.all(), *(root / f"{name}.{fmt}" for fmt in ("svg", "pdf", "eps", "ps"))]
        removed = []
        for path in candidates:
            check_inside(root, path)
            if path.is_file() and not path.is_symlink():
                path.unlink()
                removed.append(path)
        return removed

    def orphans(self, checked: Iterable[str] = ()) -> list[Path]:
        """Baseline files that no figure owns: neither a figure of the manifest nor one of
        ``checked`` (the figures a run checked, or a client's list of its figures, whose
        record may be missing)."""
        root = self.root
        names = set(self.read_manifest()["figures"]) | set(checked)
        owned = {p for name in names for p in self.paths(name).all()}
        found = [*root.glob("*.png"), *root.glob("graphics/*.png"), *root.glob("data/*.json")]
        return sorted(p for p in found if p not in owned)


def read_stored(root: Path | str, path: Path | str) -> bytes | None:
    """The bytes of a file of the baseline folder ``root``, None when there is none.

    The one way tcbviz reads a stored file: a symbolic link at the file or at any folder
    from ``root`` down is refused, never followed (a checkout may hold one to any file the
    runner can read); so are a FIFO, a device and a folder in a file's place (reading one
    could block or never end), and a file over :data:`MAX_BYTES`.

    Raises
    ------
    BaselineError
        Naming the file and why it is not read.
    """
    try:
        confined(Path(root), Path(path))
        return read_regular(path, MAX_BYTES, what="baseline", follow_symlinks=False)
    except FileRefused as exc:
        if exc.missing:
            return None
        raise BaselineError(
            f"baseline {exc.path} {exc.reason}; remove it (then --accept records the figure anew)"
        ) from None


def _existing(root: Path, path: Path) -> bytes | None:
    """What a file about to be written holds now (None: nothing), read as every stored file
    is (:func:`read_stored`); a link, FIFO, device or folder there refuses the write (OSError)."""
    check_inside(root, path)  # a link or a file on the way: the write's own error, naming it
    try:
        return read_stored(root, path)
    except BaselineError as exc:
        raise OSError(errno.EEXIST, str(exc), str(path)) from None


def data_bytes(data: dict[str, Any]) -> bytes:
    """Canonical JSON of a figure's data: rounded (:func:`tcbviz.regression._datadiff.canonical`), sorted
    keys, compact, one line; NaN and the infinities as :data:`~tcbviz.regression._datadiff.NONFINITE`
    mappings (JSON has no such numbers)."""
    text = json.dumps(to_json(canonical(data)), sort_keys=True, separators=(",", ":"), allow_nan=False)
    return (text + "\n").encode()


def _load_data(path: Path) -> dict[str, Any]:
    """Read a figure's data file (through :func:`read_stored`, its folder the root).

    Raises
    ------
    BaselineError
        If it is missing, not a regular file, or not a JSON object (truncated, edited,
        binary junk).
    """
    path = Path(path)
    blob = read_stored(path.parent, path)
    if blob is None:
        raise BaselineError(f"baseline {path} does not exist")
    return parse_data(blob, path)


def parse_data(blob: bytes, path: Path) -> dict[str, Any]:
    """A data baseline's bytes as data; non-finite numbers come back as floats
    (:func:`tcbviz.regression._datadiff.from_json`)."""
    from tcbviz.regression._datadiff import from_json

    try:
        data = json.loads(blob.decode("utf-8"))
    except (ValueError, UnicodeDecodeError, RecursionError) as exc:
        raise BaselineError(f"baseline {path} is not readable data: {exc}") from None
    if not isinstance(data, dict):
        raise BaselineError(f"baseline {path} is not readable data: a JSON {type(data).__name__}")
    return from_json(data)


def _manifest(root: Path | str) -> tuple[dict[str, Any], str | None]:
    """The manifest under ``root`` and, when it is there but unreadable, why."""
    path = Path(root) / MANIFEST
    try:
        blob = read_stored(root, path)
    except BaselineError as exc:
        return {"figures": {}}, str(exc)
    if blob is None:
        return {"figures": {}}, None
    try:
        manifest = json.loads(blob.decode("utf-8"))
    except (ValueError, UnicodeDecodeError, RecursionError) as exc:
        return {"figures": {}}, f"{path} is not readable JSON ({exc})"
    if not isinstance(manifest, dict) or not isinstance(manifest.get("figures"), dict):
        return {"figures": {}}, f"{path} is not a manifest (no 'figures' object)"
    return {"figures": manifest["figures"]}, None


def entry_stack(entry: Any) -> dict[str, Any] | None:
    """The stack a manifest entry records, or None when it records none."""
    recorded = entry.get("stack") if isinstance(entry, dict) else None
    return recorded if isinstance(recorded, dict) else None


@contextlib.contextmanager
def _locked(root: Path) -> Iterator[None]:
    """An exclusive lock on the folder itself (no lock file is left behind); where there is
    no ``fcntl`` (Windows) runs into one folder are not merged."""
    check_inside(root, root / MANIFEST)  # the lock is taken on the folder itself: no link to it
    descriptor = os.open(ensure_folder(root), os.O_RDONLY)
    try:
        try:
            import fcntl
        except ImportError:  # pragma: no cover - not on POSIX
            yield
            return
        fcntl.flock(descriptor, fcntl.LOCK_EX)
        yield
    finally:
        os.close(descriptor)  # closing releases the lock


def _update_manifest(root: Path, name: str, entry: dict[str, Any] | None) -> None:
    """Set (or with None remove) one figure's entry, merging with what other runs wrote."""
    with _locked(root):
        figures = _manifest(root)[0]["figures"]
        if entry is None:
            figures.pop(name, None)
        else:
            figures[name] = entry
        # in name order: the same figures give the same file, whoever wrote them first
        blob = (json.dumps({"figures": {n: figures[n] for n in sorted(figures)}}, indent=1) + "\n").encode()
        write_inside(root, root / MANIFEST, blob)


def _digest(root: Path, path: Path) -> str | None:
    try:
        blob = read_stored(root, path)
    except BaselineError:
        return None
    return None if blob is None else hashlib.sha256(blob).hexdigest()


def _same_data(root: Path, path: Path, data: dict[str, Any]) -> bool:
    """Whether the data file already holds ``data`` within the data layer's tolerance, in the
    recorded (rounded) form."""
    try:
        blob = read_stored(root, path)
        recorded = None if blob is None else parse_data(blob, path)
    except BaselineError:
        return False
    if recorded is None:
        return False
    return blob == data_bytes(recorded) and compare_data(recorded, data).equal


def _write_formats(root: Path | str, rendered: Rendered) -> dict[Path, str]:
    """Write a rendered figure's other formats (SVG, PDF: not baselines) under ``root``.

    Returns each path, mapped to ``"new"``, ``"changed"`` or ``"unchanged"``.
    """
    root = Path(root)
    status = {}
    for fmt, blob in rendered.files.items():
        if fmt == "png":
            continue
        path = root / f"{rendered.subject.name}.{fmt}"
        existing = _existing(root, path)
        if existing == blob:
            status[path] = "unchanged"
            continue
        status[path] = "changed" if existing is not None else "new"
        write_inside(root, path, blob)
    return status


def _write(
    root: Path | str, rendered: Rendered, *, restamp: bool = False, hash_only: bool = False
) -> dict[Path, str]:
    """Write a rendered figure's files under ``root`` and its manifest entry.

    A data file that already holds the same numbers within the data layer's tolerance is
    left as it is, so that a re-render whose last bits differ (another CPU) changes no file.
    The entry's stack stays the one that rendered the files, unless a file changed or
    ``restamp`` says this run's stack reproduced them all.

    Returns
    -------
    dict
        Each path, mapped to ``"new"``, ``"changed"`` or ``"unchanged"``.
    """
    root = Path(root)
    name = rendered.subject.name
    where = Baselines(root).paths(name)
    contents = _contents(root, where, rendered)
    # hash-only: the images are taken out of what is written (and out of the folder)
    images = {layer: contents.pop(path) for layer, path in _images(where)} if hash_only else {}
    status = dict.fromkeys((where.data, *contents), "unchanged")
    now = {p: _existing(root, p) for p in (*contents, where.data)}  # refuses links, FIFOs, ...
    pending = {p: b for p, b in contents.items() if now[p] != b}
    entry = _manifest(root)[0]["figures"].get(name)
    if pending:
        _update_manifest(root, name, None)  # until the files are whole again
    for path, blob in pending.items():
        status[path] = "changed" if now[path] is not None else "new"
        write_inside(root, path, blob)
    for _, path in _images(where) if hash_only else ():
        if _existing(root, path) is not None:
            path.unlink()
            status[path] = "removed"
    # hashes of what the files now hold: the bytes in hand, or (a kept data file) the file
    digests = {
        layer: hashlib.sha256(images.get(layer) or contents[path]).hexdigest()
        if path in contents or layer in images
        else _digest(root, path)
        for layer, path in (*_images(where), ("data", where.data))
    }
    fresh = _entry(entry, rendered, digests, keep=not pending and not restamp, hash_only=hash_only)
    if fresh is not None:
        _update_manifest(root, name, fresh)
    return status


def _images(where: BaselinePaths) -> tuple[tuple[str, Path], tuple[str, Path]]:
    return (("png", where.png), ("graphics", where.graphics))


def _entry(
    entry: Any, rendered: Rendered, digests: dict[str, Any], *, keep: bool, hash_only: bool
) -> dict[str, Any] | None:
    """The figure's new manifest entry, or None when the one it has still holds: the same
    hashes, a stack on record, the same mode, and no file written (``keep``)."""
    known = entry.get("stack") if isinstance(entry, dict) else None
    recorded = entry.get("sha256") if isinstance(entry, dict) else None
    was_hash_only = isinstance(entry, dict) and entry.get("hash_only") is True
    if keep and recorded == digests and isinstance(known, dict) and was_hash_only == hash_only:
        return None
    # the stack that rendered these files: the running one, unless no file changed
    subject = rendered.subject
    rendered_by = known if keep and isinstance(known, dict) else for_kind(subject.kind)
    fresh = {"source": subject.source, "kind": subject.kind, "stack": rendered_by, "sha256": digests}
    if hash_only:
        fresh["hash_only"] = True
    return fresh


def _contents(root: Path, where: BaselinePaths, rendered: Rendered) -> dict[Path, bytes]:
    """Every file a rendered figure writes, by path; a data file that already holds the same
    numbers within tolerance is left out (kept as it is)."""
    contents = {where.png: rendered.files["png"], where.graphics: rendered.graphics_layer()}
    if not _same_data(root, where.data, rendered.data):
        contents[where.data] = data_bytes(rendered.data)
    for fmt, blob in rendered.files.items():
        if fmt != "png":
            contents[root / f"{rendered.subject.name}.{fmt}"] = blob
    return contents
