"""The committed figures as regression baselines: where each file lives, how it is written.

For a figure ``NAME`` the folder (``figures/`` by default) holds

- ``NAME.png``: the figure itself, what readers see and what the image test compares;
- ``graphics/NAME.png``: the same figure with every text hidden, compared strictly, since
  font rendering cannot change it;
- ``data/NAME.json``: the numbers and strings it draws, compared with a tight tolerance;
- ``NAME.svg`` / ``NAME.pdf`` when asked for (not baselines);
- ``MANIFEST.json``: the software stack that made them and a SHA-256 of every file, so that a
  mismatch can be told apart from a regression.

Every file is written atomically (:func:`tcbviz.atomic.write_bytes_atomic`).
"""

from __future__ import annotations

import hashlib
import json
import platform
from dataclasses import dataclass
from functools import cache
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import Any

from tcbviz.atomic import write_bytes_atomic
from tcbviz.figures import REGISTRY, Rendered

__all__ = [
    "DEFAULT_ROOT",
    "BaselinePaths",
    "data_bytes",
    "load_data",
    "orphans",
    "paths",
    "read_manifest",
    "stack",
    "write",
    "write_manifest",
]

DEFAULT_ROOT = Path("figures")
MANIFEST = "MANIFEST.json"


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
    """Baseline files under ``root`` that no registry figure owns."""
    root = Path(root)
    owned = {p for name in REGISTRY for p in paths(root, name).all()}
    found = [*root.glob("*.png"), *root.glob("graphics/*.png"), *root.glob("data/*.json")]
    return sorted(p for p in found if p not in owned)


def data_bytes(data: dict[str, Any]) -> bytes:
    """Canonical JSON of a figure's data: sorted keys, exact float repr, compact, one line."""
    text = json.dumps(data, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return (text + "\n").encode()


def load_data(path: Path) -> dict[str, Any]:
    """Read a figure's data file."""
    return json.loads(path.read_text())


def _version(package: str) -> str:
    try:
        return version(package)
    except PackageNotFoundError:
        return "not installed"


@cache
def stack(with_3d: bool = True) -> dict[str, str]:
    """The versions that decide the pixels: tcbviz, Python, numpy, matplotlib, FreeType, VTK,
    pyvista, Pillow and the OpenGL renderer."""
    import matplotlib.ft2font

    info = {
        "tcbviz": _version("tcbviz"),
        "python": platform.python_version(),
        "numpy": _version("numpy"),
        "scipy": _version("scipy"),
        "matplotlib": _version("matplotlib"),
        "freetype": str(matplotlib.ft2font.__freetype_version__),
        "pillow": _version("pillow"),
        "vtk": _version("vtk"),
        "pyvista": _version("pyvista"),
        "machine": platform.machine(),
    }
    if with_3d:
        from tcbviz.render3d import renderer_info

        info.update(renderer_info())
    return info


def write(root: Path | str, rendered: Rendered) -> dict[Path, str]:
    """Write a rendered figure's files under ``root``.

    Returns
    -------
    dict
        Each path written, mapped to ``"new"``, ``"changed"`` or ``"unchanged"``.
    """
    where = paths(root, rendered.spec.name)
    contents = {
        where.png: rendered.files["png"],
        where.graphics: rendered.graphics,
        where.data: data_bytes(rendered.data),
    }
    for fmt, blob in rendered.files.items():
        if fmt != "png":
            contents[Path(root) / f"{rendered.spec.name}.{fmt}"] = blob
    status = {}
    for path, blob in contents.items():
        existed = path.exists()
        written = write_bytes_atomic(path, blob)
        status[path] = "unchanged" if not written else ("changed" if existed else "new")
    return status


def read_manifest(root: Path | str) -> dict[str, Any]:
    """The manifest under ``root``, or an empty one."""
    path = Path(root) / MANIFEST
    if not path.exists():
        return {"stack": {}, "figures": {}}
    return json.loads(path.read_text())


def write_manifest(root: Path | str, rendered: list[Rendered]) -> bool:
    """Record the stack and the files' hashes for the figures just written.

    Entries of figures not rendered this time are kept; entries of figures no longer in the
    registry are dropped. Returns whether the manifest changed.
    """
    manifest = read_manifest(root)
    needs_3d = any(r.spec.kind == "3d" for r in rendered) or any(
        REGISTRY[n].kind == "3d" for n in manifest["figures"] if n in REGISTRY
    )
    manifest["stack"] = stack(with_3d=needs_3d)
    figures = {n: e for n, e in manifest["figures"].items() if n in REGISTRY}
    for item in rendered:
        spec = item.spec
        figures[spec.name] = {
            "source": spec.source,
            "kind": spec.kind,
            "sha256": {
                "png": hashlib.sha256(item.files["png"]).hexdigest(),
                "graphics": hashlib.sha256(item.graphics).hexdigest(),
                "data": hashlib.sha256(data_bytes(item.data)).hexdigest(),
            },
        }
    manifest["figures"] = dict(sorted(figures.items(), key=lambda kv: list(REGISTRY).index(kv[0])))
    blob = (json.dumps(manifest, indent=1) + "\n").encode()
    return write_bytes_atomic(Path(root) / MANIFEST, blob)
