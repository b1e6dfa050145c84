"""The note's own Figures 1–6, reconstructed from their captions and drawn by the evaluator.

Our text copy of the note (published as KBSplines.pdf) has its captions but not its images,
and the note gives no coordinates; the six keys of Figures 3–6 are those of Geometric Tools'
unit test of its TCB curve, which the captions match, drawn y up as that test draws them."""

from __future__ import annotations

from typing import Any

import numpy as np

from tcbviz.core._spline import TCBSpline
from tcbviz.figures import FigureSpec, explorer_state
from tcbviz.figures._draw import (
    INCOMING,
    INK,
    NOTE_KEYS,
    OUTGOING,
    RED,
    RED_KEY,
    arrow,
    at_red_key,
    canvas,
    draw_curve,
    draw_keys,
    label,
    note_spline,
    panel_grid,
    signed,
    symbol,
)


def key_with_tangents(points: tuple, key: int, continuity: float, bias: float) -> Any:
    """Figure 1: one key, its incoming and outgoing tangents, the two segments meeting there."""
    points_ = np.array(points, dtype=float)
    continuity_, bias_ = np.zeros(len(points_)), np.zeros(len(points_))
    continuity_[key], bias_[key] = continuity, bias
    spline = TCBSpline(points_, ends="duplicate", continuity=continuity_, bias=bias_)
    fig, (ax,) = panel_grid(1, panel=4.0)
    canvas(ax)
    draw_curve(ax, spline, faint=True)
    t = np.linspace(key - 1, key + 1, 161)
    before, after = spline(t[:81]), spline(t[80:])
    ax.plot(before[:, 0], before[:, 1], color=INCOMING, linewidth=2.2, zorder=3)
    ax.plot(after[:, 0], after[:, 1], color=OUTGOING, linewidth=2.2, zorder=3)
    p = points_[key]
    # tangents drawn as the Bézier handles Δ/3·T of eq (1) (Δ = 1 here), as in every figure
    handle = 1.0 / 3.0
    arrow(ax, p - handle * spline.incoming[key], p, INCOMING)
    arrow(ax, p, p + handle * spline.outgoing[key], OUTGOING)
    draw_keys(ax, points_, red=key)
    label(ax, p, r"$\mathbf{P}$", (4, -15), color=RED)
    label(ax, p - handle * spline.incoming[key], r"$\mathbf{T}^I$", (-12, -8), color=INCOMING)
    label(ax, p + handle * spline.outgoing[key], r"$\mathbf{T}^O$", (14, -4), color=OUTGOING)
    ax.set_title("incoming and outgoing tangents at a key", fontsize=10)
    return fig


def catmull_rom_tangent(points: tuple, key: int) -> Any:
    """Figure 2: the Catmull–Rom tangent at a key is half the secant through its neighbours."""
    points_ = np.array(points, dtype=float)
    spline = TCBSpline(points_, ends="duplicate")
    fig, (ax,) = panel_grid(1, panel=4.0)
    canvas(ax)
    draw_curve(ax, spline)
    before, p, after = points_[key - 1], points_[key], points_[key + 1]
    ax.plot([before[0], after[0]], [before[1], after[1]], color=INK, linestyle="--", linewidth=1.0, zorder=3)
    handle = spline.outgoing[key] / 3.0  # the Bézier handle Δ/3·T (Δ = 1), as in every figure
    arrow(ax, p, p + handle, OUTGOING)
    draw_keys(ax, points_, red=key)
    label(ax, before, r"$\mathbf{P}_{i-1}$", (-6, 14))
    label(ax, after, r"$\mathbf{P}_{i+1}$", (6, 14))
    label(ax, p, r"$\mathbf{P}_i$", (0, -14), color=RED)
    label(ax, p + handle, r"$\mathbf{T}_i$", (12, -6), color=OUTGOING)
    ax.text(
        150,
        285,
        r"$\mathbf{T}_i = (\mathbf{P}_{i+1} - \mathbf{P}_{i-1})\,/\,2$",
        color=OUTGOING,
        ha="center",
        va="center",
        fontsize=10,
    )
    ax.set_title("Catmull–Rom: the tangent is parallel to the secant", fontsize=10)
    return fig


def catmull_rom_six_keys() -> Any:
    """Figure 3: the Catmull–Rom spline through the note's six keys, the red key marked."""
    spline = note_spline()
    fig, (ax,) = panel_grid(1, panel=4.0)
    canvas(ax)
    draw_curve(ax, spline)
    draw_keys(ax, spline.points, red=RED_KEY)
    ax.set_title("Catmull–Rom spline, six keys, uniform times", fontsize=10)
    return fig


