"""Deterministic rendering, shared by the figures and the regression engine.

- ``_mpl``: matplotlib without pyplot, in the package's style, saved without timestamps (the
  same figure is the same bytes), and its text-free layer;
- ``_vtk``: pyvista off screen on Mesa's software renderer (EGL), with a clear error
  (:class:`HeadlessRenderingError`) where that is missing, and its text-free layer;
- ``_data``: what a figure of either kind draws, as numbers and strings
  (:func:`figure_data`, :func:`mesh_data`).
"""

from tcbviz._lazy import attach

_HOMES = {
    "HeadlessRenderingError": "._vtk",
    "figure_data": "._data",
    "mesh_data": "._data",
}
__all__ = sorted(_HOMES)
__getattr__, __dir__ = attach(__name__, _HOMES)
