"""Plot any TCB spline in the tcbviz style (what ``tcbviz plot`` draws for a user's keys)."""

from __future__ import annotations

from typing import Any

import numpy as np

from tcbviz.core._hermite_spline import HermiteSpline
from tcbviz.figures._style import CURVE, INCOMING, INK, OUTGOING, SAMPLES_PER_SEGMENT, sample_times
from tcbviz.rendering._mpl import new_figure

#: At most this many curve samples are drawn: a 6 × 5 inch figure at 100 dpi is 600 pixels
#: wide, so more would only cost time and memory (10⁶ keys × 80 samples was 29 GB).
SAMPLE_BUDGET = 200_000
#: Tangent handles are drawn for at most this many keys; beyond, they would be a smear.
HANDLE_LIMIT = 2_000
#: The colour of beads (as in the arc-length figure's constant-speed panel).
BEAD = "#2ca02c"


def handle_segments(spline: HermiteSpline) -> tuple[np.ndarray, np.ndarray]:
    """The Bézier handles of every key: ``P - Δ_in/3 · T^I`` to ``P`` and ``P`` to ``P + Δ_out/3 · T^O``.

    ``Δ_in`` is the step of the segment arriving at the key and ``Δ_out`` of the one leaving
    it; on a closed curve key 0's arriving segment is the closing one, ``times[n] - times[n-1]``.
    An end key of an open curve gets the step of its only segment on both sides.

    Returns
    -------
    (ndarray, ndarray)
        Incoming and outgoing handles, each of shape ``(n, 2, d)``.
    """
    n = len(spline.points)
    before, after = spline.steps_around()
    p = spline.points
    with np.errstate(over="ignore", invalid="ignore"):  # a handle may pass float64: inf
        incoming = np.stack([p - (before[:n, None] / 3) * spline.incoming, p], axis=1)
        outgoing = np.stack([p, p + (after[:n, None] / 3) * spline.outgoing], axis=1)
    return incoming, outgoing


def bead_times(spline: HermiteSpline, beads: int, by: str = "length") -> np.ndarray:
    """The times of ``beads`` points on the curve, first and last key included, at equal
    steps of arc length (``by="length"``: a constant-speed motion) or of time."""
    if by == "time":
        return np.linspace(spline.times[0], spline.times[-1], beads)
    if by != "length":
        raise ValueError(f"by must be 'length' or 'time'; got {by!r}")
    if spline.length == 0.0:
        raise ValueError("the curve has length 0 (every key at one point): no beads to space by length")
    return spline.at_constant_speed(beads)


def plot_spline(
    spline: HermiteSpline, *, title: str = "", tangents: bool = True, beads: int = 0, by: str = "length"
) -> Any:
    """A figure of ``spline``: 1-D keys against time, 2-D in the plane, 3-D in perspective.

    Every sample is drawn at its own time, so the curve passes through every key. Large
    curves are drawn at the figure's resolution: at most :data:`SAMPLE_BUDGET` samples (never
    fewer than the keys themselves), and handles only up to :data:`HANDLE_LIMIT` keys.

    Parameters
    ----------
    spline : HermiteSpline
        A TCBSpline, or any HermiteSpline (a key table read back, say).
    title : str
        Title above the plot; ``$...$`` is mathtext.
    tangents : bool
        Draw each key's incoming and outgoing tangents as Bézier handles (Δ/3 · T), see
        :func:`handle_segments`.
    beads : int
        Mark this many beads along the curve (none when 0), see :func:`bead_times`.
    by : {"length", "time"}
        Space the beads by arc length or by time.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    ValueError
        If the keys have more than 3 coordinates.
    """
    from matplotlib.collections import LineCollection

    dim = spline.dim
    if dim > 3:
        raise ValueError(f"plot draws keys of 1, 2 or 3 coordinates; these have {dim}")
    segments = len(spline.times) - 1
    per_segment = int(np.clip(SAMPLE_BUDGET // segments, 1, SAMPLES_PER_SEGMENT))
    t = sample_times(spline.times, per_segment)
    xy = spline(t)
    keys = spline.points
    if spline.ends == "closed":  # the loop returns to key 0 at the last time
        keys = np.vstack([keys, keys[:1]])
    key_style = {"color": INK, "linestyle": "none", "marker": "o", "markersize": 4 if len(keys) < 500 else 1}
    fig = new_figure(6.0, 5.0)
    if dim == 1:
        ax = fig.add_axes((0.12, 0.1, 0.83, 0.8))
        ax.plot(t, xy[:, 0], color=CURVE)
        ax.plot(spline.times, keys[:, 0], zorder=4, **key_style)
        ax.set_xlabel("time t")
        ax.set_ylabel("x")
    elif dim == 2:
        ax = fig.add_axes((0.1, 0.08, 0.85, 0.82))
        ax.plot(xy[:, 0], xy[:, 1], color=CURVE)
        ax.plot(keys[:, 0], keys[:, 1], zorder=4, **key_style)
        if tangents and len(spline.points) <= HANDLE_LIMIT:
            incoming, outgoing = handle_segments(spline)
            # a handle beyond float64 (a key near 1.8e308 with a large tangent) is not drawn
            incoming = incoming[np.isfinite(incoming).all(axis=(1, 2))]
            outgoing = outgoing[np.isfinite(outgoing).all(axis=(1, 2))]
            ax.add_collection(LineCollection(incoming, colors=INCOMING, linewidths=1, zorder=3))
            ax.add_collection(LineCollection(outgoing, colors=OUTGOING, linewidths=1, zorder=3))
        ax.set_aspect("equal", adjustable="datalim")
    else:
        ax = fig.add_axes((0.02, 0.02, 0.96, 0.9), projection="3d")
        ax.plot(xy[:, 0], xy[:, 1], xy[:, 2], color=CURVE)
        ax.plot(keys[:, 0], keys[:, 1], keys[:, 2], **key_style)
    if beads:
        at = bead_times(spline, beads, by)
        where = spline(at)
        bead_style = {
            "color": BEAD,
            "linestyle": "none",
            "marker": "o",
            "markersize": 3,
            "zorder": 3.5,
        }  # under the keys
        if dim == 1:
            ax.plot(at, where[:, 0], **bead_style)
        elif dim == 2:
            ax.plot(where[:, 0], where[:, 1], **bead_style)
        else:
            ax.plot(where[:, 0], where[:, 1], where[:, 2], **bead_style)
    if spline.rule is None:  # a HermiteSpline: tangents as given (a key table, glTF)
        default = (
            f"{len(spline.points)} keys, tangents as given{', closed' if spline.ends == 'closed' else ''}"
        )
    else:
        default = f"{len(spline.points)} keys, rule {spline.rule}, ends {spline.ends}"
    if beads:
        default += f", {beads} beads by {by}"
    ax.set_title(title or default, fontsize=10)
    return fig
