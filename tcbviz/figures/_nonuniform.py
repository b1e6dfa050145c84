"""New figures for the note's section 4: non-uniform key times, each rule's curve and speed."""

from __future__ import annotations

from typing import Any

import numpy as np

from tcbviz.core._spline import TCBSpline
from tcbviz.figures import FigureSpec, explorer_state
from tcbviz.figures._draw import INK, draw_keys, fixed_legend
from tcbviz.rendering._mpl import new_figure

#: Five keys whose time steps differ: 1, 3, 1, 2, so every interior key sees Δᵢ₋₁ ≠ Δᵢ. The
#: path doubles back (x falls from key 1 to key 2), so it cannot be read as a graph y(t).
KEYS = ((0.0, 0.0), (3.0, 1.6), (1.6, 3.0), (4.4, 3.2), (6.0, 0.8))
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
    drawn = [points_]
    for (_, kwargs), color in zip(variants, COLORS):
        spline = TCBSpline(points_, times_, **kwargs)
        xy = spline(np.linspace(times_[0], times_[-1], 600))
        drawn.append(xy)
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
    # limits from everything drawn (no curve may be clipped), rounded so that the last bits
    # of a sample cannot move them; the aspect stays equal within the fixed axes box
    low, high = np.vstack(drawn).min(axis=0), np.vstack(drawn).max(axis=0)
    ratio = (0.86 * 8.0) / (0.37 * 7.2)  # the top axes' width over height, in inches
    middle = (low + high) / 2
    half = max((high - low)[0] / 2 + 0.4, ((high - low)[1] / 2 + 0.4) * ratio)
    top.set_xlim(round(middle[0] - half, 2), round(middle[0] + half, 2))
    top.set_ylim(round(middle[1] - half / ratio, 2), round(middle[1] + half / ratio, 2))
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
    fixed_legend(bottom, entries, 0.40, 0.93, column_width=0.31)
    return fig


#: Three keys of a scalar motion x(t) at times 0, 1, 4: the middle key sees Δᵢ₋₁ = 1, Δᵢ = 3.
MEANING_TIMES = (0.0, 1.0, 4.0)
MEANING_VALUES = (0.0, 1.2, 2.0)


def rule_meanings(times: tuple, values: tuple) -> Any:
    """What each rule's tangent at the middle key is, drawn in the (t, x) plane."""
    from tcbviz.figures._draw import FAINT, INCOMING, OUTGOING, panel_grid

    t3, x3 = np.array(times), np.array(values)
    fig, axes = panel_grid(4, 1, panel=2.4, title_space=0.55)
    t = np.linspace(t3[0], t3[-1], 200)
    reach = 0.9  # how far each tangent line is drawn either side of the key, in time
    for ax, rule, title in zip(
        axes,
        ("eberly", "span", "barry-goldman", "kochanek-bartels"),
        (
            "eberly: the mean of\nthe one-sided velocities",
            "span: the secant's slope\nover [t₋, t₊]",
            "barry-goldman: the slope of\nthe parabola through 3 keys",
            "kochanek-bartels: eqs 8–9,\nper-segment reading",
        ),
    ):
        spline = TCBSpline(x3[:, None], t3, rule=rule, ends="natural")
        ax.plot(t, spline(t)[:, 0], color=FAINT, linewidth=2.0, zorder=1)
        if rule == "eberly":
            ax.plot(t3[:2], x3[:2], color=INK, linestyle="--", linewidth=0.9)
            ax.plot(t3[1:], x3[1:], color=INK, linestyle="--", linewidth=0.9)
        elif rule == "span":
            ax.plot(t3[[0, 2]], x3[[0, 2]], color=INK, linestyle="--", linewidth=0.9)
        elif rule == "barry-goldman":
            parabola = np.polyfit(t3, x3, 2)
            ax.plot(t, np.polyval(parabola, t), color=INK, linestyle="--", linewidth=0.9)
        slope_in, slope_out = float(spline.incoming[1, 0]), float(spline.outgoing[1, 0])
        ax.plot([t3[1] - reach, t3[1]], [x3[1] - reach * slope_in, x3[1]], color=INCOMING, linewidth=2.0)
        ax.plot([t3[1], t3[1] + reach], [x3[1], x3[1] + reach * slope_out], color=OUTGOING, linewidth=2.0)
        draw_keys(ax, np.column_stack([t3, x3]))
        ax.set_xlim(-0.4, 4.4)
        ax.set_ylim(-0.6, 2.8)
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title(title, fontsize=8.5)
        ax.text(0.05, 0.93, f"in {slope_in:.3f}, out {slope_out:.3f}", transform=ax.transAxes, fontsize=7.5)
    return fig


FIGURES = [
    FigureSpec(
        name="nonuniform-meanings",
        tolerance={"image_unexplained": 0.006},
        caption="The tangent each rule gives the middle key of a motion x(t) with keys at t = 0, "
        "1, 4 (dashed: the construction; orange and green: the incoming and outgoing tangent "
        "lines, slope = velocity; grey: that rule's curve). Eberly averages the two chord "
        "slopes; span takes the slope of the chord over both steps; barry-goldman the slope of "
        "the parabola through the three keys; the per-segment reading of eqs 8–9 gives two "
        "slopes, 1.5 in and 0.167 out.",
        source="new: §4, eqs 8–11",
        kind="2d",
        builder=rule_meanings,
        params={"times": MEANING_TIMES, "values": MEANING_VALUES},
        # the motion x(t) as the plane curve (t, x(t)): eberly reproduces the linear t exactly
        explore={
            **explorer_state(list(zip(MEANING_TIMES, MEANING_VALUES)), MEANING_TIMES),
            "show": {"handles": True, "ghost": False, "allRules": True},
        },
    ),
    FigureSpec(
        name="nonuniform-rules",
        tolerance={"image_unexplained": 0.0075},
        caption="Five keys with time steps 1, 3, 1, 2 and τ = γ = β = 0, under each rule for "
        "non-uniform times (eberly: the note's eqs 10–11; span: each chord over the whole span, "
        "as VTK, Doom 3 and the LightWave SDK's envelope.c sample compute it; barry-goldman: the slope "
        "of the parabola through "
        "three keys, as the splines package has it; kochanek-bartels: the note's eqs 8–9 in "
        "the per-segment reading). Only the last makes the speed jump, by (Δᵢ₋₁/Δᵢ)²: 1/9 at "
        "t = 1, 9 at t = 4 and 1/4 at t = 5 (read as time derivatives, eqs 8–9 would give "
        "Δᵢ₋₁/Δᵢ: 1/3, 3, 1/2). Dots mark the two one-sided speeds at each key.",
        source="new: §4, eqs 8–11",
        kind="2d",
        builder=rules_and_speed,
        explore={**explorer_state(KEYS, TIMES), "show": {"handles": False, "ghost": False, "allRules": True}},
        params={
            "points": KEYS,
            "times": TIMES,
            "title": "the four non-uniform rules, τ = γ = β = 0",
            "variants": (
                ("eberly (eqs 10–11)", {"rule": "eberly"}),
                ("kochanek-bartels (eqs 8–9)", {"rule": "kochanek-bartels"}),
                ("span (VTK, Doom 3)", {"rule": "span"}),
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
        explore=explorer_state(KEYS, TIMES, continuity=(0, 0, -0.7, 0, 0), match_speed=True),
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
