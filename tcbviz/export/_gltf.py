r"""A TCB curve as glTF 2.0: a node's ``translation`` animated by a ``CUBICSPLINE`` sampler.

glTF's cubic spline interpolation (glTF 2.0 specification, Appendix C, "Interpolation")
is the cubic Hermite segment of eq (1):

.. math::

    p(t) = (2s^3 - 3s^2 + 1)\,v_k + t_d (s^3 - 2s^2 + s)\,b_k + (-2s^3 + 3s^2)\,v_{k+1}
           + t_d (s^3 - s^2)\,a_{k+1},\qquad s = (t - t_k)/t_d,\ t_d = t_{k+1} - t_k,

with the out-tangent :math:`b_k` and in-tangent :math:`a_{k+1}` in units per second. Those
are :math:`T^O_k` and :math:`T^I_{k+1}` exactly, so each TCB key becomes one glTF key
(in-tangent, value, out-tangent) with no baking. The first key's in-tangent and the last
key's out-tangent are written as zeros; a closed curve gets a closing key. Accessors are
float32 (the format's only float), so a reader gets the curve to float32 rounding; the key
times are rounded to float32 too. 1-D and 2-D curves are padded with zeros to (x, y, z), and
the node's ``extras`` say so. Optionally a second animation of the same node samples the
curve ``LINEAR``-ly, for readers without ``CUBICSPLINE``.
"""

from __future__ import annotations

import base64
import json
import struct
from pathlib import Path
from typing import Any

import numpy as np

from tcbviz import __version__
from tcbviz.core._hermite_spline import HermiteSpline
from tcbviz.errors import TCBVizError
from tcbviz.export import ExportError

_GLB_MAGIC = 0x46546C67  # "glTF"
_JSON_CHUNK, _BIN_CHUNK = 0x4E4F534A, 0x004E4942
_FLOAT = 5126  # GL_FLOAT
CUBIC_NAME = "TCB curve (CUBICSPLINE, exact)"
LINEAR_NAME = "TCB curve (LINEAR samples, for readers without CUBICSPLINE)"


class GLTFError(TCBVizError):
    """A glTF file that holds no curve tcbviz can read (the message says why)."""


def _padded(values: np.ndarray) -> np.ndarray:
    """(k, d) values as (k, 3), zeros after the curve's own coordinates."""
    out = np.zeros((len(values), 3))
    out[:, : values.shape[1]] = values
    return out


#: float32's least normal number: below it a number keeps fewer than float32's 24 bits.
FLOAT32_TINY = float(np.finfo(np.float32).tiny)


def time_offset(spline: HermiteSpline) -> float:
    """What a glTF file's times are shifted by: the first key time when it is negative (glTF
    times start at 0 or later), else 0; ``extras.tcbviz.time_offset`` records it."""
    first = float(spline.times[0])
    return first if first < 0 else 0.0


def _refuse_underflow(triples: np.ndarray, times: np.ndarray) -> None:
    """Refuse numbers that float32 would keep with fewer than its 24 bits where that matters:
    a non-zero value or tangent below float32's normal range that is not negligible beside
    the curve's largest (at 1e-46 a whole curve would be written as a point), or a time
    step below it. Overflow is refused likewise, before."""
    magnitude = np.abs(triples)
    scale = float(magnitude.max(initial=0.0))
    eps = float(np.finfo(np.float32).eps)
    lost = (magnitude > 0) & (magnitude < FLOAT32_TINY) & (magnitude > scale * eps)
    if lost.any():
        raise ExportError(
            "the curve's values or tangents fall below float32's normal range (about 1.2e-38), "
            "where glTF would keep them with fewer than 24 bits; rescale the points"
        )
    if np.any(np.diff(times) < FLOAT32_TINY):
        raise ExportError(
            "a key time step falls below float32's normal range (about 1.2e-38), where glTF "
            "cannot keep it; rescale the times"
        )


def _extreme(values: np.ndarray, reduce: Any) -> list[float]:
    """Per column, the least or greatest float32 value, as floats (a zero without sign)."""
    return np.atleast_1d(reduce(values, axis=0).astype(np.float64) + 0.0).tolist()


