"""New figures for the ideas the note states in words: the kinds of smoothness at a key,
the Hermite basis of eq (1), continuity on parallel chords, and the two readings of eqs 8–9."""

from __future__ import annotations

from typing import Any

import numpy as np

from tcbviz.core._hermite import hermite_basis
from tcbviz.core._spline import TCBSpline
from tcbviz.figures import FigureSpec, explorer_state
from tcbviz.figures._draw import INCOMING, INK, OUTGOING, arrow, draw_keys, fixed_legend, sample
from tcbviz.figures._nonuniform import one_sided
from tcbviz.rendering._mpl import new_figure

#: Three keys with a bend at the middle one: the kinds of smoothness happen there.
BEND = ((0.0, 0.0), (4.0, 3.0), (9.0, 1.0))
#: Collinear keys with chords of unequal length (1 and 2 along the diagonal, then 1).
PARALLEL = ((0.0, 0.0), (1.0, 1.0), (3.0, 3.0), (4.0, 4.0))


def _panel(ax: Any, spline: TCBSpline, key: int, title: str) -> None:
    """A curve with its keys and the two one-sided tangents at ``key`` as Bézier handles."""
    xy = sample(spline)  # the figures' sampling, which the explorer link reproduces
    ax.plot(xy[:, 0], xy[:, 1], color="#1f4e99", linewidth=1.8, zorder=2)
    draw_keys(ax, spline.points, red=key)
    p = spline.points[key]
    before = (spline.times[key] - spline.times[key - 1]) / 3.0
    after = (spline.times[key + 1] - spline.times[key]) / 3.0
    arrow(ax, p - before * spline.incoming[key], p, INCOMING, width=1.4)
    arrow(ax, p, p + after * spline.outgoing[key], OUTGOING, width=1.4)
    ax.set_xlim(-0.8, 9.8)
    ax.set_aspect("equal", adjustable="datalim")  # y fits the panel about the data
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(title, fontsize=9)


def smoothness_kinds(variants: tuple[tuple[str, dict[str, Any]], ...]) -> Any:
    """One panel per kind of smoothness at the middle key, its speed against time below."""
    count = len(variants)
    fig = new_figure(2.6 * count, 5.0)
    width = 0.92 / count
    for column, (title, options) in enumerate(variants):
        x = 0.06 + column * width
        spline = TCBSpline(np.array(BEND), **options)
        path_ax = fig.add_axes((x, 0.47, width - 0.02, 0.44))
        _panel(path_ax, spline, 1, title)
        speed_ax = fig.add_axes((x, 0.1, width - 0.02, 0.28))
        for t, speed in one_sided(spline):
            speed_ax.plot(t, speed, color=INK, linewidth=1.4)
        speed_ax.axvline(spline.times[1], color="#bbbbbb", linewidth=0.8, zorder=0)
        speed_ax.set_ylim(0.0, 9.0)
        speed_ax.set_xlabel("time t", fontsize=8)
        speed_ax.xaxis.set_label_coords(0.5, -0.22)  # fixed: not placed from the tick labels' extents
        speed_ax.tick_params(labelsize=7)
        if column:
            speed_ax.set_yticklabels([])
        else:
            speed_ax.set_ylabel("speed |dX/dt|", fontsize=8)
            speed_ax.yaxis.set_label_coords(-0.16, 0.5)
        if column == 0:
            fixed_legend(
                path_ax, [("incoming Tᴵ", INCOMING), ("outgoing Tᴼ", OUTGOING)], 0.04, 0.93, columns=1
            )
    return fig


