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
from tcbviz.core.hermite_spline import HermiteSpline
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
    # + 0.0 turns -0.0 into 0.0 everywhere: no reader needs the sign of a zero, and the
    # explorer's writer (export.js) then gives the same bytes without tracking it
    times = (keys.times + 0.0).astype(np.float32)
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
        from tcbviz.figures.style import sample_times

        t = sample_times(spline.times, linear_samples)
        sample_t = t.astype(np.float32)
        keep = np.concatenate([[True], np.diff(sample_t) > 0])  # float32 may merge close samples
        sample_t = sample_t[keep]
        with np.errstate(over="ignore"):
            where = spline(np.clip(sample_t.astype(np.float64), *spline.domain))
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


def _parse(data: bytes, folder: Path) -> tuple[dict[str, Any], list[bytes]]:
    if data[:4] == b"glTF":
        if len(data) < 20:
            raise GLTFError("a .glb shorter than its header")
        _, version, total = struct.unpack_from("<III", data)
        if version != 2:
            raise GLTFError(f"glTF version {version}; tcbviz reads glTF 2")
        if total != len(data):
            raise GLTFError(f"the .glb header says {total} bytes, the file has {len(data)}: truncated?")
        length, kind = struct.unpack_from("<II", data, 12)
        if kind != _JSON_CHUNK:
            raise GLTFError("the first chunk of the .glb is not JSON")
        document = json.loads(data[20 : 20 + length])
        buffers = []
        at = 20 + length
        if at + 8 <= len(data):
            bin_length, bin_kind = struct.unpack_from("<II", data, at)
            if bin_kind == _BIN_CHUNK:
                buffers.append(data[at + 8 : at + 8 + bin_length])
        return document, buffers
    try:
        document = json.loads(data)
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise GLTFError(f"neither a .glb nor glTF JSON: {exc}") from None
    buffers = []
    for buffer in document.get("buffers", []):
        uri = buffer.get("uri", "")
        if uri.startswith("data:"):
            buffers.append(base64.b64decode(uri.split(",", 1)[1]))
        else:
            try:
                buffers.append((folder / uri).read_bytes())
            except OSError as exc:
                raise GLTFError(f"cannot read the buffer {uri!r}: {exc.strerror or exc}") from None
    return document, buffers


def _accessor(document: dict[str, Any], buffers: list[bytes], index: int, width: int) -> np.ndarray:
    accessor = document["accessors"][index]
    if accessor.get("componentType") != _FLOAT:
        raise GLTFError(f"accessor {index} is not float32")
    view = document["bufferViews"][accessor["bufferView"]]
    start = view.get("byteOffset", 0) + accessor.get("byteOffset", 0)
    count = accessor["count"]
    values = np.frombuffer(buffers[view["buffer"]], dtype="<f4", count=count * width, offset=start)
    return values.astype(np.float64).reshape(count, width) if width > 1 else values.astype(np.float64)


def read_gltf(path: str | Path) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, bool]:
    """The first ``CUBICSPLINE`` translation of a ``.gltf`` or ``.glb``, as Hermite keys.

    Returns ``(times, values, incoming, outgoing, closed)``; a curve tcbviz wrote loses its
    zero padding (``extras.tcbviz.dimension``) and, when closed, its closing key (so that
    ``times`` has one more entry than the keys, as :class:`~tcbviz.HermiteSpline` takes).

    Raises
    ------
    GLTFError
        If the file holds no cubic-spline translation.
    """
    path = Path(path)
    document, buffers = _parse(path.read_bytes(), path.parent)
    for animation in document.get("animations", []):
        for channel in animation.get("channels", []):
            sampler = animation["samplers"][channel["sampler"]]
            if (
                channel.get("target", {}).get("path") != "translation"
                or sampler.get("interpolation") != "CUBICSPLINE"
            ):
                continue
            times = _accessor(document, buffers, sampler["input"], 1)
            triples = _accessor(document, buffers, sampler["output"], 3).reshape(len(times), 3, 3)
            node = document["nodes"][channel["target"]["node"]]
            info = node.get("extras", {}).get("tcbviz", {})
            dim = int(info.get("dimension", 3))
            incoming, values, outgoing = (triples[:, k, :dim] for k in range(3))
            closed = bool(info.get("closed", False))
            if closed:  # the closing key repeats key 0: HermiteSpline takes n points, n + 1 times
                # key 0's incoming tangent is the closing key's (its own slot holds glTF's 0)
                incoming = np.vstack([incoming[-1:], incoming[1:-1]])
                return times, values[:-1], incoming, outgoing[:-1], True
            return times, values, incoming, outgoing, False
    raise GLTFError(f"{path}: no animation with a CUBICSPLINE translation")
