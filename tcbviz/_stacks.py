"""The software stack that renders a figure, and how two stacks differ.

A figure's pixels depend on its rasteriser (matplotlib and FreeType for 2-D; VTK, pyvista
and the OpenGL renderer for 3-D); its data on numpy and scipy. The baselines' manifest
records, per figure, the stack that rendered it; a regression check compares that record
with the running stack so that a verdict can tell a change of the code from a change of the
libraries (see the docs' regression guide).
"""

from __future__ import annotations

import hashlib
import platform
import re
from functools import cache
from importlib.metadata import PackageNotFoundError, version
from importlib.resources import files
from pathlib import Path
from typing import Any

#: The stack entries whose difference can change a figure (versions of tcbviz and Python, and
#: the machine, are recorded but not compared: they change no pixel or number by themselves).
COMPARED = (
    "numpy",
    "scipy",
    "matplotlib",
    "freetype",
    "pillow",
    "vtk",
    "pyvista",
    "opengl_renderer",
    "opengl_version",
)
#: The entries that rasterise each kind of figure: when one of them differs from the
#: baseline's, the full-image layer may drift without any change of the maths.
RASTERISERS = {
    "2d": ("matplotlib", "freetype"),
    "3d": ("vtk", "pyvista", "opengl_renderer", "opengl_version"),
}
#: The entries whose difference can change the bytes of a figure's baseline files: its
#: rasterisers and Pillow, which encodes the PNGs. numpy and scipy are compared (a data
#: difference is reported) but cannot change a file: the data is recorded rounded to 12
#: significant digits and kept when it agrees within the data layer's tolerance. This is
#: what ``tcbviz figures --accept`` guards: it refuses only where approving would write
#: files of another stack among the baselines.
FILE_WRITERS = {kind: (*names, "pillow") for kind, names in RASTERISERS.items()}


def _version(package: str) -> str:
    try:
        return version(package)
    except PackageNotFoundError:
        return "not installed"


@cache
def stack(with_3d: bool = True) -> dict[str, str]:
    """The versions that decide the pixels and numbers: tcbviz, Python, numpy, scipy,
    matplotlib, FreeType, Pillow, and with ``with_3d`` VTK, pyvista and the OpenGL renderer."""
    import matplotlib.ft2font

    info = {
        "tcbviz": _version("tcbviz"),
        "python": platform.python_version(),
        "numpy": _version("numpy"),
        "scipy": _version("scipy"),
        "matplotlib": _version("matplotlib"),
        "freetype": str(matplotlib.ft2font.__freetype_version__),
        "pillow": _version("pillow"),
        "machine": platform.machine(),
    }
    if with_3d:
        from tcbviz.rendering._vtk import renderer_info

        info["vtk"] = _version("vtk")
        info["pyvista"] = _version("pyvista")
        info.update(renderer_info())
    return info


def for_kind(kind: str) -> dict[str, str]:
    """The running stack as it matters to a figure of ``kind`` ("2d" or "3d")."""
    return dict(stack(with_3d=kind == "3d"))


def _normalised(key: str, value: Any) -> Any:
    """llvmpipe names its SIMD width ("256 bits"): a property of the CPU, not of the stack."""
    if key == "opengl_renderer" and isinstance(value, str):
        return re.sub(r",\s*\d+ bits", "", value)
    return value


def differences(
    recorded: dict[str, Any], current: dict[str, Any], keys: tuple[str, ...] = COMPARED
) -> dict[str, tuple[Any, Any]]:
    """``{entry: (recorded, current)}`` for each compared entry that both record and that differs.

    An entry missing from ``recorded`` (an older manifest, or a 2-D figure's record for a
    3-D entry) is not a difference.
    """
    found = {}
    for key in keys:
        known = key in recorded and key in current
        if known and _normalised(key, recorded[key]) != _normalised(key, current[key]):
            found[key] = (recorded[key], current[key])
    return found


def describe(found: dict[str, tuple[Any, Any]]) -> str:
    """``"matplotlib 3.11.2 -> 3.10.9, freetype 2.14.3 -> 2.6.1"``, or ``"none"``."""
    if not found:
        return "none"
    return ", ".join(f"{key} {old} -> {new}" for key, (old, new) in found.items())


@cache
def code_digest() -> str:
    """SHA-256 over every source and style file of the installed tcbviz package.

    With the stack, it is what a rendered figure depends on: the key of the Sphinx
    extension's figure cache and of the regression plugin's cache of graphics verdicts.
    """
    digest = hashlib.sha256()
    root = Path(str(files("tcbviz")))
    for path in sorted(root.rglob("*")):
        if path.suffix in (".py", ".mplstyle") and "__pycache__" not in path.parts:
            digest.update(str(path.relative_to(root)).encode())
            digest.update(path.read_bytes())
    return digest.hexdigest()
