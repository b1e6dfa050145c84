"""A small third-party project's figures (not TCB): twelve matplotlib figures, three pyvista scenes.

``MUTATION`` (an environment variable) applies one real change, the kind a code change makes:
a sub-pixel shift of data, a colour, a line width, a label, a one-pixel move, a marker size,
a mesh scale, a camera turn. The head-to-head benchmark runs the same suite under pytest-mpl,
pytest-pyvista and tcbviz with each of them.
"""

from __future__ import annotations

import os

import numpy as np
from matplotlib.figure import Figure

MUTATION = os.environ.get("MUTATION", "")

#: Each mutation and the figures it changes.
MUTATIONS = {
    "data +1e-3": ["damped", "decay", "errorbars"],
    "colour": ["damped", "bars", "scatter"],
    "line width 1.5 -> 1.6": ["damped", "steps", "decay"],
    "title text": ["damped", "histogram"],
    "axes moved 1 px": ["contour", "fill"],
    "marker size 6 -> 6.3": ["scatter", "errorbars"],
    "image values +0.5%": ["heatmap"],
    "annotation moved": ["annotated"],
    "mesh scaled 1.001": ["sphere", "tube"],
    "mesh colour": ["cube"],
    "camera turned 0.2 deg": ["sphere"],
}


def _on(name: str) -> bool:
    return name == MUTATION


def _fig(position=(0.12, 0.12, 0.82, 0.78), movable=False):
    fig = Figure(figsize=(4, 3), dpi=80)
    if movable and _on("axes moved 1 px"):
        position = (position[0] + 1 / 320, *position[1:])
    return fig, fig.add_axes(position)


def damped():
    fig, ax = _fig()
    t = np.linspace(0, 10, 400)
    y = np.exp(-0.3 * t) * np.cos(3 * t) + (1e-3 if _on("data +1e-3") else 0)
    ax.plot(
        t,
        y,
        color="#1f77b4" if not _on("colour") else "#2f87c4",
        lw=1.6 if _on("line width 1.5 -> 1.6") else 1.5,
    )
    ax.set_title("Damped oscillation" if not _on("title text") else "Damped oscilation")
    return fig


def decay():
    fig, ax = _fig()
    t = np.linspace(0, 5, 200)
    ax.semilogy(
        t,
        np.exp(-t) * (1 + (1e-3 if _on("data +1e-3") else 0)),
        lw=1.6 if _on("line width 1.5 -> 1.6") else 1.5,
    )
    return fig


def bars():
    fig, ax = _fig()
    ax.bar(["a", "b", "c", "d"], [3, 5, 2, 4], color="#ff7f0e" if not _on("colour") else "#ef6f0e")
    return fig


def scatter():
    fig, ax = _fig()
    rng = np.random.default_rng(0)
    x, y = rng.normal(size=(2, 60))
    ax.scatter(
        x,
        y,
        s=(6.3 if _on("marker size 6 -> 6.3") else 6) ** 2,
        color="#2ca02c" if not _on("colour") else "#3cb03c",
    )
    return fig


def steps():
    fig, ax = _fig()
    ax.step(np.arange(10), np.arange(10) % 4, lw=1.6 if _on("line width 1.5 -> 1.6") else 1.5)
    return fig


def histogram():
    fig, ax = _fig()
    rng = np.random.default_rng(1)
    ax.hist(rng.normal(size=500), bins=20)
    ax.set_title("Histogram" if not _on("title text") else "Histogramm")
    return fig


def contour():
    fig, ax = _fig(movable=True)
    x, y = np.meshgrid(np.linspace(-2, 2, 60), np.linspace(-2, 2, 60))
    ax.contour(x, y, np.exp(-(x**2 + y**2)), levels=6)
    return fig


def fill():
    fig, ax = _fig(movable=True)
    t = np.linspace(0, 6, 100)
    ax.fill_between(t, np.sin(t) - 0.3, np.sin(t) + 0.3, alpha=0.4)
    return fig


def errorbars():
    fig, ax = _fig()
    x = np.arange(8)
    ax.errorbar(
        x,
        x**0.5 + (1e-3 if _on("data +1e-3") else 0),
        yerr=0.2,
        fmt="o",
        ms=6.3 if _on("marker size 6 -> 6.3") else 6,
    )
    return fig


def heatmap():
    fig, ax = _fig()
    values = np.add.outer(np.arange(12), np.arange(16)) * (1.005 if _on("image values +0.5%") else 1.0)
    ax.imshow(values, vmin=0, vmax=30)
    return fig


def polar():
    fig = Figure(figsize=(4, 3), dpi=80)
    ax = fig.add_axes((0.1, 0.1, 0.8, 0.8), projection="polar")
    theta = np.linspace(0, 2 * np.pi, 200)
    ax.plot(theta, 1 + 0.3 * np.cos(5 * theta))
    return fig


def annotated():
    fig, ax = _fig()
    ax.plot([0, 1, 2], [0, 1, 0])
    ax.annotate(
        "peak",
        xy=(1, 1),
        xytext=(1.2 if not _on("annotation moved") else 1.21, 0.8),
        arrowprops={"arrowstyle": "->"},
    )
    return fig


MATPLOTLIB = [
    damped,
    decay,
    bars,
    scatter,
    steps,
    histogram,
    contour,
    fill,
    errorbars,
    heatmap,
    polar,
    annotated,
]


def _plotter():
    import pyvista as pv

    plotter = pv.Plotter(off_screen=True, window_size=(240, 180))
    plotter.set_background("white")
    return plotter


def sphere():
    import pyvista as pv

    plotter = _plotter()
    mesh = pv.Sphere(theta_resolution=24, phi_resolution=24)
    if _on("mesh scaled 1.001"):
        mesh = mesh.scale(1.001)
    plotter.add_mesh(mesh, color="tan")
    plotter.camera_position = "xy"
    if _on("camera turned 0.2 deg"):
        plotter.camera.azimuth = 0.2
    return plotter


def cube():
    import pyvista as pv

    plotter = _plotter()
    plotter.add_mesh(pv.Cube(), color="#8899aa" if not _on("mesh colour") else "#8a9bac", show_edges=True)
    plotter.camera_position = "iso"
    return plotter


def tube():
    import pyvista as pv

    plotter = _plotter()
    t = np.linspace(0, 4 * np.pi, 100)
    points = np.column_stack([np.cos(t), np.sin(t), t / 6])
    if _on("mesh scaled 1.001"):
        points = points * 1.001
    plotter.add_mesh(pv.Spline(points, 200).tube(radius=0.05), color="steelblue")
    plotter.camera_position = "iso"
    return plotter


PYVISTA = [sphere, cube, tube]
