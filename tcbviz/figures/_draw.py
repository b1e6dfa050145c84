"""Drawing helpers shared by the 2-D figure families: canvases, curves, keys, tangents."""

from __future__ import annotations

from typing import Any

import numpy as np

from tcbviz.core._spline import TCBSpline
from tcbviz.figures._style import (  # noqa: F401  (the figure families import them from here)
    CURVE,
    FAINT,
    INCOMING,
    INK,
    OUTGOING,
    RED,
    SAMPLES_PER_SEGMENT,
    sample_times,
)
from tcbviz.rendering._mpl import new_figure

#: The six keys of the note's Figures 3–6 (those of Geometric Tools' unit test of its TCB
#: curve), on a 300×300 canvas drawn with y pointing up, as that test draws its images.
NOTE_KEYS = ((14, 256), (14, 86), (142, 86), (142, 256), (270, 256), (270, 86))
#: The key the note colours red and varies in Figures 4–6.
RED_KEY = 3


def sample(spline: TCBSpline, per_segment: int = SAMPLES_PER_SEGMENT) -> np.ndarray:
    """Positions at ``per_segment`` evenly spaced times on every segment, ends included."""
    return spline(sample_times(spline.times, per_segment))


def panel_grid(
    columns: int,
    rows: int = 1,
    *,
    panel: float = 3.0,
    title_space: float = 0.35,
    gap: float = 0.15,
    margin: float = 0.1,
    left: float = 0.0,
) -> tuple[Any, list[Any]]:
    """A figure of ``rows`` × ``columns`` square panels at fixed positions (no auto layout).

    ``left`` adds room (inches) for row labels.
    """
    width = left + margin * 2 + columns * panel + (columns - 1) * gap
    height = margin * 2 + rows * (panel + title_space) + (rows - 1) * gap
    fig = new_figure(width, height)
    axes = []
    for r in range(rows):
        for c in range(columns):
            x = (left + margin + c * (panel + gap)) / width
            bottom = (height - margin - (r + 1) * (panel + title_space) + 0.0 - r * gap) / height
            axes.append(fig.add_axes((x, bottom, panel / width, panel / height)))
    return fig, axes


def canvas(ax: Any, size: float = 300.0) -> None:
    """A ``size`` × ``size`` canvas with y pointing up, as the unit test the note's figures
    most likely come from writes its images (pixel index ``sx + xSize·(ySize−1−sy)``)."""
    ax.set_xlim(0, size)
    ax.set_ylim(0, size)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    for spine in ax.spines.values():
        spine.set_color("#cccccc")


def draw_curve(ax: Any, spline: TCBSpline, *, faint: bool = False, **style: Any) -> None:
    """The curve, or a faint copy of it drawn behind a variant."""
    xy = sample(spline)
    if faint:
        style = {"color": FAINT, "linewidth": 2.4, "zorder": 1, **style}
    else:
        style = {"color": CURVE, "linewidth": 1.8, "zorder": 2, **style}
    ax.plot(xy[:, 0], xy[:, 1], **style)


def draw_keys(ax: Any, points: np.ndarray, red: int | None = None) -> None:
    """Key positions as dots; the key ``red`` in red and larger."""
    points = np.asarray(points, dtype=float)
    others = [i for i in range(len(points)) if i != red]
    ax.scatter(points[others, 0], points[others, 1], s=28, color=INK, zorder=4, linewidths=0)
    if red is not None:
        ax.scatter(points[[red], 0], points[[red], 1], s=60, color=RED, zorder=5, linewidths=0)


def arrow(ax: Any, start: np.ndarray, end: np.ndarray, color: str, width: float = 1.8) -> None:
    """An arrow from ``start`` to ``end`` in data coordinates."""
    ax.annotate(
        "",
        xy=tuple(map(float, end)),
        xytext=tuple(map(float, start)),
        zorder=6,
        arrowprops={
            "arrowstyle": "-|>",
            "color": color,
            "linewidth": width,
            "shrinkA": 0,
            "shrinkB": 0,
            "mutation_scale": 14,
        },
    )


def label(
    ax: Any, xy: np.ndarray, text: str, offset: tuple[float, float], color: str = INK, size: float = 12
) -> None:
    """A text label placed ``offset`` points away from ``xy``."""
    ax.annotate(
        text,
        xy=tuple(map(float, xy)),
        xytext=offset,
        textcoords="offset points",
        color=color,
        fontsize=size,
        ha="center",
        va="center",
        zorder=7,
    )


def note_spline(**kwargs: Any) -> TCBSpline:
    """The six keys of the note's Figures 3–6, duplicated ends, uniform times."""
    return TCBSpline(np.array(NOTE_KEYS, dtype=float), ends="duplicate", **kwargs)


def at_red_key(name: str, value: float) -> dict[str, np.ndarray]:
    """``{name: array}`` that sets the parameter at the red key only."""
    values = np.zeros(len(NOTE_KEYS))
    values[RED_KEY] = value
    return {name: values}


def signed(value: float) -> str:
    """``+0.5``, ``-1`` and ``0`` as mathtext (which typesets the hyphen as a minus sign)."""
    return "0" if value == 0 else f"{value:+g}"


def symbol(name: str) -> str:
    """The Greek letter the note uses for a parameter, as mathtext."""
    return {"tension": r"\tau", "continuity": r"\gamma", "bias": r"\beta"}[name]


def fixed_legend(
    ax: Any,
    entries: list[tuple[str, str]],
    x: float,
    y: float,
    *,
    columns: int = 2,
    column_width: float = 0.24,
    row_height: float = 0.065,
    size: float = 8,
) -> None:
    """A legend at fixed axes-fraction positions.

    matplotlib's legend sizes its box from the text extents, so a font change would move
    its handles; here every handle and label sits at a position that depends on nothing but
    ``x``, ``y`` and the entry's index.
    """
    for k, (text, color) in enumerate(entries):
        column, row = k % columns, k // columns
        left, middle = x + column * column_width, y - row * row_height
        ax.plot(
            [left, left + 0.035],
            [middle, middle],
            color=color,
            linewidth=1.6,
            transform=ax.transAxes,
            clip_on=False,
        )
        ax.text(
            left + 0.045,
            middle,
            text,
            transform=ax.transAxes,
            fontsize=size,
            va="center",
            ha="left",
            color="#222222",
        )
