r"""A 2-D TCB curve as SVG: one ``<path>``, one cubic Bézier ``C`` command per segment.

Segment :math:`i` is written as the Bézier curve with control points :math:`P_i`,
:math:`P_i + \tfrac{\Delta_i}{3} T^O_i`, :math:`P_{i+1} - \tfrac{\Delta_i}{3} T^I_{i+1}`,
:math:`P_{i+1}` (:meth:`~tcbviz.HermiteSpline.bezier`): the same curve, not an approximation.
Every coordinate is the shortest decimal that reads back as the same float64. SVG's y axis
points down; by default (``y="up"``, the convention of tcbviz's figures) the file holds the
curve's :math:`-y`, so that it looks as plotted, and says so in a comment; ``y="down"``
writes :math:`y` as it is. The ``viewBox`` fits the curve itself (its exact Bézier bounding
box, overshoot between keys included), not just the keys.
"""

from __future__ import annotations

import math

from tcbviz import __version__
from tcbviz.core._hermite_spline import HermiteSpline
from tcbviz.export import ExportError
from tcbviz.export._numbers import HANDLES_OVERFLOW, shortest

CURVE_COLOUR = "#1f5fa8"
KEY_COLOUR = "#202020"


def _extremes(p0: float, p1: float, p2: float, p3: float) -> list[float]:
    """The values of one Bézier coordinate at its ends and where its derivative vanishes."""
    # B'(u)/3 = a u² + b u + c
    a = -p0 + 3.0 * p1 - 3.0 * p2 + p3
    b = 2.0 * (p0 - 2.0 * p1 + p2)
    c = p1 - p0
    roots = []
    if a == 0.0:
        if b != 0.0:
            roots.append(-c / b)
    else:
        disc = b * b - 4.0 * a * c
        if disc >= 0.0:
            root = math.sqrt(disc)
            roots += [(-b + root) / (2.0 * a), (-b - root) / (2.0 * a)]
    values = [p0, p3]
    for u in roots:
        if 0.0 < u < 1.0:
            v = 1.0 - u
            values.append(v * v * v * p0 + 3.0 * v * v * u * p1 + 3.0 * v * u * u * p2 + u * u * u * p3)
    return values


def bounding_box(control: list[list[list[float]]]) -> tuple[float, float, float, float]:
    """``(xmin, ymin, xmax, ymax)`` of a path of cubic Bézier segments (control points per segment).

    Plain float operations in a fixed order (the explorer's ``export.js`` does the same), so
    the box is the same to the last bit in Python and in the browser.
    """
    xs: list[float] = []
    ys: list[float] = []
    for (x0, y0), (x1, y1), (x2, y2), (x3, y3) in control:
        xs += _extremes(x0, x1, x2, x3)
        ys += _extremes(y0, y1, y2, y3)
    return min(xs), min(ys), max(xs), max(ys)


_TOO_LARGE = "the curve's extent exceeds float64 (about 1.8e308); rescale the points"


def _control(spline: HermiteSpline, sign: float) -> list[list[list[float]]]:
    """Every segment's Bézier control points with y times ``sign``; refuses handles that
    are not finite (the curve near float64's limit)."""
    control = [
        [[float(px), sign * float(py) + 0.0] for px, py in segment] for segment in spline.bezier().tolist()
    ]
    if not all(math.isfinite(v) for segment in control for point in segment for v in point):
        raise ExportError(HANDLES_OVERFLOW)
    return control


def _view(control: list[list[list[float]]]) -> tuple[list[float], float]:
    """The viewBox (the exact bounding box with a margin) and the keys' radius."""
    xmin, ymin, xmax, ymax = bounding_box(control)
    size = max(xmax - xmin, ymax - ymin)
    if not math.isfinite(size):
        raise ExportError(_TOO_LARGE)
    if not size > 0.0:
        raise ExportError("the curve has no extent to draw (every key at one point)")
    radius = size / 120.0
    margin = 2.0 * radius
    view = [xmin - margin, ymin - margin, (xmax - xmin) + 2.0 * margin, (ymax - ymin) + 2.0 * margin]
    if not all(math.isfinite(v) for v in view):
        raise ExportError(_TOO_LARGE)
    return view, radius


def to_svg(spline: HermiteSpline, *, y: str = "up") -> bytes:
    """The SVG file of a 2-D curve (``y="up"``: the file holds -y, as tcbviz's figures look).

    Raises
    ------
    ExportError
        If the curve is not 2-D, or ``y`` is neither ``"up"`` nor ``"down"``.
    """
    if y not in ("up", "down"):
        raise ExportError(f"y must be 'up' or 'down'; got {y!r}")
    if spline.dim != 2:
        raise ExportError(
            f"SVG draws 2-D curves; these keys have {spline.dim} coordinate{'s' * (spline.dim != 1)}"
            + (" (use glTF for 3-D curves)" if spline.dim == 3 else "")
        )
    sign = -1.0 if y == "up" else 1.0
    control = _control(spline, sign)
    view, radius = _view(control)
    path = [f"M {shortest(control[0][0][0])} {shortest(control[0][0][1])}"]
    for segment in control:
        path.append("C " + " ".join(f"{shortest(px)} {shortest(py)}" for px, py in segment[1:]))
    keys = [[float(px), sign * float(py) + 0.0] for px, py in spline.points.tolist()]
    width = 600
    height = max(1, round(width * view[3] / view[2]))
    rule = f"rule {spline.rule}, " if spline.rule else ""
    lines = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f"<!-- tcbviz {__version__}: a TCB curve, {rule}ends {spline.ends}, {len(spline.points)} keys, "
        f"{len(control)} cubic Bezier segments (one C command each, exact). "
        + (
            "y up: the file holds the curve's -y, so that it looks as tcbviz plots it. -->"
            if y == "up"
            else "y down: the file holds the curve's y as it is. -->"
        ),
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
        f'viewBox="{" ".join(shortest(v) for v in view)}" data-y="{y}">',
        f'<path id="curve" d="{" ".join(path)}" fill="none" stroke="{CURVE_COLOUR}" stroke-width="2" '
        'vector-effect="non-scaling-stroke"/>',
        f'<g id="keys" fill="{KEY_COLOUR}">',
        *(f'<circle cx="{shortest(px)}" cy="{shortest(py)}" r="{shortest(radius)}"/>' for px, py in keys),
        "</g>",
        "</svg>",
    ]
    return ("\n".join(lines) + "\n").encode()