def basis_plot(samples: int) -> Any:
    """H₀…H₃ of eq (1) over the segment parameter s ∈ [0, 1]."""
    s = np.linspace(0.0, 1.0, samples)
    fig = new_figure(8.0, 3.6)
    ax = fig.add_axes((0.07, 0.14, 0.5, 0.76))
    names = ("H₀ = 2s³ − 3s² + 1 (weight of Pᵢ)", "H₁ = −2s³ + 3s² (of Pᵢ₊₁)",
             "H₂ = s³ − 2s² + s (of Δᵢ Tᴼᵢ)", "H₃ = s³ − s² (of Δᵢ Tᴵᵢ₊₁)")  # fmt: skip
    colors = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd")
    for h, color in zip(hermite_basis(s), colors):
        ax.plot(s, h, color=color, linewidth=1.8)
    ax.axhline(0.0, color="#bbbbbb", linewidth=0.8, zorder=0)
    ax.set_xlim(0.0, 1.0)
    ax.set_ylim(-0.25, 1.05)
    ax.set_xlabel("s = (t − tᵢ) / Δᵢ")
    ax.xaxis.set_label_coords(0.5, -0.1)  # fixed: not placed from the tick labels' extents
    fixed_legend(ax, list(zip(names, colors)), 1.05, 0.8, columns=1, row_height=0.12, size=8)
    ax.set_title("The Hermite basis of eq (1)", fontsize=10)
    return fig


def parallel_chords(continuity: float) -> Any:
    """Continuity on collinear keys with unequal chords: the path stays straight, G¹, but the
    one-sided tangents have different lengths, so the speed jumps at the key."""
    points = np.array(PARALLEL)
    n = len(points)
    dial = np.zeros(n)
    dial[1:-1] = continuity
    plain = TCBSpline(points, ends="duplicate")
    split = TCBSpline(points, continuity=dial, ends="duplicate")
    fig = new_figure(8.0, 3.6)
    left = fig.add_axes((0.05, 0.14, 0.36, 0.74))
    right = fig.add_axes((0.52, 0.14, 0.45, 0.74))
    xy = sample(split)
    left.plot(xy[:, 0], xy[:, 1], color="#1f4e99", linewidth=1.8)
    draw_keys(left, points, red=1)
    for key in (1, 2):
        p = points[key]
        arrow(left, p - split.incoming[key] / 3.0, p, INCOMING, width=1.4)
        arrow(left, p, p + split.outgoing[key] / 3.0, OUTGOING, width=1.4)
    left.set_xlim(-0.5, 4.5)
    left.set_ylim(-0.5, 4.5)
    left.set_aspect("equal")
    left.set_xticks([])
    left.set_yticks([])
    left.set_title(f"path, γ = {continuity:g} at the inner keys", fontsize=9)
    for spline, color, width in ((plain, "#bbbbbb", 2.6), (split, INK, 1.4)):
        for tt, speed in one_sided(spline):
            right.plot(tt, speed, color=color, linewidth=width)
    right.set_xlabel("time t", fontsize=9)
    right.xaxis.set_label_coords(0.5, -0.1)
    right.set_title("speed |dX/dt| (grey: γ = 0)", fontsize=9)
    right.set_ylim(0.0, 3.5)
    right.tick_params(labelsize=8)
    return fig


def two_readings(points: tuple, times: tuple) -> Any:
    """Eqs (8)–(9) read per segment (the kochanek-bartels rule: the speed jumps by
    (Δᵢ₋₁/Δᵢ)² at a key) and with the factors on the other segments (the span rule every
    shipping implementation uses: the speed is continuous)."""
    readings = (("per segment, as printed (rule kochanek-bartels)", "kochanek-bartels", "#d62728"),
                ("factors swapped (rule span: VTK, envelope.c, Doom 3)", "span", "#1f77b4"))  # fmt: skip
    fig = new_figure(8.0, 3.8)
    ax = fig.add_axes((0.08, 0.14, 0.9, 0.72))
    p, t = np.array(points), np.array(times)
    for _, rule, color in readings:
        for tt, speed in one_sided(TCBSpline(p, t, rule=rule, ends="duplicate")):
            ax.plot(tt, speed, color=color, linewidth=1.6)
    for key in t[1:-1]:
        ax.axvline(key, color="#bbbbbb", linewidth=0.8, zorder=0)
    ax.set_xlabel("time t", fontsize=9)
    ax.set_ylabel("speed |dX/dt|", fontsize=9)
    ax.xaxis.set_label_coords(0.5, -0.1)  # fixed: not placed from the tick labels' extents
    ax.yaxis.set_label_coords(-0.05, 0.5)
    ax.set_ylim(0.0, 6.0)  # room above the curves for the legend
    ax.tick_params(labelsize=8)
    fixed_legend(ax, [(label, color) for label, _, color in readings], 0.3, 0.94, columns=1, size=8)
    ax.set_title("Eqs (8)–(9), two readings, on key times 0, 1, 4, 5, 7", fontsize=10)
    return fig


