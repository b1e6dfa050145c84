"""The committed figures as regression baselines: where each file lives, how it is written.

For a figure ``NAME`` the folder (``figures/`` by default) holds

- ``NAME.png``: the figure itself, what readers see and what the image test compares;
- ``graphics/NAME.png``: the same figure with every text hidden, compared strictly, since
  font rendering cannot change it;
- ``data/NAME.json``: the numbers and strings it draws, compared with a tight tolerance;
- ``NAME.svg`` / ``NAME.pdf`` when asked for (not baselines);
- ``MANIFEST.json``: for every figure, the software stack that rendered it and a SHA-256 of
  each of its files, so that a mismatch can be told apart from a regression.

Every file is written atomically (:func:`tcbviz.atomic.write_bytes_atomic`). The manifest is
changed under a lock on the folder, so that two runs into one folder merge their entries,
and a figure's entry is removed before its files are rewritten and restored after: however
a run is interrupted, every entry describes the files present.
"""

from __future__ import annotations

import contextlib
import fcntl
import hashlib
import json
import os
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tcbviz.advice import DEFAULT_BASELINES
from tcbviz.figures import REGISTRY, Rendered
from tcbviz.regression.atomic import ensure_folder, write_bytes_atomic
from tcbviz.regression.datadiff import canonical, compare_data
from tcbviz.regression.stacks import for_kind

__all__ = [
    "DEFAULT_ROOT",
    "BaselineError",
    "BaselinePaths",
    "data_bytes",
    "entry_stack",
    "figure_stack",
    "load_data",
    "orphans",
    "paths",
    "read_manifest",
    "write",
    "write_formats",
]

DEFAULT_ROOT = DEFAULT_BASELINES  # the one default, in tcbviz.advice
MANIFEST = "MANIFEST.json"


class BaselineError(ValueError):
    """A baseline file that exists but cannot be read; the message names the file."""


@dataclass(frozen=True)
class BaselinePaths:
    """The baseline files of one figure."""

    png: Path
    graphics: Path
    data: Path

    def all(self) -> tuple[Path, Path, Path]:
        return self.png, self.graphics, self.data


def paths(root: Path | str, name: str) -> BaselinePaths:
    """Where the baseline files of figure ``name`` live under ``root``."""
    root = Path(root)
    return BaselinePaths(
        root / f"{name}.png", root / "graphics" / f"{name}.png", root / "data" / f"{name}.json"
    )


def orphans(root: Path | str) -> list[Path]:
    """Baseline files under ``root`` that no figure owns: neither a registry figure nor a
    figure of the manifest (a project's own, checked by its tests)."""
    root = Path(root)
    names = set(REGISTRY) | set(read_manifest(root)["figures"])
    owned = {p for name in names for p in paths(root, name).all()}
    found = [*root.glob("*.png"), *root.glob("graphics/*.png"), *root.glob("data/*.json")]
    return sorted(p for p in found if p not in owned)


def data_bytes(data: dict[str, Any]) -> bytes:
    """Canonical JSON of a figure's data: rounded (:func:`tcbviz.datadiff.canonical`), sorted
    keys, compact, one line."""
    text = json.dumps(canonical(data), sort_keys=True, separators=(",", ":"), allow_nan=False)
    return (text + "\n").encode()


def load_data(path: Path) -> dict[str, Any]:
    """Read a figure's data file.

    Raises
    ------
    BaselineError
        If it is not a JSON object (truncated, edited, binary junk).
    """
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except (ValueError, UnicodeDecodeError, RecursionError) as exc:
        raise BaselineError(f"baseline {path} is not readable data: {exc}") from None
    if not isinstance(data, dict):
        raise BaselineError(f"baseline {path} is not readable data: a JSON {type(data).__name__}")
    return data


def read_manifest(root: Path | str) -> dict[str, Any]:
    """The manifest under ``root`` (``{"figures": {name: entry}}``), or an empty one.

    An unreadable manifest counts as empty: it only describes the files, and is rebuilt
    figure by figure as they are written.
    """
    path = Path(root) / MANIFEST
    try:
        manifest = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {"figures": {}}
    if not isinstance(manifest, dict) or not isinstance(manifest.get("figures"), dict):
        return {"figures": {}}
    return {"figures": manifest["figures"]}


def figure_stack(root: Path | str, name: str) -> dict[str, Any] | None:
    """The stack recorded for figure ``name``'s baselines, or None when none is recorded."""
    return entry_stack(read_manifest(root)["figures"].get(name))


