"""The data layer of anyone's figure reads the same on every supported matplotlib.

Oracle: matplotlib's own class hierarchy and artists. The head-to-head benchmark found that
matplotlib 3.9 has no get_sizes() on a LineCollection or a contour set (the data layer
crashed there), and that 3.10 draws fill_between as a new FillBetweenPolyCollection class
(the data layer named it, and every 3.9 run failed).
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from tcbviz.rendering._data import figure_data


def _axes():
    fig = Figure(figsize=(4, 3), dpi=80)
    return fig, fig.add_subplot()


def test_collections_are_named_by_a_class_every_version_has():
    fig, ax = _axes()
    t = np.linspace(0, 1, 20)
    ax.fill_between(t, t, t + 1)
    ax.errorbar(t[:5], t[:5], yerr=0.1)
    x, y = np.meshgrid(t, t)
    ax.contour(x, y, x * y, levels=3)
    ax.scatter(t, t, s=9)
    types = [c["type"] for c in figure_data(fig)["axes"][0]["collections"]]
    assert types == ["PolyCollection", "LineCollection", "ContourSet", "PathCollection"]
    sizes = ["sizes" in c for c in figure_data(fig)["axes"][0]["collections"]]
    assert sizes == [False, False, False, True]  # marker sizes only where there are markers


def test_images_are_in_the_data_layer_and_a_change_of_values_shows():
    fig, ax = _axes()
    image = ax.imshow(np.arange(30 * 40.0).reshape(30, 40))
    before = figure_data(fig)["axes"][0]["images"][0]
    assert before["shape"] == [30, 40] and before["cmap"] == "viridis"
    assert len(before["values"]) == 15 and len(before["values"][0]) == 14  # 2 x 3 blocks
    image.set_data(np.arange(30 * 40.0).reshape(30, 40) * 1.005)
    after = figure_data(fig)["axes"][0]["images"][0]
    assert after["values"] != before["values"]


def test_figures_without_images_have_no_images_key():
    fig, ax = _axes()
    ax.plot([0, 1], [0, 1])
    assert "images" not in figure_data(fig)["axes"][0]


def test_a_3d_figures_labels_are_in_its_data_layer():
    """Was a bug: 3-D labels and colour-bar titles were only in the image. Oracle: the strings
    the figure's code passes to pyvista, and a label changed by hand."""
    from tcbviz.figures import REGISTRY
    from tcbviz.regression._datadiff import compare_data
    from tcbviz.rendering._data import mesh_data

    spec = REGISTRY["speed-tube"]
    plotter = spec.builder(**spec.params)
    try:
        before = mesh_data(plotter)
        assert "text: eberly (upper tube)" in before["texts"]
        assert any(t.startswith("scalar bar: speed") for t in before["texts"])
        label = next(
            a
            for a in plotter.actors.values()
            if hasattr(a, "GetInput") and a.GetInput() == "eberly (upper tube)"
        )
        label.SetInput("eberly")
        after = mesh_data(plotter)
    finally:
        plotter.close()
    assert not compare_data(before, after).equal
