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
    """Every visible text of the figure hidden for as long as the context lasts."""
    from matplotlib.text import Text

    texts = [t for t in fig.findobj(Text) if t.get_visible()]
    for text in texts:
        text.set_visible(False)
    try:
        yield
    finally:
        for text in texts:
            text.set_visible(True)


def graphics_png(fig: Any, savefig: Mapping[str, Any] | None = None) -> bytes:
    """The figure as PNG with every text hidden: the layer font drift cannot touch."""
    with texts_hidden(fig):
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
