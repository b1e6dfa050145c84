"""Reading what ``tcbviz identify`` takes: a key table, or dense samples of a curve.

Key table (CSV)
    ``t,x[,y[,z]],in_x[,in_y[,in_z]],out_x[,out_y[,out_z]]``: per key its time, value and
    incoming and outgoing velocity dX/dt (per second, as glTF, Unity and Unreal store them).
    The first key's ``in_*`` and the last key's ``out_*`` are not used; leave them 0.
Key table (JSON)
    ``{"times": [...], "values": [[...], ...], "incoming": [[...], ...], "outgoing": [[...], ...],
    "closed": false}``; a closed curve has one more time than keys (the return to the first).
Samples (CSV)
    ``t,x[,y[,z]]`` with the key times given by a ``key`` column (1 on a key's row, else 0)
    or by ``--key-times``.

The CSV grammar (numbers, comments, byte-order mark, FIFOs and devices refused) is the key
files' (:mod:`tcbviz.keyfile`).
"""

from __future__ import annotations

import csv
import io
import json
import re
from collections.abc import Sequence
from pathlib import Path
from typing import NamedTuple

import numpy as np

from tcbviz import keyfile
from tcbviz.conformance._identify import IdentifyError
from tcbviz.conformance._observed import ObservedKeys, keys_from_samples

_COORDS = ("x", "y", "z")
#: Every column a table tcbviz reads may have: what ``tcbviz export`` writes (x, y, z or, past
#: three coordinates, c0, c1, ...; in_ and out_ velocities; left_ and right_ Bézier handles
#: with their times) and the samples' ``key``.
_COLUMN = re.compile(r"t|time|key|left_t|right_t|(?:(?:in|out|left|right)_)?(?:[xyz]|c(?:0|[1-9][0-9]*))")


def _table(path: Path, text: str) -> dict[str, np.ndarray]:
    rows = keyfile._csv_rows(path, text)
    if not rows:
        raise IdentifyError(f"{path}: empty: expected a header row such as 't,x,y'")
    header_line, header = rows[0]
    names = [c.strip().lower() for c in header]
    for i, name in enumerate(names):
        if not _COLUMN.fullmatch(name):
            raise IdentifyError(
                f"{path} line {header_line}: unknown column {name!r} (column {i + 1}); tcbviz reads "
                "t, x, y, z (or c0, c1, ...), in_x.., out_x.. (a key table), left_t, left_x.., "
                "right_t, right_x.. (Bézier keys) or t, x, y, z and key (samples)"
            )
        if names.index(name) != i:
            raise IdentifyError(f"{path} line {header_line}: column {name!r} appears twice")
    for number, row in rows[1:]:
        if len(row) != len(names):
            raise IdentifyError(f"{path} line {number}: {len(row)} fields, but the header has {len(names)}")
    lines = [number for number, _ in rows[1:]]
    columns = {}
    for i, name in enumerate(names):
        texts = [row[i] for _, row in rows[1:]]
        try:
            keyfile._locate_bad_cell(path, name, texts, lines)
        except keyfile.KeyFileError as exc:
            raise IdentifyError(str(exc)) from None
        columns["t" if name == "time" else name] = np.array([float(x) for x in texts])
    if "t" not in columns:
        raise IdentifyError(f"{path} line {header_line}: no time column (t)")
    return columns


def _coordinates(path: Path, columns: dict[str, np.ndarray], prefix: str = "") -> np.ndarray | None:
    """The coordinate columns with ``prefix``: x[, y[, z]] or c0, c1, ... (as export writes
    more than three), as an (n, d) array; None when there are none."""
    present = [c for c in _COORDS if prefix + c in columns]
    numbered = sorted(
        int(name[len(prefix) + 1 :]) for name in columns if re.fullmatch(re.escape(prefix) + r"c[0-9]+", name)
    )
    if present and numbered:
        raise IdentifyError(
            f"{path}: columns {prefix}x.. and {prefix}c0..: use one naming of the coordinates"
        )
    if numbered:
        if numbered != list(range(len(numbered))):
            raise IdentifyError(f"{path}: columns {prefix}c{numbered}: number them c0, c1, ... without gaps")
        return np.stack([columns[f"{prefix}c{k}"] for k in numbered], axis=1)
    if not present:
        return None
    if present != list(_COORDS[: len(present)]):
        raise IdentifyError(f"{path}: columns {', '.join(prefix + c for c in present)}: use x, x,y or x,y,z")
    return np.stack([columns[prefix + c] for c in present], axis=1)


def _from_handles(path: Path, times, values, left_t, left, right_t, right) -> tuple[np.ndarray, np.ndarray]:
    """Velocities from Bézier handles: T^I = (P - left) / (t - left_t), T^O = (right - P) /
    (right_t - t), the slopes of the handles, the inverse of what ``tcbviz export --to
    bezier-*`` writes (a handle a third of a step away in time and a third of step times
    velocity in value)."""
    before, after = times - left_t, right_t - times
    if not (np.all(before > 0) and np.all(after > 0)):
        raise IdentifyError(
            f"{path}: every left handle must come before its key and every right handle after it"
        )
    with np.errstate(over="ignore", invalid="ignore"):
        incoming = (values - left) / before[:, None]
        outgoing = (right - values) / after[:, None]
    if not (np.isfinite(incoming).all() and np.isfinite(outgoing).all()):
        raise IdentifyError(f"{path}: the handles give velocities beyond float64; rescale the table")
    return incoming, outgoing


