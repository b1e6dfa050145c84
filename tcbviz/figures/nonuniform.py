"""New figures for the note's section 4: non-uniform key times, each rule's curve and speed."""

from __future__ import annotations

from typing import Any

import numpy as np

from tcbviz.figures import FigureSpec
from tcbviz.figures._draw import INK, draw_keys, fixed_legend
from tcbviz.render import new_figure
from tcbviz.spline import TCBSpline

#: Five keys whose time steps differ: 1, 3, 1, 2. Keys 1 and 2 see Δ₋ ≠ Δ₊.
KEYS = ((0.0, 0.0), (1.0, 2.0), (4.0, 2.6), (5.0, 0.6), (7.0, 1.2))
TIMES = (0.0, 1.0, 4.0, 5.0, 7.0)
COLORS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b")


def one_sided(spline: TCBSpline, samples: int = 120) -> list[tuple[np.ndarray, np.ndarray]]:
    """Per segment ``(t, speed)``, ending one ulp before the next key (the left limit)."""
    pieces = []
    for start, stop in zip(spline.times[:-1], spline.times[1:]):
        t = np.linspace(start, stop, samples)
        t[-1] = np.nextafter(stop, -np.inf)
        pieces.append((t, np.linalg.norm(spline.derivative(t), axis=-1)))
    return pieces


def rules_and_speed(points: tuple, times: tuple, variants: tuple, title: str) -> Any:
    """The curves of several variants (top) and their speed |dX/dt| against time (bottom)."""
    points_, times_ = np.array(points), np.array(times)
    fig = new_figure(8.0, 7.2)
    top = fig.add_axes((0.09, 0.56, 0.86, 0.37))
    bottom = fig.add_axes((0.09, 0.07, 0.86, 0.38))
    for (_, kwargs), color in zip(variants, COLORS):
        spline = TCBSpline(points_, times_, **kwargs)
        xy = spline(np.linspace(times_[0], times_[-1], 600))
        top.plot(xy[:, 0], xy[:, 1], color=color, linewidth=1.6)
        pieces = one_sided(spline)
        for t, speed in pieces:
            bottom.plot(t, speed, color=color, linewidth=1.6)
        for k in range(1, len(pieces)):  # the two one-sided speeds at each interior key
            bottom.plot(
                [times_[k]] * 2,
                [pieces[k - 1][1][-1], pieces[k][1][0]],
                color=color,
                linestyle="none",
                marker="o",
                markersize=4,
            )
    draw_keys(top, points_)
    for i, (p, t) in enumerate(zip(points_, times_)):
        top.annotate(
            f"t={t:g}",
            xy=tuple(p),
            xytext=(0, 9),
            textcoords="offset points",
            ha="center",
            fontsize=8,
            color=INK,
        )
        if 0 < i < len(times_) - 1:
            bottom.axvline(t, color="#999999", linewidth=0.8, linestyle=":", zorder=0)
    top.set_xlim(-0.5, 7.5)
    top.set_ylim(-0.6, 3.4)
    top.set_aspect("equal", adjustable="box")
    top.set_title(title, fontsize=10)
    bottom.set_xlim(times_[0], times_[-1])
    bottom.set_ylim(0, 1.3 * bottom.get_ylim()[1])
    bottom.set_xlabel("time t")
    bottom.set_ylabel("speed |dX/dt|")
    # fixed label positions: matplotlib would place them from the tick labels' text extents
    bottom.xaxis.set_label_coords(0.5, -0.09)
    bottom.yaxis.set_label_coords(-0.065, 0.5)
    entries = [(name, color) for (name, _), color in zip(variants, COLORS)]
    fixed_legend(bottom, entries, 0.46, 0.93, column_width=0.27)
    return fig


FIGURES = [
    FigureSpec(
        name="nonuniform-rules",
        tolerance={"image_unexplained": 0.0075},
        caption="Five keys with time steps 1, 3, 1, 2 and τ = γ = β = 0, under each rule for "
        "non-uniform times. Eqs 8–9 read literally (kochanek-bartels) make the speed jump by a "
        "factor (Δ₋/Δ₊)² at every key: 1/9 at t = 1, 9 at t = 4 and 1/4 at t = 5; the note's "
        "eqs 10–11 (eberly), the span rule and barry-goldman are continuous. Dots mark the two "
        "one-sided speeds at each key.",
        source="new: §4, eqs 8–11",
        kind="2d",
        builder=rules_and_speed,
        params={
            "points": KEYS,
            "times": TIMES,
            "title": "the four non-uniform rules, τ = γ = β = 0",
            "variants": (
                ("eberly (eqs 10–11)", {"rule": "eberly"}),
                ("kochanek-bartels (eqs 8–9)", {"rule": "kochanek-bartels"}),
                ("span (LightWave, VTK)", {"rule": "span"}),
                ("barry-goldman (splines)", {"rule": "barry-goldman"}),
            ),
        },
    ),
    FigureSpec(
        name="nonuniform-match-speed",
        tolerance={"image_unexplained": 0.0055},
        caption="Continuity γ = −0.7 at the key at t = 4 (eberly rule) gives a corner and a speed "
        "jump there; matching the speeds with eqs 12–13 keeps the corner but makes the speed "
        "continuous, at the harmonic mean of the two one-sided speeds.",
        source="new: §4, eqs 12–13",
        kind="2d",
        builder=rules_and_speed,
        params={
            "points": KEYS,
            "times": TIMES,
            "title": "continuity −0.7 at t = 4, without and with speed matching",
            "variants": (
                ("eqs 10–11", {"continuity": (0, 0, -0.7, 0, 0)}),
                ("eqs 10–11 then 12–13", {"continuity": (0, 0, -0.7, 0, 0), "match_speed": True}),
            ),
        },
    ),
]
