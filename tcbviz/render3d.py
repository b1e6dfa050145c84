"""Moved: headless pyvista rendering to :mod:`tcbviz.rendering.vtk`, ``mesh_data`` to
:mod:`tcbviz.rendering.data`.

These names keep working as imports. A patch must go where a function now lives.
"""

from tcbviz.rendering.data import mesh_data
from tcbviz.rendering.vtk import (
    WINDOW_SIZE,
    HeadlessRenderingError,
    ensure_headless,
    graphics_png,
    new_plotter,
    renderer_info,
    screenshot_png,
)

__all__ = [
    "WINDOW_SIZE",
    "HeadlessRenderingError",
    "ensure_headless",
    "graphics_png",
    "mesh_data",
    "new_plotter",
    "renderer_info",
    "screenshot_png",
]
