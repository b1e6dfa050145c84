"""Reading a ``CUBICSPLINE`` curve back from a ``.gltf`` or ``.glb`` someone else wrote.

A glTF file is input like a key file, and is guarded as one: the file itself and every
buffer it names are read through :func:`tcbviz._files.read_regular` (regular files only, no
FIFO opened, no device read, a size cap). A buffer's URI is either a base64 ``data:`` URI or
a relative path inside the glTF file's own folder: an absolute path, a ``..`` step, another
scheme, or a symbolic link on the way is refused, so a crafted ``.gltf`` cannot make tcbviz
read (and a key-table export then leak) a file elsewhere. The document's structure is
checked field by field: a malformed file is a :class:`~tcbviz.export.GLTFError` naming
the field, never a Python traceback.
"""

from __future__ import annotations

import base64
import binascii
import json
import struct
import urllib.parse
from pathlib import Path, PurePosixPath
from typing import Any

import numpy as np

from tcbviz._files import FileRefused, confined, read_regular
from tcbviz.export._gltf import _BIN_CHUNK, _FLOAT, _JSON_CHUNK, GLTFError

#: The largest glTF file or buffer read, as for key files.
MAX_BYTES = 256 * 2**20
_REQUIRED = object()


def _field(obj: Any, key: str, kinds: type | tuple[type, ...], where: str, default: Any = _REQUIRED) -> Any:
    """``obj[key]``, checked to be of ``kinds`` (a bool is never a number)."""
    if not isinstance(obj, dict):
        raise GLTFError(f"{where} must be a JSON object; got {_json_kind(obj)}")
    if key not in obj:
        if default is _REQUIRED:
            raise GLTFError(f"{where} has no {key!r}")
        return default
    value = obj[key]
    kinds = kinds if isinstance(kinds, tuple) else (kinds,)
    if not isinstance(value, kinds) or (isinstance(value, bool) and bool not in kinds):
        wanted = " or ".join(_json_kind(k) for k in kinds)
        raise GLTFError(f"{where}.{key} must be {wanted}; got {_json_kind(value)} {_short(value)}")
    return value


def _item(items: list[Any], index: int, where: str) -> Any:
    if not 0 <= index < len(items):
        raise GLTFError(f"{where} is {index}, but there are {len(items)}")
    return items[index]


def _count(obj: Any, key: str, where: str, default: Any = _REQUIRED) -> int:
    value = _field(obj, key, int, where, default)
    if value < 0:
        raise GLTFError(f"{where}.{key} must not be negative; got {value}")
    return value


def _json_kind(value: Any) -> str:
    names = {dict: "an object", list: "an array", str: "a string", int: "a whole number",
             float: "a number", bool: "true or false", type(None): "null"}  # fmt: skip
    if isinstance(value, type):
        return names.get(value, value.__name__)
    return names.get(type(value), type(value).__name__)


def _short(value: Any) -> str:
    text = json.dumps(value) if not isinstance(value, (bytes, bytearray)) else repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _json(blob: bytes, what: str) -> Any:
    try:
        return json.loads(blob)
    except RecursionError:
        raise GLTFError(f"{what}: nested too deeply") from None
    except (ValueError, UnicodeDecodeError) as exc:
        raise GLTFError(f"{what}: not valid JSON: {exc}") from None


def _parse_glb(data: bytes) -> tuple[Any, list[bytes]]:
    if len(data) < 20:
        raise GLTFError("a .glb shorter than its header")
    _, version, total = struct.unpack_from("<III", data)
    if version != 2:
        raise GLTFError(f"glTF version {version}; tcbviz reads glTF 2")
    if total != len(data):
        raise GLTFError(f"the .glb header says {total} bytes, the file has {len(data)}: truncated?")
    length, kind = struct.unpack_from("<II", data, 12)
    if kind != _JSON_CHUNK or 20 + length > len(data):
        raise GLTFError("the first chunk of the .glb is not a whole JSON chunk")
    document = _json(data[20 : 20 + length], "the .glb's JSON chunk")
    buffers = []
    at = 20 + length
    if at + 8 <= len(data):
        bin_length, bin_kind = struct.unpack_from("<II", data, at)
        if bin_kind == _BIN_CHUNK:
            buffers.append(data[at + 8 : at + 8 + bin_length])
    return document, buffers


def _data_uri(uri: str, where: str) -> bytes:
    header, comma, payload = uri.partition(",")
    if not comma or not header.endswith(";base64"):
        raise GLTFError(f"{where} is a data URI without a base64 payload")
    try:
        return base64.b64decode(payload, validate=True)
    except binascii.Error as exc:
        raise GLTFError(f"{where} is not valid base64: {exc}") from None


def _buffer_file(folder: Path, uri: str, where: str) -> bytes:
    """A buffer named by a relative URI, read only from inside ``folder``."""
    parts = urllib.parse.urlsplit(uri)
    if parts.scheme or parts.netloc:
        raise GLTFError(
            f"{where} {_short(uri)} names another place; tcbviz reads buffers beside the file only"
        )
    relative = PurePosixPath(urllib.parse.unquote(parts.path))
    if not relative.parts or relative.is_absolute() or ".." in relative.parts or "\\" in str(relative):
        raise GLTFError(
            f"{where} {_short(uri)} is not a path inside the glTF file's folder; tcbviz reads no "
            "buffer elsewhere (no absolute path, no '..')"
        )
    path = folder.joinpath(*relative.parts)
    try:
        confined(folder, path, include_root=False)
        return read_regular(path, MAX_BYTES, what="glTF buffer", follow_symlinks=False)
    except FileRefused as exc:
        raise GLTFError(f"{where} {_short(uri)}: {exc}") from None


