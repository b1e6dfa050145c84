"""Deterministic matplotlib rendering: the shared style, byte-stable saving, the text-free layer.

Figures are made with :class:`matplotlib.figure.Figure` directly (no pyplot, no global
state) inside the package's style, laid out at fixed axes positions (no tight bounding box,
so a font change cannot move the drawing), and saved with no timestamps, so the same figure
on the same software stack is the same bytes in PNG, SVG and PDF.
"""

from __future__ import annotations

import io
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from importlib.resources import files
from typing import Any

import numpy as np

#: The shipped matplotlib style file that every 2-D figure is drawn in.
STYLE = files("tcbviz") / "style" / "tcbviz.mplstyle"
#: Output formats and the metadata that would otherwise make them differ from run to run.
FORMATS: dict[str, dict[str, Any]] = {
    "png": {"Software": None},
    "svg": {"Date": None, "Creator": None},
    "pdf": {"CreationDate": None, "ModDate": None, "Creator": None, "Producer": None},
}


@contextmanager
def style() -> Iterator[None]:
    """Draw and save inside the tcbviz style; nothing leaks into the caller's rcParams."""
    import matplotlib as mpl
    import matplotlib.style

    with mpl.rc_context(), matplotlib.style.context(str(STYLE)):
        yield


def new_figure(width: float, height: float) -> Any:
    """A pyplot-free figure of ``width`` × ``height`` inches, to be filled at fixed positions."""
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height))


def save(fig: Any, fmt: str, savefig: Mapping[str, Any] | None = None) -> bytes:
    """The figure's bytes in ``fmt`` ('png', 'svg' or 'pdf'), free of timestamps;
    ``savefig``: more keywords for ``Figure.savefig`` (dpi, bbox_inches, facecolor, ...)."""
    if fmt not in FORMATS:
        raise ValueError(f"format must be one of {', '.join(map(repr, FORMATS))}; got {fmt!r}")
    buffer = io.BytesIO()
    fig.savefig(buffer, **{**dict(savefig or {}), "format": fmt, "metadata": FORMATS[fmt]})
    return buffer.getvalue()


@contextmanager
def texts_hidden(fig: Any) -> Iterator[None]:
    """Every text of the figure hidden for as long as the context lasts: the visible ones
    set invisible (so a layout engine lays the figure out without them), and the Agg
    renderer drawing no glyph (tick labels an axis creates while it draws, for ticks it adds
    then, are new texts no one hid)."""
    from matplotlib.backends.backend_agg import RendererAgg
    from matplotlib.text import Text

    texts = [t for t in fig.findobj(Text) if t.get_visible()]
    for text in texts:
        text.set_visible(False)
    draw_text, draw_tex = RendererAgg.draw_text, RendererAgg.draw_tex
    RendererAgg.draw_text = RendererAgg.draw_tex = _no_glyphs  # type: ignore[method-assign]
    try:
        yield
    finally:
        RendererAgg.draw_text, RendererAgg.draw_tex = draw_text, draw_tex  # type: ignore[method-assign]
        for text in texts:
            text.set_visible(True)


def _no_glyphs(*args: Any, **kwargs: Any) -> None:
    """A renderer's text drawing that draws nothing."""


@contextmanager
def layout_kept(fig: Any, positions: list[list[float]] | None = None) -> Iterator[None]:
    """The figure's layout engine off for as long as the context lasts, so that the axes stay
    where its last draw put them (laid out with the text, as in the PNG), or, given
    ``positions`` (one ``[left, bottom, width, height]`` per axes, in figure coordinates),
    where those say. A figure without a layout engine and no ``positions`` is left alone."""
    engine = fig.get_layout_engine()
    if engine is None and positions is None:
        yield
        return
    kept = [ax.get_position(original=True) for ax in fig.axes]
    if engine is not None:
        fig.set_layout_engine("none")
    try:
        for ax, bounds in zip(fig.axes, positions or []):
            ax.set_position(bounds)
        yield
    finally:
        for ax, bounds in zip(fig.axes, kept):
            ax.set_position(bounds)
        if engine is not None:
            fig.set_layout_engine(engine)


def graphics_png(
    fig: Any, savefig: Mapping[str, Any] | None = None, positions: list[list[float]] | None = None
) -> bytes:
    """The figure as PNG with every text hidden: the layer font drift cannot touch.

    Call it after the figure was saved as PNG: a layout engine (tight, constrained) is kept
    from laying the figure out again without its text, so the axes are where the PNG has
    them; ``positions`` puts them elsewhere (see :func:`layout_kept`): a baseline's, to draw
    this figure as the baseline's text extents laid it out.
    """
    with layout_kept(fig, positions), texts_hidden(fig):
        return save(fig, "png", savefig)


def embed_png(png: bytes, formats: list[str]) -> dict[str, bytes]:
    """Wrap a raster image (a 3-D render) in a figure of its own pixel size, per format."""
    from PIL import Image

    image = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))
    height, width = image.shape[:2]
    with style():
        fig = new_figure(width / 150, height / 150)
        ax = fig.add_axes((0, 0, 1, 1))
        ax.imshow(image, interpolation="nearest")
        ax.set_axis_off()
        return {fmt: save(fig, fmt) for fmt in formats}