FIGURES = [
    FigureSpec(
        name="smoothness-kinds",
        tolerance={"image_unexplained": 0.005},  # about 3× its hinting drift (0.19 %)
        caption="Four kinds of smoothness at the red key, with its incoming (orange) and outgoing "
        "(green) tangents as Bézier handles and the speed below. Catmull–Rom: C¹ (equal tangents). "
        "Tension 1: both tangents are zero, so the velocity is continuous (C¹) but the direction "
        "turns a corner (not G¹). Eqs (8)–(9) read per segment with steps 1 and 3: parallel tangents "
        "of unequal length, G¹ with a jump of the speed. Continuity 0.7: a corner, neither G¹ nor C¹.",
        source="new: §2 (C¹ and G¹), §3.1–3.2",
        kind="2d",
        builder=smoothness_kinds,
        params={
            "variants": (
                ("Catmull–Rom: C¹", {}),
                ("τ = 1: C¹, not G¹", {"tension": [0.0, 1.0, 0.0]}),
                ("steps 1, 3 by eqs 8–9: G¹ only", {"times": [0.0, 1.0, 4.0], "rule": "kochanek-bartels"}),
                ("γ = 0.7: a corner", {"continuity": [0.0, 0.7, 0.0]}),
            )
        },
        explore=explorer_state(BEND, continuity=[0.0, 0.7, 0.0]),
    ),
    FigureSpec(
        name="hermite-basis",
        tolerance={"image_unexplained": 0.012},  # about 3× its hinting drift (0.42 %)
        caption="The four cubic Hermite basis functions of eq (1) over one segment: H₀ and H₁ "
        "move the weight from Pᵢ to Pᵢ₊₁; H₂ and H₃, zero at both ends, carry the outgoing and "
        "incoming tangents (scaled by the segment's duration Δᵢ).",
        source="new: §2, eq 1",
        kind="2d",
        builder=basis_plot,
        params={"samples": 201},
    ),
    FigureSpec(
        name="parallel-chords",
        tolerance={"image_unexplained": 0.004},  # about 3× its hinting drift (0.12 %)
        caption="Continuity on collinear keys whose chords differ in length (1, 2 and 1 diagonal "
        "steps at unit times): the incoming and outgoing tangents stay parallel, so the path is a "
        "straight line (G¹), but their lengths differ, so the speed jumps at each inner key; at "
        "γ = 0 (grey) it is continuous.",
        source="new: §3.2, eq 4",
        kind="2d",
        builder=parallel_chords,
        params={"continuity": 0.5},
        explore=explorer_state(PARALLEL, continuity=[0.0, 0.5, 0.5, 0.0], ends="duplicate"),
    ),
    FigureSpec(
        name="eqs-8-9-readings",
        tolerance={"image_unexplained": 0.02},  # about 3× its hinting drift (0.71 %)
        caption="The speed of one path under the two readings of eqs (8)–(9) with the number of "
        "in-betweens N proportional to the step. Read per segment, as printed, the factors make "
        "the speed jump by (Δᵢ₋₁/Δᵢ)² at every key whose steps differ; with the two factors on "
        "the other segments, as VTK, the LightWave SDK's envelope.c and Doom 3 apply them, the "
        "speed is continuous.",
        source="new: §4, eqs 8–9",
        kind="2d",
        builder=two_readings,
        params={
            "points": ((0.0, 0.0), (3.0, 1.6), (1.6, 3.0), (4.4, 3.2), (6.0, 0.8)),
            "times": (0.0, 1.0, 4.0, 5.0, 7.0),
        },
    ),
]
