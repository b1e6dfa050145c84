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

import json
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from tcbviz import keyfile
from tcbviz.conformance.identify import HermiteKeys, IdentifyError, keys_from_samples

__all__ = ["read_input"]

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


def read_input(
    path: str | Path, key_times: Sequence[float] | None = None, closed: bool = False
) -> HermiteKeys:
    """The keys of a key table, or the keys fitted to samples, from ``path`` (.csv or .json)."""
    path = Path(path)
    try:
        text = keyfile._decode(path, keyfile._read_bytes(path))
    except keyfile.KeyFileError as exc:
        raise IdentifyError(str(exc)) from None
    if path.suffix.lower() == ".json":
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise IdentifyError(f"{path}: not valid JSON: {exc}") from None
        missing = [
            k
            for k in ("times", "values", "incoming", "outgoing")
            if not isinstance(data, dict) or k not in data
        ]
        if missing:
            raise IdentifyError(f"{path}: a key table needs {', '.join(missing)}")
        try:
            return HermiteKeys.of(
                data["times"], data["values"], data["incoming"], data["outgoing"],
                closed=bool(data.get("closed", closed)), source=f"key table {path.name}",
            )  # fmt: skip
        except (TypeError, ValueError) as exc:
            raise IdentifyError(f"{path}: {exc}") from None
    if path.suffix.lower() != ".csv":
        raise IdentifyError(f"{path}: unknown kind of file {path.suffix!r}; use .csv or .json")
    columns = _table(path, text)
    values = _coordinates(path, columns)
    if values is None:
        raise IdentifyError(f"{path}: no coordinate columns (x, y, z)")
    incoming, outgoing = _coordinates(path, columns, "in_"), _coordinates(path, columns, "out_")
    if incoming is not None or outgoing is not None:
        if (
            incoming is None
            or outgoing is None
            or incoming.shape != values.shape
            or outgoing.shape != values.shape
        ):
            raise IdentifyError(f"{path}: a key table needs in_ and out_ columns for each of x, y, z it has")
        if key_times is not None:
            raise IdentifyError("--key-times is for samples; a key table's rows are the keys")
        times = columns["t"]
        if closed:
            raise IdentifyError(f"{path}: a closed key table is read from JSON (it needs n + 1 times)")
        return HermiteKeys.of(times, values, incoming, outgoing, source=f"key table {path.name}")
    if key_times is None:
        if "key" not in columns:
            raise IdentifyError(
                f"{path}: samples need their key times: a 'key' column (1 on a key's row) or --key-times"
            )
        key_times = columns["t"][columns["key"] != 0]
    return keys_from_samples(columns["t"], values, np.asarray(key_times, dtype=np.float64), closed=closed)
