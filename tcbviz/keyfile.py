"""Reading a user's key frames from a CSV or JSON file for ``tcbviz plot``.

CSV
    A header row naming the columns, then one key per row. ``t`` (or ``time``) is the key
    time; ``tension``, ``continuity`` and ``bias`` are per-key parameters; every other
    column is a coordinate, in the order given (``x,y`` or ``x,y,z``). Lines starting with
    ``#`` and blank lines are skipped. Example::

        t,x,y,tension
        0,14,256,0
        1,14,86,0
        2,142,86,0.5

JSON
    An object with ``points`` (a list of coordinate lists) and optionally ``times``,
    ``tension``, ``continuity``, ``bias`` (a number or one per key), ``rule``, ``ends`` and
    ``match_speed``, named as :class:`~tcbviz.TCBSpline` names them. Example::

        {"points": [[14, 256], [14, 86], [142, 86]], "times": [0, 1, 3], "bias": 0.5}
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from typing import Any

__all__ = ["KeyFileError", "read_keys"]

PARAMETERS = ("tension", "continuity", "bias")
TIME_COLUMNS = ("t", "time")
JSON_FIELDS = ("points", "times", *PARAMETERS, "rule", "ends", "match_speed")


class KeyFileError(ValueError):
    """A key file that cannot be read; the message names the file and the line or field."""


def read_keys(path: str | Path) -> dict[str, Any]:
    """Read key frames as keyword arguments of :class:`~tcbviz.TCBSpline`.

    Parameters
    ----------
    path : str or Path
        A ``.csv`` or ``.json`` file (see the module docstring for the formats).

    Returns
    -------
    dict
        ``points`` and whatever else the file gives (``times``, ``tension``, ...).

    Raises
    ------
    KeyFileError
        If the file is missing, unreadable, of an unknown kind or malformed; the message
        names the line (CSV) or field (JSON).
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise KeyFileError(f"{path}: no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise KeyFileError(f"{path}: cannot read it: {exc}") from None
    suffix = path.suffix.lower()
    if suffix == ".csv":
        return _read_csv(path, text)
    if suffix == ".json":
        return _read_json(path, text)
    raise KeyFileError(f"{path}: unknown kind of key file {suffix!r}; use .csv or .json")


def _read_csv(path: Path, text: str) -> dict[str, Any]:
    rows = [
        (number, row)
        for number, row in enumerate(csv.reader(text.splitlines()), start=1)
        if row and not row[0].lstrip().startswith("#") and any(c.strip() for c in row)
    ]
    if not rows:
        raise KeyFileError(f"{path}: empty: expected a header row such as 't,x,y'")
    header_line, header = rows[0]
    names = [c.strip().lower() for c in header]
    for i, name in enumerate(names):
        if not name:
            raise KeyFileError(f"{path} line {header_line}: column {i + 1} of the header has no name")
        if names.index(name) != i:
            raise KeyFileError(f"{path} line {header_line}: column {name!r} appears twice")
    coordinates = [n for n in names if n not in (*TIME_COLUMNS, *PARAMETERS)]
    if not coordinates:
        raise KeyFileError(
            f"{path} line {header_line}: no coordinate columns in the header {header!r}; "
            "expected e.g. 't,x,y'"
        )
    columns: dict[str, list[float]] = {n: [] for n in names}
    for number, row in rows[1:]:
        if len(row) != len(names):
            raise KeyFileError(f"{path} line {number}: {len(row)} fields, but the header has {len(names)}")
        for name, cell in zip(names, row):
            try:
                value = float(cell)
            except ValueError:
                raise KeyFileError(
                    f"{path} line {number}: column {name!r} is {cell.strip()!r}, not a number"
                ) from None
            if not math.isfinite(value):
                raise KeyFileError(f"{path} line {number}: column {name!r} is {value}, not finite")
            columns[name].append(value)
    if len(rows) - 1 < 2:
        raise KeyFileError(f"{path}: {len(rows) - 1} key rows; a spline needs at least 2")
    keys: dict[str, Any] = {"points": [list(p) for p in zip(*(columns[n] for n in coordinates))]}
    for name in TIME_COLUMNS:
        if name in columns:
            keys["times"] = columns[name]
    for name in PARAMETERS:
        if name in columns:
            keys[name] = columns[name]
    return keys


def _read_json(path: Path, text: str) -> dict[str, Any]:
    try:
        document = json.loads(text)
    except json.JSONDecodeError as exc:
        raise KeyFileError(
            f"{path} line {exc.lineno} column {exc.colno}: not valid JSON: {exc.msg}"
        ) from None
    if not isinstance(document, dict):
        raise KeyFileError(
            f"{path}: expected a JSON object with a 'points' field, got a {type(document).__name__}"
        )
    unknown = sorted(set(document) - set(JSON_FIELDS))
    if unknown:
        raise KeyFileError(f"{path}: unknown field {unknown[0]!r}; the fields are {', '.join(JSON_FIELDS)}")
    if "points" not in document:
        raise KeyFileError(f"{path}: field 'points' is missing")
    if not isinstance(document["points"], list):
        raise KeyFileError(f"{path}: field 'points' must be a list of coordinate lists")
    return dict(document)