def _parse(data: bytes, folder: Path) -> tuple[dict[str, Any], list[bytes]]:
    """The JSON document and its buffers, in order."""
    if data[:4] == b"glTF":
        document, buffers = _parse_glb(data)
    else:
        document, buffers = _json(data, "neither a .glb nor glTF JSON"), []
    if not isinstance(document, dict):
        raise GLTFError(f"the glTF document must be a JSON object; got {_json_kind(document)}")
    for i, buffer in enumerate(_field(document, "buffers", list, "the document", [])):
        where = f"buffers[{i}]"
        uri = _field(buffer, "uri", str, where, None)
        if uri is None:
            if not (i == 0 and buffers):
                raise GLTFError(f"{where} has no uri and is not the .glb's binary chunk")
            continue
        buffers.append(
            _data_uri(uri, f"{where}.uri")
            if uri.startswith("data:")
            else _buffer_file(folder, uri, f"{where}.uri")
        )
    return document, buffers


def _accessor(document: dict[str, Any], buffers: list[bytes], index: int, width: int) -> np.ndarray:
    accessors = _field(document, "accessors", list, "the document")
    where = f"accessors[{index}]"
    accessor = _item(accessors, index, "an accessor index")
    if _field(accessor, "componentType", int, where) != _FLOAT:
        raise GLTFError(f"{where} is not float32")
    views = _field(document, "bufferViews", list, "the document")
    view_index = _count(accessor, "bufferView", where)
    view = _item(views, view_index, f"{where}.bufferView")
    view_where = f"bufferViews[{view_index}]"
    buffer = _item(buffers, _count(view, "buffer", view_where), f"{view_where}.buffer")
    start = _count(view, "byteOffset", view_where, 0) + _count(accessor, "byteOffset", where, 0)
    count = _count(accessor, "count", where)
    if start + 4 * count * width > len(buffer):
        raise GLTFError(f"{where} reaches past the end of its buffer ({len(buffer)} bytes)")
    values = np.frombuffer(buffer, dtype="<f4", count=count * width, offset=start).astype(np.float64)
    if not np.isfinite(values).all():
        raise GLTFError(f"{where} holds a value that is not finite")
    return values.reshape(count, width) if width > 1 else values


def _dimension(info: Any, where: str) -> int:
    dim = _field(info, "dimension", int, where, 3)
    if not 1 <= dim <= 3:
        raise GLTFError(f"{where}.dimension must be 1, 2 or 3; got {dim}")
    return dim


def read(path: str | Path) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, bool]:
    """See :func:`tcbviz.export.read_gltf`."""
    path = Path(path)
    try:
        blob = read_regular(path, MAX_BYTES, what="glTF file")
    except FileRefused as exc:
        raise GLTFError(str(exc)) from None
    try:
        document, buffers = _parse(blob, path.parent)
        found = _first_curve(document, buffers)
    except GLTFError as exc:
        raise GLTFError(f"{path}: {exc}") from None
    if found is None:
        raise GLTFError(f"{path}: no animation with a CUBICSPLINE translation")
    return found


def _first_curve(document: dict[str, Any], buffers: list[bytes]) -> Any:
    for a, animation in enumerate(_field(document, "animations", list, "the document", [])):
        where = f"animations[{a}]"
        samplers = _field(animation, "samplers", list, where)
        for c, channel in enumerate(_field(animation, "channels", list, where)):
            sampler = _item(
                samplers,
                _count(channel, "sampler", f"{where}.channels[{c}]"),
                f"{where}.channels[{c}].sampler",
            )
            target = _field(channel, "target", dict, f"{where}.channels[{c}]")
            if _field(target, "path", str, f"{where}.channels[{c}].target", "") != "translation":
                continue
            if _field(sampler, "interpolation", str, f"{where}.samplers", "LINEAR") != "CUBICSPLINE":
                continue
            return _curve(document, buffers, sampler, target)
    return None


def _curve(document: dict[str, Any], buffers: list[bytes], sampler: Any, target: Any) -> Any:
    times = _accessor(document, buffers, _count(sampler, "input", "the sampler"), 1)
    output = _accessor(document, buffers, _count(sampler, "output", "the sampler"), 3)
    if len(output) != 3 * len(times) or len(times) < 2:
        raise GLTFError(
            f"the sampler has {len(times)} times and {len(output)} outputs; CUBICSPLINE needs at "
            "least 2 times and three outputs (in-tangent, value, out-tangent) per time"
        )
    triples = output.reshape(len(times), 3, 3)
    nodes = _field(document, "nodes", list, "the document")
    node_index = _count(target, "node", "the channel's target")
    node = _item(nodes, node_index, "the channel's target node")
    extras = _field(node, "extras", dict, f"nodes[{node_index}]", {})
    info = _field(extras, "tcbviz", dict, f"nodes[{node_index}].extras", {})
    where = f"nodes[{node_index}].extras.tcbviz"
    dim = _dimension(info, where)
    incoming, values, outgoing = (triples[:, k, :dim] for k in range(3))
    times = times + float(_field(info, "time_offset", (int, float), where, 0))
    if _field(info, "closed", bool, where, False):
        # the closing key repeats key 0: HermiteSpline takes n points, n + 1 times; key 0's
        # incoming tangent is the closing key's (its own slot holds glTF's 0)
        incoming = np.vstack([incoming[-1:], incoming[1:-1]])
        return times, values[:-1], incoming, outgoing[:-1], True
    return times, values, incoming, outgoing, False
