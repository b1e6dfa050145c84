"""3-D figures with pyvista: a TCB space curve, and the surfaces swept by one parameter."""

from __future__ import annotations

from typing import Any

import numpy as np

from tcbviz.core._spline import TCBSpline
from tcbviz.figures import FigureSpec
from tcbviz.figures._draw import sample
from tcbviz.rendering._vtk import new_plotter

#: Seven keys of a space curve, and the key the figures vary.
KEYS = (
    (0.0, 0.0, 0.0),
    (1.5, 2.0, 0.8),
    (3.5, 2.4, 2.2),
    (5.0, 0.6, 2.6),
    (6.8, 0.8, 1.0),
    (8.0, 2.8, 0.6),
    (9.5, 2.2, 2.4),
)
KEY = 3
#: How far (in degrees) the camera tilts away from the normal of the scene's best-fit plane.
TILT = 30.0
TUBE = "#8fb3de"
SPHERE = "#333333"
RED = "#d62728"
INCOMING = "#e07b00"
#: 3-D figures draw no text and llvmpipe without anti-aliasing is bit-identical across runs
#: (and, per the reference sheet, across Mesa 22-25): any differing pixel is a change. The
#: geometry is recorded as VTK stores it, in float32: its tolerance is float32's precision
#: (a tension change of 0.01 moves points by ~1e-2).
STRICT = {"image_unexplained": 0.0, "graphics_pixels": 0, "data_rtol": 1e-6, "data_atol": 1e-6}
OUTGOING = "#2a9d3f"


def _frame(plotter: Any, points: np.ndarray, zoom: float = 1.2) -> None:
    """Look at the scene across the best-fit plane of ``points``, tilted, fitted to its bounds.

    The plane's normal (the least principal axis) shows a planar fan face-on; the tilt
    toward the first principal axis keeps some depth. Deterministic: it depends only on the
    points.
    """
    centred = points - points.mean(axis=0)
    axes = np.linalg.svd(centred, full_matrices=False)[2]
    along, across, normal = axes[0], axes[1], axes[2]
    if np.dot(along, points[-1] - points[0]) < 0:  # the first key on the left
        along = -along
    if normal[2] < 0:  # look from above
        normal = -normal
    tilt = np.radians(TILT)
    direction = np.cos(tilt) * normal - np.sin(tilt) * across
    # The SVD runs in OpenBLAS, whose kernels differ by CPU in the last bits: round the view
    # so that the pixels and the recorded camera cannot depend on them.
    direction = np.round(direction, 9)
    # screen-right is along - direction (direction . along): the curve reads left to right
    plotter.view_vector(direction, viewup=np.round(np.cross(direction, along), 9))
    low, high = points.min(axis=0), points.max(axis=0)
    plotter.reset_camera(bounds=np.column_stack([low, high]).ravel().tolist())
    plotter.camera.zoom(zoom)


def _keys(plotter: Any, points: np.ndarray, red: int, scale: float = 1.0) -> None:
    import pyvista as pv

    for i, p in enumerate(points):
        plotter.add_mesh(
            pv.Sphere(
                radius=scale * (0.22 if i == red else 0.16), center=p, theta_resolution=24, phi_resolution=24
            ),
            color=RED if i == red else SPHERE,
            smooth_shading=True,
        )


def _tube(plotter: Any, spline: TCBSpline, radius: float, color: str, opacity: float = 1.0) -> None:
    import pyvista as pv

    line = pv.lines_from_points(sample(spline, per_segment=40))
    plotter.add_mesh(line.tube(radius=radius, n_sides=16), color=color, opacity=opacity, smooth_shading=True)


def _arrow(plotter: Any, start: np.ndarray, vector: np.ndarray, color: str) -> None:
    import pyvista as pv

    length = float(np.linalg.norm(vector))
    if length == 0.0:
        return
    plotter.add_mesh(
        pv.Arrow(
            start=start, direction=vector, scale=length, tip_length=0.22, tip_radius=0.1, shaft_radius=0.04
        ),
        color=color,
    )


def space_curve(points: tuple, key: int, continuity: float) -> Any:
    """A space curve as a tube through its keys, with both tangents at one key as arrows."""
    points_ = np.array(points)
    continuity_ = np.zeros(len(points_))
    continuity_[key] = continuity
    spline = TCBSpline(points_, continuity=continuity_, ends="duplicate")
    plotter = new_plotter()
    _tube(plotter, spline, 0.07, TUBE)
    _keys(plotter, points_, key)
    scale = 1.0  # three times the Bézier handle Δ/3·T, for legibility
    _arrow(plotter, points_[key] - scale * spline.incoming[key], scale * spline.incoming[key], INCOMING)
    _arrow(plotter, points_[key], scale * spline.outgoing[key], OUTGOING)
    plotter.add_legend(
        [["incoming tangent", INCOMING], ["outgoing tangent", OUTGOING]],
        bcolor="white",
        border=True,
        size=(0.26, 0.1),
        loc="upper left",
        face="-",
    )
    _frame(plotter, sample(spline), zoom=1.1)
    return plotter


#: Scalar-bar placement shared by the coloured 3-D figures: horizontal, at the bottom.
SCALAR_BAR = {
    "vertical": False,
    "position_x": 0.3,
    "position_y": 0.04,
    "width": 0.4,
    "height": 0.07,
    "n_labels": 5,
    "fmt": "%.1f",
    "color": "black",
    "title_font_size": 16,
    "label_font_size": 14,
}