class RawKeys(NamedTuple):
    """A key table as read: ``times`` has one more entry than the keys when ``closed``."""

    times: np.ndarray
    values: np.ndarray
    incoming: np.ndarray
    outgoing: np.ndarray
    closed: bool


def _close(times: np.ndarray, values, incoming, outgoing, path: Path) -> RawKeys:
    """A table whose last row is the return to the first key, as n keys and n + 1 times."""
    if len(values) < 3:
        raise IdentifyError(f"{path}: a closed key table needs at least 3 rows (2 keys and the closing row)")
    if not np.array_equal(values[0], values[-1]):
        raise IdentifyError(
            f"{path}: closed, but the last row's value {values[-1].tolist()} is not the first key's "
            f"{values[0].tolist()}: the last row of a closed key table returns to the first key"
        )
    # key 0's incoming velocity is the closing row's (the first row's slot is unused, 0)
    incoming = np.vstack([incoming[-1:], incoming[1:-1]])
    return RawKeys(times, values[:-1], incoming, outgoing[:-1], True)


def _read_text(path: Path) -> str:
    """The file's text, read once, with the key files' checks (regular file, size, UTF-8)."""
    try:
        return keyfile._decode(path, keyfile._read_bytes(path))
    except keyfile.KeyFileError as exc:
        raise IdentifyError(str(exc)) from None


def _csv_header(text: str) -> list[str] | None:
    """The first row that is neither blank nor a comment (the rows after it are not parsed)."""
    reader = csv.reader(io.StringIO(text, newline=""))
    try:
        for row in reader:
            first = row[0].lstrip() if row else ""
            if first[:1] != "#" and (first or "".join(row).strip()):
                return row
    except csv.Error:  # the reader that parses the file will say where
        return None
    return None


def is_key_table(path: str | Path, text: str | None = None) -> bool:
    """Whether ``path`` (whose ``text`` may be given) holds Hermite keys, not TCB key frames.

    A glTF file does; a JSON object does when it has ``incoming``; a CSV file when its header
    names an ``in_`` or ``out_`` column (only the header is parsed, so a million-key file
    costs one read, not two parses).
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix in (".gltf", ".glb"):
        return True
    if text is None:
        try:
            text = _read_text(path)
        except IdentifyError:
            return False  # the key-file reader will say what is wrong
    if suffix == ".json":
        try:
            data = json.loads(text)
        except (ValueError, RecursionError):  # the key-file reader will say what is wrong
            return False
        return isinstance(data, dict) and ("incoming" in data or "left" in data)
    header = _csv_header(text)
    return bool(header) and any(
        c.strip().lower().startswith(("in_", "out_", "left_", "right_")) for c in header
    )


def read_key_table(path: str | Path, closed: bool | None = None, text: str | None = None) -> RawKeys:
    """Hermite keys from a key table (.csv, .json) or a glTF file's CUBICSPLINE translation.

    ``closed`` says whether a CSV table's last row is the return to its first key (JSON and
    glTF files say so themselves; ``None`` takes their word, or open for CSV). ``text`` is
    the file's text when the caller has read it already.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix in (".gltf", ".glb"):
        return _gltf_keys(path)
    if text is None:
        text = _read_text(path)
    if suffix == ".json":
        return _json_keys(path, text, closed)
    if suffix != ".csv":
        raise IdentifyError(f"{path}: unknown kind of file {path.suffix!r}; use .csv, .json, .gltf or .glb")
    columns = _table(path, text)
    values = _coordinates(path, columns)
    if values is None:
        raise IdentifyError(f"{path}: no coordinate columns (x, y, z)")
    if "left_t" in columns or "right_t" in columns:
        left, right = _coordinates(path, columns, "left_"), _coordinates(path, columns, "right_")
        if (
            "left_t" not in columns
            or "right_t" not in columns
            or left is None
            or right is None
            or not (left.shape == right.shape == values.shape)
        ):
            raise IdentifyError(
                f"{path}: Bézier keys need left_t, right_t and left_ and right_ columns for each coordinate"
            )
        incoming, outgoing = _from_handles(
            path, columns["t"], values, columns["left_t"], left, columns["right_t"], right
        )
    else:
        incoming, outgoing = _coordinates(path, columns, "in_"), _coordinates(path, columns, "out_")
    if incoming is None or outgoing is None or not incoming.shape == outgoing.shape == values.shape:
        raise IdentifyError(f"{path}: a key table needs in_ and out_ columns for each of x, y, z it has")
    if closed:
        return _close(columns["t"], values, incoming, outgoing, path)
    return RawKeys(columns["t"], values, incoming, outgoing, False)