def _document(spline: HermiteSpline, linear_samples: int) -> tuple[dict[str, Any], bytes]:
    """The glTF JSON (without the buffer's uri) and the binary buffer."""
    if spline.dim > 3:
        raise ExportError(f"glTF animates a translation of 3 coordinates; these keys have {spline.dim}")
    if not isinstance(linear_samples, int) or isinstance(linear_samples, bool) or linear_samples < 0:
        raise ExportError(f"linear_samples must be a whole number >= 0; got {linear_samples!r}")
    keys = spline.hermite_keys()
    # glTF times may not be negative (the validator's ACCESSOR_ANIMATION_INPUT_NEGATIVE):
    # a curve that starts before 0 is shifted to start at 0, and extras record the shift
    start = time_offset(spline)
    # + 0.0 turns -0.0 into 0.0 everywhere: no reader needs the sign of a zero, and the
    # explorer's writer (export.js) then gives the same bytes without tracking it
    times = (keys.times - start + 0.0).astype(np.float32)
    if np.any(np.diff(times) <= 0):
        i = int(np.argmax(np.diff(times) <= 0))
        raise ExportError(
            f"key times {keys.times[i]!r} and {keys.times[i + 1]!r} are the same float32: glTF stores "
            "times as float32; rescale the times"
        )
    triples = np.stack([_padded(keys.incoming), _padded(keys.values), _padded(keys.outgoing)], axis=1)
    with np.errstate(over="ignore"):  # beyond float32 becomes inf, refused just below
        output = (triples.reshape(-1, 3) + 0.0).astype(np.float32)
    if not (np.all(np.isfinite(output)) and np.all(np.isfinite(times))):
        raise ExportError("the curve's values or tangents exceed float32 (about 3.4e38); rescale the points")
    _refuse_underflow(triples, keys.times - start)
    blobs = [times.tobytes(), output.tobytes()]
    accessors: list[dict[str, Any]] = [
        {"bufferView": 0, "componentType": _FLOAT, "count": len(times), "type": "SCALAR",
         "min": _extreme(times, np.min), "max": _extreme(times, np.max)},
        {"bufferView": 1, "componentType": _FLOAT, "count": len(output), "type": "VEC3",
         "min": _extreme(output, np.min), "max": _extreme(output, np.max)},
    ]  # fmt: skip
    animations = [
        {
            "name": CUBIC_NAME,
            "samplers": [{"input": 0, "output": 1, "interpolation": "CUBICSPLINE"}],
            "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}],
        }
    ]
    if linear_samples:
        from tcbviz.figures._style import sample_times

        t = sample_times(spline.times, linear_samples)
        sample_t = (t - start).astype(np.float32)
        keep = np.concatenate([[True], np.diff(sample_t) > 0])  # float32 may merge close samples
        sample_t = sample_t[keep]
        with np.errstate(over="ignore"):
            where = spline(np.clip(sample_t.astype(np.float64) + start, *spline.domain))
            positions = (_padded(where) + 0.0).astype(np.float32)
        blobs += [sample_t.tobytes(), positions.tobytes()]
        accessors += [
            {"bufferView": 2, "componentType": _FLOAT, "count": len(sample_t), "type": "SCALAR",
             "min": _extreme(sample_t, np.min), "max": _extreme(sample_t, np.max)},
            {"bufferView": 3, "componentType": _FLOAT, "count": len(positions), "type": "VEC3",
             "min": _extreme(positions, np.min), "max": _extreme(positions, np.max)},
        ]  # fmt: skip
        animations.append(
            {
                "name": LINEAR_NAME,
                "samplers": [{"input": 2, "output": 3, "interpolation": "LINEAR"}],
                "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}],
            }
        )
    views, offset = [], 0
    for blob in blobs:
        views.append({"buffer": 0, "byteOffset": offset, "byteLength": len(blob)})
        offset += len(blob)
    extras = {
        "tcbviz": {
            "version": __version__,
            "rule": spline.rule,
            "ends": spline.ends,
            "match_speed": getattr(spline, "match_speed", None),
            "dimension": spline.dim,
            "padding": "the curve has {} coordinate{}; {}".format(
                spline.dim,
                "s" * (spline.dim != 1),
                "the translation's other components are 0" if spline.dim < 3 else "no padding",
            ),
            "closed": spline.ends == "closed",
        }
    }
    if start:
        extras["tcbviz"]["time_offset"] = start
    document = {
        "asset": {"version": "2.0", "generator": f"tcbviz {__version__}"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [
            {
                "name": "TCB curve",
                "translation": (output[1].astype(np.float64) + 0.0).tolist(),  # the first key's value
                "extras": extras,
            }
        ],
        "animations": animations,
        "accessors": accessors,
        "bufferViews": views,
        "buffers": [{"byteLength": offset}],
    }
    return document, b"".join(blobs)


def _dumps(document: dict[str, Any]) -> bytes:
    return json.dumps(document, separators=(",", ":"), ensure_ascii=False).encode()


def to_gltf(spline: HermiteSpline, *, linear_samples: int = 0) -> bytes:
    """The ``.gltf`` JSON, the buffer embedded as a data URI (beside it: :func:`to_gltf_and_bin`)."""
    document, blob = _document(spline, linear_samples)
    document["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(blob).decode()
    return _dumps(document) + b"\n"


def to_gltf_and_bin(spline: HermiteSpline, bin_name: str, *, linear_samples: int = 0) -> tuple[bytes, bytes]:
    """The ``.gltf`` JSON pointing at ``bin_name``, and that buffer's bytes."""
    document, blob = _document(spline, linear_samples)
    document["buffers"][0]["uri"] = bin_name
    return _dumps(document) + b"\n", blob


def to_glb(spline: HermiteSpline, *, linear_samples: int = 0) -> bytes:
    """The binary ``.glb``: a 12-byte header, the JSON chunk (space-padded), the BIN chunk."""
    document, blob = _document(spline, linear_samples)
    text = _dumps(document)
    text += b" " * (-len(text) % 4)
    blob += b"\0" * (-len(blob) % 4)
    total = 12 + 8 + len(text) + 8 + len(blob)
    return b"".join(
        [
            struct.pack("<III", _GLB_MAGIC, 2, total),
            struct.pack("<II", len(text), _JSON_CHUNK),
            text,
            struct.pack("<II", len(blob), _BIN_CHUNK),
            blob,
        ]
    )


# -- reading back --------------------------------------------------------------------------


def read_gltf(path: str | Path) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, bool]:
    """The first ``CUBICSPLINE`` translation of a ``.gltf`` or ``.glb``, as Hermite keys.

    Returns ``(times, values, incoming, outgoing, closed)``; a curve tcbviz wrote loses its
    zero padding (``extras.tcbviz.dimension``), gets back its time offset
    (``extras.tcbviz.time_offset``, where its times were shifted to start at 0) and, when
    closed, loses its closing key (so that ``times`` has one more entry than the keys, as
    :class:`~tcbviz.HermiteSpline` takes).

    The file and every buffer it names are read as key files are (regular files only, at
    most 256 MiB), and a buffer only from inside the file's own folder or a ``data:`` URI.

    Raises
    ------
    GLTFError
        If the file holds no cubic-spline translation, is malformed (the message names the
        field), or is or names a file tcbviz does not read.
    """
    from tcbviz.export import _gltf_read

    return _gltf_read.read(path)