def speed_tubes(points: tuple, times: tuple, rules: tuple, offset: float) -> Any:
    """One tube per rule, coloured by speed |dX/dt|, side by side (shifted by ``offset`` in z)."""
    import pyvista as pv

    points_, times_ = np.array(points), np.array(times)
    plotter = new_plotter()
    splines = [TCBSpline(points_, times_, rule=rule, ends="duplicate") for rule in rules]
    t = np.linspace(times_[0], times_[-1], 600)
    speeds = [np.linalg.norm(s.derivative(t), axis=-1) for s in splines]
    limits = (0.0, float(np.ceil(max(v.max() for v in speeds))))
    shift = np.array([0.0, 0.0, offset])
    everything = []
    for k, (rule, spline, speed) in enumerate(zip(rules, splines, speeds)):
        where = spline(t) + k * shift
        everything.append(where)
        line = pv.lines_from_points(where)
        line.point_data["speed"] = speed
        plotter.add_mesh(
            line.tube(radius=0.09, n_sides=16),
            scalars="speed",
            cmap="viridis",
            clim=limits,
            smooth_shading=True,
            scalar_bar_args=SCALAR_BAR,
            show_scalar_bar=k == 0,
        )
        _keys(plotter, points_ + k * shift, red=-1, scale=0.8)
        where_label = ("upper tube", "lower tube", "third tube")[k]
        plotter.add_text(
            f"{rule} ({where_label})",
            position=(0.03, 0.9 - 0.06 * k),
            viewport=True,
            font_size=11,
            color="black",
        )
    _frame(plotter, np.vstack(everything), zoom=1.05)
    return plotter


def parameter_sweep(points: tuple, key: int, parameter: str, steps: int) -> Any:
    """The surface the curve sweeps as one key's parameter runs from −1 to 1."""
    import pyvista as pv

    points_ = np.array(points)
    values = np.linspace(-1.0, 1.0, steps)
    # a key's parameters change only the two segments that meet there: sweep those
    t = np.linspace(key - 1, key + 1, 161)
    curves = []
    for value in values:
        setting = np.zeros(len(points_))
        setting[key] = value
        curves.append(TCBSpline(points_, ends="duplicate", **{parameter: setting})(t))
    grid = np.stack(curves)  # (steps, samples, 3)
    surface = pv.StructuredGrid(*(np.ascontiguousarray(grid[..., k].T)[:, :, None] for k in range(3)))
    surface.point_data[parameter] = np.repeat(values, grid.shape[1])
    plotter = new_plotter()
    plotter.add_mesh(
        surface,
        scalars=parameter,
        cmap="coolwarm",
        clim=(-1, 1),
        smooth_shading=True,
        scalar_bar_args={**SCALAR_BAR, "title": f"{parameter} at the red key"},
    )
    _tube(plotter, TCBSpline(points_, ends="duplicate"), 0.025, "#222222")
    _keys(plotter, points_, key, scale=0.5)
    _frame(
        plotter,
        np.vstack([points_[key - 2 : key], grid.reshape(-1, 3), points_[key + 1 : key + 3]]),
        zoom=1.1,
    )
    return plotter


def _sweep(parameter: str, effect: str) -> FigureSpec:
    return FigureSpec(
        name=f"sweep-{parameter}",
        caption=f"The surface swept by the curve as the {parameter} at the red key runs from −1 "
        f"(blue) to +1 (red) in 21 steps (colour bar), the default curve drawn dark. {effect}",
        source="new: §3, eqs 3–7 in 3-D",
        kind="3d",
        tolerance=STRICT,
        builder=parameter_sweep,
        params={"points": KEYS, "key": KEY, "parameter": parameter, "steps": 21},
    )


FIGURES = [
    FigureSpec(
        name="space-curve",
        caption="A TCB space curve through seven keys, drawn as a tube; at the red key, "
        "continuity −0.6 splits the incoming tangent (orange) from the outgoing one (green). "
        "The arrows are three times the Bézier handle (Δ · T instead of Δ/3 · T), so that they "
        "show at this scale.",
        source="new: Figure 1 in 3-D",
        kind="3d",
        tolerance=STRICT,
        builder=space_curve,
        params={"points": KEYS, "key": KEY, "continuity": -0.6},
    ),
    _sweep(
        "tension",
        "Tension only changes the tangent's length, and each point of the two segments is "
        "affine in it, so every point moves along the key's tangent direction: the surface is "
        "ruled by lines parallel to that tangent.",
    ),
    _sweep(
        "bias",
        "Bias turns the shared tangent from one chord's direction to the other's. Continuity "
        "sweeps the same surface: on the segment leaving the key γ acts as β, on the one "
        "arriving as −β, so as γ runs over [−1, 1] each segment takes the same set of shapes.",
    ),
    FigureSpec(
        name="speed-tube",
        caption="The seven keys at uneven times (steps 1, 3, 1, 2, 0.5, 2), τ = γ = β = 0, under "
        "the note's rule (eberly, eqs 10–11, upper tube) and the per-segment reading of eqs 8–9 "
        "(kochanek-bartels, lower tube), each tube coloured by its speed |dX/dt| (colour bar). "
        "The first changes colour smoothly through every key; the second jumps at each key "
        "where the steps differ.",
        source="new: §4 in 3-D",
        kind="3d",
        tolerance=STRICT,
        builder=speed_tubes,
        params={
            "points": KEYS,
            "times": (0.0, 1.0, 4.0, 5.0, 7.0, 7.5, 9.5),
            "rules": ("eberly", "kochanek-bartels"),
            "offset": 2.5,
        },
    ),
]
