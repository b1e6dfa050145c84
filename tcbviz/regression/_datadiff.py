"""Comparing the data behind two renderings of a figure: numbers to a tolerance, the rest exactly.

The data are JSON-like trees (dicts, lists, numbers, strings) as :func:`tcbviz.rendering.figure_data`
and :func:`tcbviz.rendering.mesh_data` produce them. Lists of numbers are compared as arrays.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

import numpy as np

#: Per-number tolerance of the data layer: ``|a - b| <= ATOL + RTOL * |b|``.
RTOL = 1e-9
ATOL = 1e-9
#: What the data layer records: every number rounded to this many significant digits, and
#: numbers below ``ZERO`` in magnitude recorded as 0. The last bits of a float differ between
#: CPUs (an SVD through OpenBLAS, a SIMD sum) and must not reach a committed file; 12 digits
#: keep a thousand times more precision than the comparison tolerance looks at.
DIGITS = 12
ZERO = 1e-12


def _rounded(value: float) -> float:
    if abs(value) < ZERO:
        return 0.0
    return float(f"{value:.{DIGITS}g}")


def canonical(tree: Any) -> Any:
    """A JSON-like tree with every float rounded as the data layer records it (see :data:`DIGITS`).

    Integers, strings, booleans and None are kept; tuples become lists.
    """
    if isinstance(tree, dict):
        return {key: canonical(value) for key, value in tree.items()}
    if isinstance(tree, (list, tuple)):
        return [canonical(value) for value in tree]
    if isinstance(tree, float):
        return _rounded(tree)
    return tree


#: How a recorded data file holds a number JSON cannot: NaN (a broken line, matplotlib's
#: idiom) and the infinities, as ``{"$float": "nan"}``, ``"inf"`` or ``"-inf"``. No data
#: tree has a mapping of that one key otherwise, so the record reads back unambiguously.
NONFINITE = "$float"


def to_json(tree: Any) -> Any:
    """A data tree JSON can hold: every non-finite float as a :data:`NONFINITE` mapping."""
    if isinstance(tree, dict):
        return {key: to_json(value) for key, value in tree.items()}
    if isinstance(tree, (list, tuple)):
        return [to_json(value) for value in tree]
    if isinstance(tree, float) and not math.isfinite(tree):
        return {NONFINITE: "nan" if math.isnan(tree) else ("inf" if tree > 0 else "-inf")}
    return tree


def from_json(tree: Any) -> Any:
    """The inverse of :func:`to_json`."""
    if isinstance(tree, dict):
        if len(tree) == 1 and tree.get(NONFINITE) in ("nan", "inf", "-inf"):
            return float(tree[NONFINITE])
        return {key: from_json(value) for key, value in tree.items()}
    if isinstance(tree, list):
        return [from_json(value) for value in tree]
    return tree


@dataclass(frozen=True)
class DataDiff:
    """How the data behind two renderings differ.

    Attributes
    ----------
    compared : int
        Numbers and strings compared.
    mismatches : int
        How many of them differ beyond the tolerance (structure changes count once each).
    max_abs : float
        Largest absolute difference among the numbers, scalars and arrays alike (NaN
        against NaN is no difference; a finite number against a non-finite one is ``inf``).
    details : list of str
        The first differences, each as ``path: baseline -> result``.
    numbers_differing : int
        How many of the mismatches are numbers (the rest are texts, flags or structure).
    """

    compared: int
    mismatches: int
    max_abs: float
    details: list[str] = field(default_factory=list)
    numbers_differing: int = 0

    @property
    def equal(self) -> bool:
        return self.mismatches == 0


def _walk(expected: Any, actual: Any, path: str) -> Iterator[tuple[str, Any, Any]]:
    """Pairs of leaves (or mismatched structure) of two JSON-like trees."""
    if isinstance(expected, dict) and isinstance(actual, dict):
        for key in sorted(set(expected) | set(actual)):
            sub = f"{path}.{key}" if path else key
            if key not in expected or key not in actual:
                yield sub, expected.get(key, "<absent>"), actual.get(key, "<absent>")
            else:
                yield from _walk(expected[key], actual[key], sub)
    elif isinstance(expected, list) and isinstance(actual, list):
        numeric = _as_numeric(expected), _as_numeric(actual)
        if numeric[0] is not None and numeric[1] is not None:
            yield path, numeric[0], numeric[1]
        elif len(expected) != len(actual):
            yield path, f"<{len(expected)} items>", f"<{len(actual)} items>"
        else:
            for i, (e, a) in enumerate(zip(expected, actual)):
                yield from _walk(e, a, f"{path}[{i}]")
    else:
        yield path, expected, actual


def _as_numeric(values: list[Any]) -> np.ndarray | None:
    """A list of numbers (or of equal-length lists of numbers) as an array, else None."""
    if not values:
        return np.zeros(0)
    try:
        array = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError):
        return None
    return array if array.dtype == np.float64 else None


def compare_data(
    expected: dict[str, Any],
    actual: dict[str, Any],
    rtol: float = RTOL,
    atol: float = ATOL,
    limit: int = 20,
) -> DataDiff:
    """Compare two figures' data: numbers to ``atol + rtol * |expected|``, the rest exactly."""
    compared = mismatches = numbers = 0
    max_abs = 0.0
    details: list[str] = []
    for path, e, a in _walk(expected, actual, ""):
        if isinstance(e, np.ndarray) and isinstance(a, np.ndarray):
            if e.shape != a.shape:
                mismatches += 1
                compared += 1
                details.append(f"{path}: shape {e.shape} -> {a.shape}")
                continue
            compared += e.size
            if not e.size:
                continue
            delta, bad = _differences(e, a, rtol, atol)
            max_abs = max(max_abs, float(delta.max()))
            if bad.any():
                mismatches += int(bad.sum())
                numbers += int(bad.sum())
                for index in np.argwhere(bad)[: max(0, limit - len(details))]:
                    where = "".join(f"[{i}]" for i in index)
                    details.append(f"{path}{where}: {float(e[tuple(index)])!r} -> {float(a[tuple(index)])!r}")
            continue
        compared += 1
        same = e == a
        both_numbers = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in (e, a))
        if both_numbers:
            delta, bad = _differences(np.float64(e), np.float64(a), rtol, atol)
            max_abs = max(max_abs, float(delta))
            same = not bool(bad) if isinstance(e, float) or isinstance(a, float) else e == a
        if not same:
            mismatches += 1
            numbers += both_numbers
            if len(details) < limit:
                details.append(f"{path}: {e!r} -> {a!r}")
    return DataDiff(compared, mismatches, max_abs, details, numbers)


def _differences(e: Any, a: Any, rtol: float, atol: float) -> tuple[Any, Any]:
    """``|e - a|`` (0 where both are the same NaN or infinity, ``inf`` where one is not
    finite) and where it exceeds ``atol + rtol * |e|``."""
    with np.errstate(invalid="ignore", over="ignore"):
        alike = (e == a) | (np.isnan(e) & np.isnan(a))
        delta = np.where(alike, 0.0, np.abs(e - a))
        delta = np.where(np.isnan(delta), np.inf, delta)
        finite = np.isfinite(e) & np.isfinite(a)  # a non-finite number matches only itself
        bad = ~alike & ~(finite & (delta <= atol + rtol * np.abs(e)))
    return delta, bad


def describe_data(data: DataDiff) -> str:
    """``N of M values differ`` and what kind: the largest numeric difference when numbers
    differ, else that texts or the structure do (a number's "largest by" would mislead)."""
    head = f"{data.mismatches} of {data.compared} values differ"
    if data.numbers_differing:
        return f"{head} (largest by {data.max_abs:.3g})"
    return f"{head} (texts, flags or structure; no number beyond the tolerance)"
