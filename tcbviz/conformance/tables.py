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
from collections.abc import Sequence
from pathlib import Path
from typing import NamedTuple

import numpy as np

from tcbviz import keyfile
from tcbviz.conformance.identify import HermiteKeys, IdentifyError, keys_from_samples

_COORDS = ("x", "y", "z")
_COLUMNS = ("t", "time", *_COORDS, *(f"{s}_{c}" for s in ("in", "out") for c in _COORDS), "key")


def _table(path: Path, text: str) -> dict[str, np.ndarray]:
    rows = keyfile._csv_rows(path, text)
    if not rows:
        raise IdentifyError(f"{path}: empty: expected a header row such as 't,x,y'")
    header_line, header = rows[0]
    names = [c.strip().lower() for c in header]
    for i, name in enumerate(names):
        if name not in _COLUMNS:
            raise IdentifyError(
                f"{path} line {header_line}: unknown column {name!r} (column {i + 1}); identify reads "
                "t, x, y, z, in_x.., out_x.. (a key table) or t, x, y, z and key (samples)"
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
    present = [c for c in _COORDS if prefix + c in columns]
    if not present:
        return None
    if present != list(_COORDS[: len(present)]):
        raise IdentifyError(f"{path}: columns {', '.join(prefix + c for c in present)}: use x, x,y or x,y,z")
    return np.stack([columns[prefix + c] for c in present], axis=1)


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
    reader = csv.reader(io.StringIO(text))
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
        return isinstance(data, dict) and "incoming" in data
    header = _csv_header(text)
    return bool(header) and any(c.strip().lower().startswith(("in_", "out_")) for c in header)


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
    incoming, outgoing = _coordinates(path, columns, "in_"), _coordinates(path, columns, "out_")
    if values is None:
        raise IdentifyError(f"{path}: no coordinate columns (x, y, z)")
    if incoming is None or outgoing is None or not incoming.shape == outgoing.shape == values.shape:
        raise IdentifyError(f"{path}: a key table needs in_ and out_ columns for each of x, y, z it has")
    if closed:
        return _close(columns["t"], values, incoming, outgoing, path)
    return RawKeys(columns["t"], values, incoming, outgoing, False)


def _gltf_keys(path: Path) -> RawKeys:
    """A glTF file's CUBICSPLINE translation as Hermite keys."""
    from tcbviz.export.gltf import GLTFError, read_gltf

    try:
        times, values, incoming, outgoing, is_closed = read_gltf(path)
    except OSError as exc:
        raise IdentifyError(f"{path}: cannot read it: {exc.strerror or exc}") from None
    except (GLTFError, KeyError, IndexError, TypeError, ValueError) as exc:
        raise IdentifyError(f"{path}: not a glTF curve tcbviz can read: {exc}") from None
    return RawKeys(times, values, incoming, outgoing, is_closed)


def _json_keys(path: Path, text: str, closed: bool | None) -> RawKeys:
    """A JSON key table (times, values, incoming, outgoing; optionally closed)."""
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise IdentifyError(f"{path}: not valid JSON: {exc}") from None
    if not isinstance(data, dict):
        raise IdentifyError(f"{path}: a key table is a JSON object with times, values, incoming, outgoing")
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


def read_input(
    path: str | Path, key_times: Sequence[float] | None = None, closed: bool = False
) -> HermiteKeys:
    """The keys of a key table or glTF file, or the keys fitted to samples, from ``path``."""
    path = Path(path)
    # read once: a FIFO, a device, a folder or bad text is refused before anything else
    text = None if path.suffix.lower() in (".gltf", ".glb") else _read_text(path)
    if is_key_table(path, text):
        if key_times is not None:
            raise IdentifyError("--key-times is for samples; a key table's rows are the keys")
        raw = read_key_table(path, closed or None, text)
        return HermiteKeys.of(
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
