"""Moved: matplotlib rendering to :mod:`tcbviz.rendering.mpl`, the data layer to
:mod:`tcbviz.rendering.data`.

These names keep working as imports. A patch must go where a function now lives (for the
style, ``tcbviz.rendering.mpl.style``).
"""

from tcbviz.rendering.data import figure_data
from tcbviz.rendering.mpl import FORMATS, STYLE, embed_png, graphics_png, new_figure, save, style

__all__ = ["FORMATS", "STYLE", "embed_png", "figure_data", "graphics_png", "new_figure", "save", "style"]