def entry_stack(entry: Any) -> dict[str, Any] | None:
    """The stack a manifest entry records, or None when it records none."""
    recorded = entry.get("stack") if isinstance(entry, dict) else None
    return recorded if isinstance(recorded, dict) else None


@contextlib.contextmanager
def _locked(root: Path) -> Iterator[None]:
    """An exclusive lock on the folder itself (no lock file is left behind)."""
    descriptor = os.open(ensure_folder(root), os.O_RDONLY)
    try:
        fcntl.flock(descriptor, fcntl.LOCK_EX)
        yield
    finally:
        os.close(descriptor)  # closing releases the lock


def _update_manifest(root: Path, name: str, entry: dict[str, Any] | None) -> None:
    """Set (or with None remove) one figure's entry, merging with what other runs wrote."""
    with _locked(root):
        figures = read_manifest(root)["figures"]
        if entry is None:
            figures.pop(name, None)
        else:
            figures[name] = entry
        # the registry's figures in its order, then a project's own in name order
        order = list(REGISTRY)
        kept = sorted((n for n in figures if n in REGISTRY), key=order.index)
        kept += sorted(n for n in figures if n not in REGISTRY)
        blob = (json.dumps({"figures": {n: figures[n] for n in kept}}, indent=1) + "\n").encode()
        write_bytes_atomic(root / MANIFEST, blob)


def _digest(path: Path) -> str | None:
    try:
        return hashlib.sha256(path.read_bytes()).hexdigest()
    except OSError:
        return None


def _same_data(path: Path, data: dict[str, Any]) -> bool:
    """Whether the data file already holds ``data`` within the data layer's tolerance, in the
    recorded (rounded) form."""
    try:
        recorded = load_data(path)
    except (OSError, BaselineError):
        return False
    return canonical(recorded) == recorded and compare_data(recorded, data).equal


def write_formats(root: Path | str, rendered: Rendered) -> dict[Path, str]:
    """Write a rendered figure's other formats (SVG, PDF: not baselines) under ``root``.

    Returns each path, mapped to ``"new"``, ``"changed"`` or ``"unchanged"``.
    """
    status = {}
    for fmt, blob in rendered.files.items():
        if fmt == "png":
            continue
        path = Path(root) / f"{rendered.spec.name}.{fmt}"
        if path.exists() and path.read_bytes() == blob:
            status[path] = "unchanged"
            continue
        status[path] = "changed" if path.exists() else "new"
        write_bytes_atomic(path, blob)
    return status


def write(root: Path | str, rendered: Rendered, *, restamp: bool = False) -> dict[Path, str]:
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
    name = rendered.spec.name
    where = paths(root, name)
    contents = {where.png: rendered.files["png"], where.graphics: rendered.graphics_layer()}
    if not _same_data(where.data, rendered.data):
        contents[where.data] = data_bytes(rendered.data)
    for fmt, blob in rendered.files.items():
        if fmt != "png":
            contents[root / f"{name}.{fmt}"] = blob
    status = dict.fromkeys((where.data, *contents), "unchanged")
    pending = {p: b for p, b in contents.items() if not (p.exists() and p.read_bytes() == b)}
    entry = read_manifest(root)["figures"].get(name)
    recorded = entry.get("sha256") if isinstance(entry, dict) else None
    if pending:
        _update_manifest(root, name, None)  # until the files are whole again
    for path, blob in pending.items():
        status[path] = "changed" if path.exists() else "new"
        write_bytes_atomic(path, blob)
    # hashes of what the files now hold: the bytes in hand, or (a kept data file) the file
    digests = {
        layer: hashlib.sha256(contents[path]).hexdigest() if path in contents else _digest(path)
        for layer, path in (("png", where.png), ("graphics", where.graphics), ("data", where.data))
    }
    known = entry.get("stack") if isinstance(entry, dict) else None
    if pending or restamp or recorded != digests or not isinstance(known, dict):
        # the stack that rendered these files: the running one, unless no file changed
        keep = isinstance(known, dict) and not pending and not restamp
        rendered_by = known if keep else for_kind(rendered.spec.kind)
        _update_manifest(
            root,
            name,
            {
                "source": rendered.spec.source,
                "kind": rendered.spec.kind,
                "stack": rendered_by,
                "sha256": digests,
            },
        )
    return status
