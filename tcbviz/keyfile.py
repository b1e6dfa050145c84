"""Reading a user's key frames from a CSV or JSON file for ``tcbviz plot``.

CSV
    A header row naming the columns, then one key per row. ``t`` (or ``time``) is the key
    time; ``x``, ``x,y`` or ``x,y,z`` are the coordinates; ``tension``, ``continuity`` and
    ``bias`` are per-key parameters. Column names are case-insensitive and may come in any
    order; any other name is an error (never a column silently dropped or taken for a
    coordinate). Lines starting with ``#`` and blank lines are skipped. The file may start
    with a UTF-8 byte-order mark, as spreadsheet programs write it. Example::

        t,x,y,tension
        0,14,256,0
        1,14,86,0
        2,142,86,0.5

JSON
    An object with ``points`` (a list of coordinate lists) and optionally ``times``,
    ``tension``, ``continuity``, ``bias`` (a number or one per key), ``rule``, ``ends`` and
    ``match_speed``, named as :class:`~tcbviz.TCBSpline` names them. Example::

        {"points": [[14, 256], [14, 86], [142, 86]], "times": [0, 1, 3], "bias": 0.5}

Closed curves
    A closed curve needs one time more than it has keys: when the loop returns to the first
    key. In either format, end the keys with a row that repeats the first point, at that
    time (:func:`close_loop` turns it into the closing time), or give the loop's period.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["KeyFileError", "close_loop", "read_keys"]

PARAMETERS = ("tension", "continuity", "bias")
TIME_COLUMNS = ("t", "time")
COORDINATES = ("x", "y", "z")
COLUMNS = (*TIME_COLUMNS, *COORDINATES, *PARAMETERS)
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
        text = path.read_text(encoding="utf-8-sig")  # a spreadsheet's byte-order mark is no column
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


def _csv_rows(path: Path, text: str) -> list[tuple[int, list[str]]]:
    """The non-blank, non-comment rows with their line numbers."""
    reader = csv.reader(text.splitlines())
    rows = []
    try:
        for row in reader:
            first = row[0].lstrip() if row else ""
            if first[:1] != "#" and (first or "".join(row).strip()):
                rows.append((reader.line_num, row))
    except csv.Error as exc:  # e.g. a field longer than the csv module's limit
        raise KeyFileError(f"{path} line {reader.line_num}: not valid CSV: {exc}") from None
    return rows


def _check_header(path: Path, line: int, names: list[str]) -> list[str]:
    """The coordinate columns of a header, after checking every name is known and unique."""
    for i, name in enumerate(names):
        if not name:
            raise KeyFileError(f"{path} line {line}: column {i + 1} of the header has no name")
        if names.index(name) != i:
            raise KeyFileError(f"{path} line {line}: column {name!r} appears twice")
        if name not in COLUMNS:
            raise KeyFileError(
                f"{path} line {line}: unknown column {name!r} (column {i + 1}); the columns are "
                "t (or time), x, y, z, tension, continuity and bias"
            )
    if all(n in names for n in TIME_COLUMNS):
        raise KeyFileError(
            f"{path} line {line}: both 't' and 'time' are given; which is the key time is ambiguous, keep one"
        )
    coordinates = [n for n in COORDINATES if n in names]
    if not coordinates:
        raise KeyFileError(f"{path} line {line}: no coordinate columns in the header; expected e.g. 't,x,y'")
    if coordinates != list(COORDINATES[: len(coordinates)]):
        raise KeyFileError(
            f"{path} line {line}: coordinates {', '.join(coordinates)} without "
            f"{', '.join(c for c in COORDINATES[: len(coordinates)] if c not in coordinates)}; "
            "use x, x,y or x,y,z"
        )
    return coordinates


def _locate_bad_cell(path: Path, name: str, texts: list[str], lines: list[int]) -> None:
    """Raise for the first cell of a column that is not a finite number."""
    for number, cell in zip(lines, texts):
        try:
            value = float(cell)
        except ValueError:
            raise KeyFileError(
                f"{path} line {number}: column {name!r} is {cell.strip()[:40]!r}, not a number"
            ) from None
        if not math.isfinite(value):
            raise KeyFileError(f"{path} line {number}: column {name!r} is {value}, not finite")


def _read_csv(path: Path, text: str) -> dict[str, Any]:
    rows = _csv_rows(path, text)
    if not rows:
        raise KeyFileError(f"{path}: empty: expected a header row such as 't,x,y'")
    header_line, header = rows[0]
    names = [c.strip().lower() for c in header]
    coordinates = _check_header(path, header_line, names)
    for number, row in rows[1:]:
        if len(row) != len(names):
            raise KeyFileError(f"{path} line {number}: {len(row)} fields, but the header has {len(names)}")
    cells = [row for _, row in rows[1:]]
    columns: dict[str, list[float]] = {}
    for i, name in enumerate(names):
        texts = [row[i] for row in cells]
        try:  # one conversion in C for the whole column; the slow search only on failure
            values = np.asarray(texts, dtype=np.str_).astype(np.float64)
        except ValueError:
            values = None
        if values is None or not np.isfinite(values).all():
            _locate_bad_cell(path, name, texts, [number for number, _ in rows[1:]])
        columns[name] = values.tolist()  # type: ignore[union-attr]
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
    except RecursionError:
        raise KeyFileError(f"{path}: not valid key JSON: nested too deeply") from None
    except ValueError as exc:  # an integer of more digits than Python converts (4,300)
        raise KeyFileError(f"{path}: not valid key JSON: {exc}") from None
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


def close_loop(keys: dict[str, Any], period: float | None, where: str) -> dict[str, Any]:
    """Give keys read for a closed curve the ``n + 1`` times it needs.

    If the last point repeats the first, that row is the loop's return: its time becomes
    the closing time and the row (with its parameters) is dropped. Otherwise ``period``,
    if given, sets the closing time ``times[0] + period``. Keys without times get the
    default ``0, 1, ..., n`` from :class:`~tcbviz.TCBSpline`.

    Raises
    ------
    KeyFileError
        If the keys have times, no repeated final row and no period; or the period is not
        a positive finite number.
    """
    keys = dict(keys)
    points = keys["points"]
    if period is not None and not (math.isfinite(period) and period > 0):
        raise KeyFileError(f"--period must be a positive number of time units; got {period!r}")
    if len(points) > 2 and points[-1] == points[0]:
        keys["points"] = points[:-1]
        for name in PARAMETERS:
            if isinstance(keys.get(name), list):
                keys[name] = keys[name][:-1]
        if "times" not in keys and period is not None:
            keys["times"] = [i * period / (len(points) - 1) for i in range(len(points))]
        return keys
    if "times" not in keys:
        if period is not None:
            keys["times"] = [i * period / len(points) for i in range(len(points) + 1)]
        return keys
    if period is None:
        raise KeyFileError(
            f"{where}: a closed curve needs one time more than its {len(points)} keys: when "
            "the loop returns to the first key. End the keys with a row that repeats the "
            "first point at that time, or give --period"
        )
    times = keys["times"]
    if isinstance(times, list) and times and isinstance(times[0], (int, float)):
        keys["times"] = [*times, times[0] + period]
    return keys
