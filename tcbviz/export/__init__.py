"""Take a TCB curve to another tool, exactly: glTF 2.0, SVG, key tables, Blender.

Every TCB curve is a cubic Hermite curve with one segment per pair of keys, so it converts
with one key per TCB key and no baking (:meth:`~tcbviz.HermiteSpline.hermite_keys`,
:meth:`~tcbviz.HermiteSpline.bezier`):

- glTF (``_gltf``): a node's ``translation`` animated by a ``CUBICSPLINE`` sampler
  (:func:`to_gltf`, :func:`to_glb`, :func:`to_gltf_and_bin`), read back by :func:`read_gltf`;
- SVG (``_svg``, :func:`to_svg`): one ``<path>`` of ``M`` and ``C`` commands;
- key tables (``_tables``) as glTF, Unity and Unreal keep them (time, value, in- and
  out-velocity: :func:`keys_csv`, :func:`keys_json`) and as Blender does (Bézier handles in
  time and value: :func:`bezier_keys`, :func:`bezier_csv`, :func:`bezier_json`);
- Blender (``_blender``, :func:`to_script`): a script that builds the F-curves inside Blender.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

from tcbviz._lazy import attach
from tcbviz.errors import TCBVizError

if TYPE_CHECKING:
    from tcbviz.core import HermiteSpline

_HOMES = {
    "to_gltf": "._gltf",
    "to_glb": "._gltf",
    "to_gltf_and_bin": "._gltf",
    "read_gltf": "._gltf",
    "GLTFError": "._gltf",
    "to_svg": "._svg",
    "keys_csv": "._tables",
    "keys_json": "._tables",
    "bezier_keys": "._tables",
    "bezier_csv": "._tables",
    "bezier_json": "._tables",
    "to_script": "._blender",
}
__all__ = sorted(["FORMATS", "SUFFIXES", "ExportError", "export", *_HOMES])
__getattr__, __dir__ = attach(__name__, _HOMES)


class ExportError(TCBVizError):
    """The curve cannot be written in the asked format (the message says why)."""


def _writers() -> dict[str, Callable[..., bytes]]:
    from tcbviz.export import _blender as blender
    from tcbviz.export import _gltf as gltf
    from tcbviz.export import _svg as svg
    from tcbviz.export import _tables as tables

    return {
        "gltf": gltf.to_gltf,
        "glb": gltf.to_glb,
        "svg": svg.to_svg,
        "keys-csv": tables.keys_csv,
        "keys-json": tables.keys_json,
        "bezier-csv": tables.bezier_csv,
        "bezier-json": tables.bezier_json,
        "blender-py": blender.to_script,
    }


#: The format names ``tcbviz export --to`` takes (the writers load only when one is used).
FORMATS = ("gltf", "glb", "svg", "keys-csv", "keys-json", "bezier-csv", "bezier-json", "blender-py")
#: The file suffixes that name their format, for ``tcbviz export --out`` without ``--to``.
SUFFIXES = {".gltf": "gltf", ".glb": "glb", ".svg": "svg", ".py": "blender-py"}


def export(spline: HermiteSpline, to: str, **options: object) -> bytes:
    """The bytes of ``spline`` in format ``to`` (one of :data:`tcbviz.export.FORMATS`).

    ``options`` go to the format's writer (``y="down"`` for SVG, ``linear_samples=N`` for
    glTF, ``fps=`` for Blender).

    Raises
    ------
    ExportError
        If the format cannot hold the curve (a 3-D curve to SVG, say).
    ValueError
        If ``to`` is not a known format.
    """
    if to not in FORMATS:
        raise ValueError(f"to must be one of {', '.join(FORMATS)}; got {to!r}")
    return _writers()[to](spline, **options)
