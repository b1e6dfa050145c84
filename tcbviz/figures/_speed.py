"""New figure: the same path travelled by its key times and at constant speed."""

from __future__ import annotations

from typing import Any

import numpy as np

from tcbviz.core._spline import TCBSpline
from tcbviz.figures import FigureSpec, explorer_state
from tcbviz.figures._draw import CURVE, INK, NOTE_KEYS, RED_KEY, canvas, draw_curve, draw_keys, fixed_legend
from tcbviz.rendering._mpl import new_figure

TIME_COLOR, LENGTH_COLOR = "#d62728", "#2ca02c"


def arc_length_beads(beads: int, tension: float) -> Any:
    """Beads at equal steps of time (left) and of arc length (right) on the note's curve with
    tension at the red key, and below both motions' speed over the same duration."""
    spline = TCBSpline(
        np.array(NOTE_KEYS, dtype=float),
        ends="duplicate",
        tension=[tension if i == RED_KEY else 0 for i in range(6)],
    )
    start, stop = spline.domain
    by_time = np.linspace(start, stop, beads)
    by_length = spline.at_constant_speed(beads)
    fig = new_figure(8.0, 6.6)
    panels = (
        (fig.add_axes((0.04, 0.42, 0.44, 0.50)), by_time, TIME_COLOR, "equal steps of time"),
        (fig.add_axes((0.52, 0.42, 0.44, 0.50)), by_length, LENGTH_COLOR, "equal steps of arc length"),
    )
    for ax, times, color, title in panels:
        canvas(ax)
        draw_curve(ax, spline, color=CURVE, linewidth=1.2)
        xy = spline(times)
        ax.scatter(xy[:, 0], xy[:, 1], s=18, color=color, zorder=3, linewidths=0)  # under the keys
        draw_keys(ax, spline.points, red=RED_KEY)
        ax.set_title(title, fontsize=10)
    speed_ax = fig.add_axes((0.09, 0.08, 0.86, 0.25))
    t = np.linspace(start, stop, 801)
    speed_ax.plot(t, spline.speed(t), color=TIME_COLOR, linewidth=1.6)
    constant = spline.length / (stop - start)
    speed_ax.plot([start, stop], [constant, constant], color=LENGTH_COLOR, linewidth=1.6)
    speed_ax.set_xlim(start, stop)
    speed_ax.set_ylim(0, 1.15 * float(np.max(spline.speed(t))))
    speed_ax.set_xlabel("time (the key times, or the constant-speed clock over the same span)")
    speed_ax.set_ylabel("speed")
    # fixed label positions: matplotlib would place them from the tick labels' text extents,
    # which move with the font rasteriser
    speed_ax.xaxis.set_label_coords(0.5, -0.2)
    speed_ax.yaxis.set_label_coords(-0.065, 0.5)
    fixed_legend(
        speed_ax,
        [
            ("by the key times: |dX/dt|", TIME_COLOR),
            (f"constant: length / duration = {constant:.1f}", LENGTH_COLOR),
        ],
        0.03,
        0.9,
        column_width=0.5,
        size=8,
    )
    speed_ax.tick_params(colors=INK)
    fig.text(
        0.5,
        0.965,
        f"{beads} beads on the note's curve, τ = {tension:g} at the red key",
        ha="center",
        color=INK,
    )
    return fig


FIGURES = [
    FigureSpec(
        name="arc-length",
        tolerance={"image_unexplained": 0.014},  # about twice its hinting drift (0.68 %)
        caption="The same path travelled two ways, 31 beads each. By its key times the curve "
        "slows to a stop at the red key (τ = 1 there: both tangents are zero), so beads at equal "
        "steps of time bunch up around it and spread out on the fast stretches. At equal steps of "
        "arc length (tcbviz's time_at_length, the inverse of the arc length) they are evenly "
        "spaced, the motion of a camera on a rail at constant speed. Below: the speed of each "
        "motion over the same duration.",
        source="new: arc length and motion at a chosen speed",
        kind="2d",
        builder=arc_length_beads,
        params={"beads": 31, "tension": 1.0},
        explore=explorer_state(NOTE_KEYS, ends="duplicate", tension=[0, 0, 0, 1, 0, 0]),
    ),
]
