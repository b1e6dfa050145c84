"""Every registry figure builds, looks like what its entry says, and renders reproducibly."""

from __future__ import annotations

import io
import os
import subprocess
import sys

import numpy as np
import pytest
from helpers import FRESH_NAMES
from PIL import Image

from tcbviz.figures import REGISTRY, UnknownFigureError, get, render, select
from tcbviz.rendering._vtk import WINDOW_SIZE

NAMES = list(REGISTRY)


def test_registry_covers_every_figure_of_the_note():
    sources = {spec.source for spec in REGISTRY.values()}
    assert {f"Figure {n}" for n in range(1, 7)} <= sources
    assert sum(spec.kind == "3d" for spec in REGISTRY.values()) >= 4
    for spec in REGISTRY.values():
        assert spec.caption.strip() and spec.source.strip()
        assert spec.kind in ("2d", "3d")


@pytest.mark.parametrize("name", NAMES)
def test_every_figure_builds(name):
    """Each entry renders: a decodable PNG of the expected size, a graphics layer, data."""
    spec = REGISTRY[name]
    result = render(spec, ("png", "svg"))
    image = Image.open(io.BytesIO(result.files["png"]))
    graphics = Image.open(io.BytesIO(result.graphics))
    assert image.size == graphics.size
    if spec.kind == "3d":
        assert image.size == WINDOW_SIZE
        assert result.data["actors"], "a 3-D figure draws meshes"
        pixels = np.asarray(image.convert("L"))
        assert (pixels < 250).mean() > 0.01, "something besides background was drawn"
    else:
        assert result.data["axes"] and result.data["texts"]
        assert any(ax["lines"] for ax in result.data["axes"])
        assert result.files["png"] != result.graphics, "the graphics layer hides the text"
    assert result.files["svg"].lstrip().startswith(b"<?xml")


def test_unknown_name_suggests_the_closest():
    with pytest.raises(
        UnknownFigureError,
        match=r"no figure named 'note-3-catmul'; did you mean "
        r"'note-3-catmull-rom'",
    ):
        get("note-3-catmul")
    with pytest.raises(UnknownFigureError, match=r"`tcbviz list` shows all"):
        select(["zzzz"])


def test_fresh_processes_give_identical_bytes_in_every_format(fresh_renders):
    """Reproducible: PNG, SVG, PDF and the text-free layer are the same bytes from two
    separate processes, each of which drew other figures before (``fresh_renders``)."""
    assert [run.returncode for run in fresh_renders] == [0, 0], [run.stderr[-2000:] for run in fresh_renders]
    first, second = (run.stdout.splitlines()[1:] for run in fresh_renders)
    assert first == second
    assert [line.split()[:2] for line in first] == [
        [name, part] for name in FRESH_NAMES for part in ("pdf", "png", "svg", "graphics")
    ]


def test_missing_gl_driver_is_a_clear_error_not_a_segfault():
    """Without Mesa's driver VTK segfaults; tcbviz probes EGL first and names the package."""
    env = {k: v for k, v in os.environ.items() if k != "VTK_DEFAULT_OPENGL_WINDOW"}
    env["LIBGL_DRIVERS_PATH"] = "/nonexistent"
    code = "from tcbviz.figures import REGISTRY, render\nrender(REGISTRY['space-curve'])\n"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert done.returncode == 1, done.stderr[-2000:]
    assert "HeadlessRenderingError" in done.stderr
    assert "apt-get install libgl1-mesa-dri" in done.stderr


def test_the_3d_text_free_layer_hides_labels_legends_and_scalar_bars():
    """Like the 2-D one: VTK draws text with its own FreeType path, which changes with the VTK
    version (measured: the space-curve legend moved 3,893 pixels on VTK 9.4)."""
    import pyvista as pv

    from tcbviz.rendering import _vtk as render3d

    for spec in (s for s in REGISTRY.values() if s.kind == "3d"):
        rendered = render(spec)
        assert rendered.graphics != rendered.files["png"], spec.name
    plotter = render3d.new_plotter()
    plotter.add_mesh(pv.Sphere())
    bare = render3d.screenshot_png(plotter)
    plotter.add_text("label", position=(0.1, 0.9), viewport=True)
    assert render3d.graphics_png(plotter) == bare  # the text is all that was hidden
    plotter.close()
