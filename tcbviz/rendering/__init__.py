"""Deterministic rendering, shared by the figures and the regression engine.

- :mod:`tcbviz.rendering.mpl`: matplotlib without pyplot, in the package's style, saved
  without timestamps (the same figure is the same bytes), and its text-free layer;
- :mod:`tcbviz.rendering.vtk`: pyvista off screen on Mesa's software renderer (EGL), with a
  clear error where that is missing, and its text-free layer;
- :mod:`tcbviz.rendering.data`: what a figure of either kind draws, as numbers and strings.
"""