def _gltf_keys(path: Path) -> RawKeys:
    """A glTF file's CUBICSPLINE translation as Hermite keys."""
    from tcbviz.export._gltf import GLTFError, read_gltf

    try:
        times, values, incoming, outgoing, is_closed = read_gltf(path)
    except OSError as exc:
        raise IdentifyError(f"{path}: cannot read it: {exc.strerror or exc}") from None
    except GLTFError as exc:  # its message starts with the path
        raise IdentifyError(str(exc)) from None
    return RawKeys(times, values, incoming, outgoing, is_closed)


def _json_keys(path: Path, text: str, closed: bool | None) -> RawKeys:
    """A JSON key table (times, values, incoming, outgoing; optionally closed)."""
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise IdentifyError(f"{path}: not valid JSON: {exc}") from None
    if not isinstance(data, dict):
        raise IdentifyError(f"{path}: a key table is a JSON object with times, values, incoming, outgoing")
    if "left" in data:
        return _json_bezier(path, data, closed)
    missing = [k for k in ("times", "values", "incoming", "outgoing") if k not in data]
    if missing:
        raise IdentifyError(f"{path}: a key table needs {', '.join(missing)}")
    try:
        arrays = [np.asarray(data[k], dtype=np.float64) for k in ("times", "values", "incoming", "outgoing")]
    except (TypeError, ValueError) as exc:
        raise IdentifyError(f"{path}: the key table holds something that is not a number: {exc}") from None
    times, values, incoming, outgoing = (
        a if a.ndim != 1 or k == 0 else a[:, None] for k, a in enumerate(arrays)
    )
    if not (
        values.shape == incoming.shape == outgoing.shape and values.ndim == 2 and len(times) == len(values)
    ):
        raise IdentifyError(
            f"{path}: times, values, incoming and outgoing must have one row per key; got "
            f"{len(times)} times and values {values.shape}, incoming {incoming.shape}, "
            f"outgoing {outgoing.shape}"
        )
    if bool(data.get("closed", False) if closed is None else closed):
        return _close(times, values, incoming, outgoing, path)
    return RawKeys(times, values, incoming, outgoing, False)


def _json_bezier(path: Path, data: dict, closed: bool | None) -> RawKeys:
    """Bézier keys as ``tcbviz export --to bezier-json`` writes them (t, value, left_t, left,
    right_t, right)."""
    fields = ("t", "value", "left_t", "left", "right_t", "right")
    missing = [k for k in fields if k not in data]
    if missing:
        raise IdentifyError(f"{path}: Bézier keys need {', '.join(missing)}")
    try:
        arrays = [np.asarray(data[k], dtype=np.float64) for k in fields]
    except (TypeError, ValueError) as exc:
        raise IdentifyError(f"{path}: the key table holds something that is not a number: {exc}") from None
    times, values, left_t, left, right_t, right = (
        a[:, None] if a.ndim == 1 and k in (1, 3, 5) else a for k, a in enumerate(arrays)
    )
    rows = {len(a) for a in (times, values, left_t, left, right_t, right)}
    if len(rows) != 1 or not (
        values.ndim == 2 and values.shape == left.shape == right.shape and times.ndim == 1
    ):
        raise IdentifyError(f"{path}: t, value, left_t, left, right_t and right must have one row per key")
    if not all(np.isfinite(a).all() for a in arrays):
        raise IdentifyError(f"{path}: the key table holds a number that is not finite")
    incoming, outgoing = _from_handles(path, times, values, left_t, left, right_t, right)
    if bool(data.get("closed", False) if closed is None else closed):
        return _close(times, values, incoming, outgoing, path)
    return RawKeys(times, values, incoming, outgoing, False)


def read_input(
    path: str | Path, key_times: Sequence[float] | None = None, closed: bool = False
) -> ObservedKeys:
    """The keys of a key table or glTF file, or the keys fitted to samples, from ``path``."""
    path = Path(path)
    # read once: a FIFO, a device, a folder or bad text is refused before anything else
    text = None if path.suffix.lower() in (".gltf", ".glb") else _read_text(path)
    if is_key_table(path, text):
        if key_times is not None:
            raise IdentifyError("--key-times is for samples; a key table's rows are the keys")
        raw = read_key_table(path, closed or None, text)
        return ObservedKeys.of(
            raw.times,
            raw.values,
            raw.incoming,
            raw.outgoing,
            closed=raw.closed,
            source=f"key table {path.name}",
        )
    if path.suffix.lower() != ".csv":
        raise IdentifyError(f"{path}: unknown kind of file {path.suffix!r}; samples are read from .csv")
    columns = _table(path, text)  # type: ignore[arg-type]
    values = _coordinates(path, columns)
    if values is None:
        raise IdentifyError(f"{path}: no coordinate columns (x, y, z)")
    if any(k.startswith(("in_", "out_")) for k in columns):
        raise IdentifyError(f"{path}: a key table needs in_ and out_ columns for each of x, y, z it has")
    if key_times is None:
        if "key" not in columns:
            raise IdentifyError(
                f"{path}: samples need their key times: a 'key' column (1 on a key's row) or --key-times"
            )
        key_times = columns["t"][columns["key"] != 0]
    return keys_from_samples(columns["t"], values, np.asarray(key_times, dtype=np.float64), closed=closed)
