"""New figures the note should have had: the parameter grid and the end conditions."""

from __future__ import annotations

from typing import Any

import numpy as np

from tcbviz.core._spline import TCBSpline
from tcbviz.figures import FigureSpec, explorer_state
from tcbviz.figures._draw import (
    INCOMING,
    NOTE_KEYS,
    OUTGOING,
    RED_KEY,
    arrow,
    at_red_key,
    canvas,
    draw_curve,
    draw_keys,
    fixed_legend,
    note_spline,
    panel_grid,
    signed,
    symbol,
)

PARAMETERS = ("tension", "continuity", "bias")


def parameter_grid(values: tuple[float, ...]) -> Any:
    """τ, γ and β (rows) at the red key, each at ``values`` (columns)."""
    default = note_spline()
    fig, axes = panel_grid(len(values), len(PARAMETERS), panel=2.2, title_space=0.3, gap=0.1, left=0.3)
    for row, parameter in enumerate(PARAMETERS):
        for column, value in enumerate(values):
            ax = axes[row * len(values) + column]
            canvas(ax)
            draw_curve(ax, default, faint=True)
            spline = note_spline(**at_red_key(parameter, value))
            draw_curve(ax, spline, linewidth=1.5)
            draw_keys(ax, spline.points, red=RED_KEY)
            ax.set_title(f"${symbol(parameter)} = {signed(value)}$", fontsize=9)
            if column == 0:
                ax.set_ylabel(parameter, fontsize=10)
                ax.yaxis.set_label_coords(-0.06, 0.5)
    return fig


def end_conditions(start_tangent: tuple[float, float], end_tangent: tuple[float, float], ring: tuple) -> Any:
    """The note's six keys under each open end condition, overlaid, and a closed ``ring``."""
    keys = np.array(NOTE_KEYS, dtype=float)
    open_ends: list[tuple[str, Any]] = [
        ("natural", "natural"),
        ("duplicate", "duplicate"),
        ("reflect", "reflect"),
        ("given tangents", (start_tangent, end_tangent)),
    ]
    colors = ("#1f4e99", "#d62728", "#2ca02c", "#9467bd")
    fig, axes = panel_grid(3, 2, panel=3.0)
    for ax, (name, ends) in zip(axes, open_ends):
        canvas(ax)
        spline = TCBSpline(keys, ends=ends)
        draw_curve(ax, spline)
        draw_keys(ax, keys)
        third = 1.0 / 3.0  # Bézier handles Δ/3·T of eq (1)
        arrow(ax, keys[0], keys[0] + third * spline.outgoing[0], OUTGOING, width=1.4)
        arrow(ax, keys[-1] - third * spline.incoming[-1], keys[-1], INCOMING, width=1.4)
        ax.set_title(f"ends = {name}", fontsize=10)
    closed_ax, overlay = axes[4], axes[5]
    canvas(closed_ax)
    ring_ = np.array(ring, dtype=float)
    loop = TCBSpline(ring_, ends="closed")
    draw_curve(closed_ax, loop)
    draw_keys(closed_ax, ring_, red=0)
    arrow(closed_ax, ring_[0], ring_[0] + loop.outgoing[0] / 3.0, OUTGOING, width=1.4)
    closed_ax.set_title("ends = closed", fontsize=10)
    canvas(overlay)
    # each curve thinner than the one below it, so that where they coincide every colour
    # still shows as a border (the duplicate curve was hidden under the others)
    for (_, ends), color, width in zip(open_ends, colors, (4.2, 3.0, 1.9, 0.9)):
        draw_curve(overlay, TCBSpline(keys, ends=ends), color=color, linewidth=width)
    draw_keys(overlay, keys)
    fixed_legend(
        overlay,
        [(name, color) for (name, _), color in zip(open_ends, colors)],
        0.14,
        0.13,  # the empty band below the keys (y up: the curve's arches are at the top)
        column_width=0.4,
        row_height=0.055,
        size=7,
    )
    overlay.set_title("open ends overlaid", fontsize=10)
    return fig


FIGURES = [
    FigureSpec(
        name="parameter-grid",
        tolerance={"image_unexplained": 0.0006},
        caption="Tension, continuity and bias (rows) at the red key, each at −1, −½, 0, ½ and 1 "
        "(columns), the Catmull–Rom curve in grey behind. Tension scales the tangent, "
        "continuity splits it into a corner, bias turns it toward one chord. At τ = 1 the "
        "tangent vanishes: the curve is still C¹ there but turns a corner (not G¹).",
        source="new: §3.1–3.3, eqs 3–7",
        kind="2d",
        builder=parameter_grid,
        params={"values": (-1.0, -0.5, 0.0, 0.5, 1.0)},
        explore=explorer_state(NOTE_KEYS, ends="duplicate"),
    ),
    FigureSpec(
        name="end-conditions",
        tolerance={"image_unexplained": 0.002},
        caption="The six keys under each end condition; arrows are the end tangents (as Bézier "
        "handles). natural: zero curvature at the ends; duplicate: a phantom key on the end key "
        "(half-chord tangent); reflect: a phantom key mirrored through the end key (whole-chord "
        "tangent); given tangents; and a closed loop through six other keys, which leaves the red "
        "key and returns to it with the same tangent.",
        source="new: end conditions (the note leaves them open)",
        kind="2d",
        builder=end_conditions,
        explore=explorer_state(NOTE_KEYS, ends="natural"),
        params={
            "start_tangent": (240.0, -120.0),
            "end_tangent": (150.0, -300.0),
            "ring": ((50, 150), (100, 60), (210, 50), (260, 150), (200, 250), (100, 230)),
        },
    ),
]