def red_key_pair(parameter: str, values: tuple[float, float] = (1.0, -1.0)) -> Any:
    """Figures 4–6: one parameter at the red key set to +1 (left) and −1 (right)."""
    default = note_spline()
    fig, axes = panel_grid(len(values), panel=3.2)
    for ax, value in zip(axes, values):
        canvas(ax)
        draw_curve(ax, default, faint=True)
        spline = note_spline(**at_red_key(parameter, value))
        draw_curve(ax, spline)
        draw_keys(ax, spline.points, red=RED_KEY)
        ax.set_title(f"{parameter} ${symbol(parameter)} = {signed(value)}$ at the red key", fontsize=10)
    return fig


def _red_key_figure(number: int, parameter: str, caption: str) -> FigureSpec:
    """The note's Figures 4–6: one parameter at the red key, +1 left and −1 right."""
    return FigureSpec(
        name=f"note-{number}-{parameter}",
        # measured hinting drift 0.02 % of pixels, math in another font 0.5–0.6 %
        # (docs/tolerance-evidence.txt)
        tolerance={"image_unexplained": 0.001},
        caption=caption,
        source=f"Figure {number}",
        kind="2d",
        builder=red_key_pair,
        params={"parameter": parameter},
        # the left image: the parameter at +1
        explore=explorer_state(
            NOTE_KEYS, ends="duplicate", **{parameter: at_red_key(parameter, 1.0)[parameter].tolist()}
        ),
    )


FIGURES = [
    FigureSpec(
        name="note-1-key-tangents",
        tolerance={"image_unexplained": 0.001},
        caption="A key P where two cubic segments meet: the segment arriving (orange) ends "
        "with the incoming tangent Tᴵ, the one leaving (green) starts with the outgoing tangent "
        "Tᴼ, each drawn as its Bézier handle (Δ/3 · T, as in every figure here). To make the two "
        "differ, the key has continuity −0.6 and bias 0.3, dials the note introduces in §3.2 "
        "and §3.3; the curve has a corner.",
        source="Figure 1",
        kind="2d",
        builder=key_with_tangents,
        params={
            "points": ((30, 250), (70, 90), (160, 160), (250, 60), (280, 230)),
            "key": 2,
            "continuity": -0.6,
            "bias": 0.3,
        },
        explore=explorer_state(
            ((30, 250), (70, 90), (160, 160), (250, 60), (280, 230)),
            ends="duplicate",
            continuity=[0, 0, -0.6, 0, 0],
            bias=[0, 0, 0.3, 0, 0],
        ),
    ),
    FigureSpec(
        name="note-2-catmull-rom-tangent",
        tolerance={"image_unexplained": 0.008},
        caption="Catmull–Rom (τ = γ = β = 0, eq 2): the tangent at Pᵢ is half the secant from "
        "Pᵢ₋₁ to Pᵢ₊₁ (dashed), per unit of time, so it is parallel to it; drawn as its Bézier "
        "handle, a third of the tangent.",
        source="Figure 2",
        kind="2d",
        builder=catmull_rom_tangent,
        params={"points": ((30, 240), (90, 90), (170, 150), (270, 70)), "key": 2},
        explore=explorer_state(((30, 240), (90, 90), (170, 150), (270, 70)), ends="duplicate"),
    ),
    FigureSpec(
        name="note-3-catmull-rom",
        tolerance={"image_unexplained": 0.006},
        caption="The Catmull–Rom spline through six keys at uniform times, C¹ everywhere. The "
        "red key is the one Figures 4–6 change.",
        source="Figure 3",
        kind="2d",
        builder=catmull_rom_six_keys,
        explore=explorer_state(NOTE_KEYS, ends="duplicate"),
    ),
    _red_key_figure(
        4,
        "tension",
        "Tension at the red key (eq 3), the Catmull–Rom curve in grey behind. τ = +1 (left) "
        "shrinks the tangent to zero and pulls the curve tight at the key; τ = −1 (right) "
        "doubles it and lets the curve go slack.",
    ),
    _red_key_figure(
        5,
        "continuity",
        "Continuity at the red key (eq 4). γ = +1 (left) and γ = −1 (right) make the incoming "
        "and outgoing tangents differ: the curve has a corner, neither C¹ nor G¹.",
    ),
    _red_key_figure(
        6,
        "bias",
        "Bias at the red key (eq 5). β = +1 (left) takes the direction from the chord arriving "
        "at the key (overshoot); β = −1 (right) from the chord leaving it (undershoot).",
    ),
]
