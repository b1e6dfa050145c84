"""Plot any TCB spline in the tcbviz style (what ``tcbviz plot`` draws for a user's keys)."""

from __future__ import annotations

from typing import Any

import numpy as np

from tcbviz.figures._draw import CURVE, INCOMING, OUTGOING, draw_keys, sample
from tcbviz.render import new_figure
from tcbviz.spline import TCBSpline

__all__ = ["plot_spline"]


def plot_spline(spline: TCBSpline, *, title: str = "", tangents: bool = True) -> Any:
    """A figure of ``spline``: 1-D keys against time, 2-D in the plane, 3-D in perspective.

    Parameters
    ----------
    spline : TCBSpline
    title : str
    tangents : bool
        Draw each key's incoming and outgoing tangents as Bézier handles (Δ/3 · T).

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    ValueError
        If the keys have more than 3 coordinates.
    """
    dim = spline.dim
    if dim > 3:
        raise ValueError(f"plot draws keys of 1, 2 or 3 coordinates; these have {dim}")
    fig = new_figure(6.0, 5.0)
    xy = sample(spline)
    if dim == 1:
        ax = fig.add_axes((0.12, 0.1, 0.83, 0.8))
        t = np.linspace(*spline.domain, len(xy))
        ax.plot(t, xy[:, 0], color=CURVE)
        ax.scatter(spline.times[: len(spline.points)], spline.points[:, 0], s=24, color="#222222", zorder=4)
        ax.set_xlabel("time t")
        ax.set_ylabel("x")
    elif dim == 2:
        ax = fig.add_axes((0.1, 0.08, 0.85, 0.82))
        ax.plot(xy[:, 0], xy[:, 1], color=CURVE)
        draw_keys(ax, spline.points)
        if tangents:
            steps = np.diff(spline.times)
            before = np.concatenate([[steps[0]], steps])[: len(spline.points)]
            after = np.concatenate([steps, [steps[-1]]])[: len(spline.points)]
            for p, t_in, t_out, d_in, d_out in zip(
                spline.points, spline.incoming, spline.outgoing, before, after
            ):
                ax.plot(*np.stack([p - d_in / 3 * t_in, p]).T, color=INCOMING, linewidth=1)
                ax.plot(*np.stack([p, p + d_out / 3 * t_out]).T, color=OUTGOING, linewidth=1)
        ax.set_aspect("equal", adjustable="datalim")
    else:
        ax = fig.add_axes((0.02, 0.02, 0.96, 0.9), projection="3d")
        ax.plot(xy[:, 0], xy[:, 1], xy[:, 2], color=CURVE)
        ax.scatter(*spline.points.T, s=20, color="#222222")
    ax.set_title(title or f"{len(spline.points)} keys, rule {spline.rule}, ends {spline.ends}", fontsize=10)
    return fig
