"""Deterministic matplotlib rendering: the shared style, byte-stable saving, the data drawn.

Figures are made with :class:`matplotlib.figure.Figure` directly (no pyplot, no global
state) inside the package's style, laid out at fixed axes positions (no tight bounding box,
so a font change cannot move the drawing), and saved with no timestamps, so the same figure
on the same software stack is the same bytes in PNG, SVG and PDF.
"""

from __future__ import annotations

import io
from collections.abc import Iterator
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


def save(fig: Any, fmt: str) -> bytes:
    """The figure's bytes in ``fmt`` ('png', 'svg' or 'pdf'), free of timestamps."""
    if fmt not in FORMATS:
        raise ValueError(f"format must be one of {', '.join(map(repr, FORMATS))}; got {fmt!r}")
    buffer = io.BytesIO()
    fig.savefig(buffer, format=fmt, metadata=FORMATS[fmt])
    return buffer.getvalue()


def graphics_png(fig: Any) -> bytes:
    """The figure as PNG with every text hidden: the layer font drift cannot touch."""
    from matplotlib.text import Text

    texts = [t for t in fig.findobj(Text) if t.get_visible()]
    for text in texts:
        text.set_visible(False)
    try:
        return save(fig, "png")
    finally:
        for text in texts:
            text.set_visible(True)


def _numbers(values: Any) -> list[Any]:
    return np.asarray(values, dtype=np.float64).tolist()


def _color(value: Any) -> list[float]:
    from matplotlib.colors import to_rgba_array

    return _numbers(to_rgba_array(value))


def _line(line: Any) -> dict[str, Any]:
    return {
        "xy": _numbers(line.get_xydata()),
        "color": _color(line.get_color()),
        "width": float(line.get_linewidth()),
        "style": str(line.get_linestyle()),
        "marker": str(line.get_marker()),
        "alpha": line.get_alpha(),
        "zorder": float(line.get_zorder()),
    }


#: Collection classes by the name the data layer records: the first of these in a
#: collection's class hierarchy, so that a subclass a newer matplotlib introduces (3.10's
#: FillBetweenPolyCollection is a PolyCollection) is the same data on every version.
_STABLE_COLLECTIONS = (
    "PathCollection", "PolyCollection", "LineCollection", "QuadMesh", "PolyQuadMesh",
    "ContourSet", "TriMesh", "EventCollection", "PatchCollection",
)  # fmt: skip


def _collection(collection: Any) -> dict[str, Any]:
    paths = [_numbers(p.vertices) for p in collection.get_paths()]
    names = [cls.__name__ for cls in type(collection).__mro__]
    entry = {
        "type": next((n for n in _STABLE_COLLECTIONS if n in names), names[0]),
        "offsets": _numbers(collection.get_offsets()),
        "paths": paths if len(paths) < 200 else paths[:: len(paths) // 100],
        "facecolor": _color(collection.get_facecolor()) if len(collection.get_facecolor()) else [],
        "edgecolor": _color(collection.get_edgecolor()) if len(collection.get_edgecolor()) else [],
    }
    if "PathCollection" in names:  # marker sizes; other collections have none (or, by version, no get_sizes)
        entry["sizes"] = _numbers(collection.get_sizes())
    entry["zorder"] = float(collection.get_zorder())
    return entry


def _patch(patch: Any) -> dict[str, Any]:
    path = patch.get_path()
    transform = patch.get_patch_transform() if hasattr(patch, "get_patch_transform") else None
    vertices = path.vertices if transform is None else transform.transform(path.vertices)
    return {
        "type": type(patch).__name__,
        "vertices": _numbers(vertices),
        "facecolor": _color(patch.get_facecolor()),
        "edgecolor": _color(patch.get_edgecolor()),
    }


def _image(image: Any) -> dict[str, Any]:
    """An image's placement, colour mapping and values, block-averaged to at most 16 × 16,
    and where it is drawn (``frame``: its box as fractions of the figure, origin bottom left;
    left out when the figure is saved cropped, ``savefig.bbox: tight``)."""
    array = np.ma.filled(np.ma.asarray(image.get_array(), dtype=np.float64), np.nan)
    rows, cols = array.shape[:2]
    step_r, step_c = max(1, -(-rows // 16)), max(1, -(-cols // 16))
    blocks = [
        [np.nanmean(array[r : r + step_r, c : c + step_c], axis=(0, 1)) for c in range(0, cols, step_c)]
        for r in range(0, rows, step_r)
    ]
    entry = {
        "extent": _numbers(image.get_extent()),
        "shape": list(array.shape),
        "clim": _no_nan(_numbers([np.nan if v is None else v for v in image.get_clim()])),
        "cmap": image.get_cmap().name,
        "values": _no_nan(_numbers(blocks)),  # a fully masked block is None, not NaN (JSON)
    }
    frame = _frame(image)
    if frame is not None:
        entry["frame"] = frame
    return entry


def _frame(image: Any) -> list[float] | None:
    """Where an image is drawn, as fractions of its figure (x0, y0, x1, y1; origin bottom left)."""
    import matplotlib

    figure = image.get_figure()
    if figure is None or matplotlib.rcParams["savefig.bbox"] == "tight":
        return None  # a cropped PNG: fractions of the figure are not fractions of the file
    box = image.get_window_extent()
    if box is None or not np.all(np.isfinite(box.extents)):
        return None
    width, height = figure.bbox.width, figure.bbox.height
    return _numbers([box.x0 / width, box.y0 / height, box.x1 / width, box.y1 / height])


def _tick_labels(fig: Any) -> list[Any]:
    """Every visible tick label of every axis: text the axis locator and formatter chose."""
    found = []
    for ax in fig.axes:
        for axis in (getattr(ax, name, None) for name in ("xaxis", "yaxis", "zaxis")):
            if axis is None:
                continue
            for text in [*axis.get_majorticklabels(), *axis.get_minorticklabels()]:
                if text.get_visible() and text.get_text().strip():
                    found.append(text)
    return found


def _no_nan(values: Any) -> Any:
    if isinstance(values, list):
        return [_no_nan(v) for v in values]
    return None if isinstance(values, float) and values != values else values


def _text(text: Any) -> dict[str, Any]:
    entry: dict[str, Any] = {
        "text": text.get_text(),
        "position": _numbers(text.get_position()),
        "size": float(text.get_fontsize()),
        "font": text.get_fontname(),
        "weight": str(text.get_fontweight()),
        "color": _color(text.get_color()),
    }
    if hasattr(text, "xyann"):  # annotations carry their arrows: record both ends
        entry["xy"] = _numbers(text.xy)
        entry["xytext"] = _numbers(text.xyann)
    return entry


def figure_data(fig: Any) -> dict[str, Any]:
    """The numbers and strings a figure draws, read back from its artists.

    Every axes' position and limits, every line's vertices, every collection's offsets and
    paths, every patch's outline, every visible text with its position (and, under ``ticks``,
    which of them are tick labels, chosen by the axis, not the figure's code): what the data layer
    of the regression tests compares. It is read from the finished figure, so it holds what
    is drawn, not what a builder meant to draw. Call it right after the figure was saved as
    PNG: drawing settles some positions (axes titles), and a later draw with other artists
    hidden may move them.
    """
    from matplotlib.text import Text

    axes = []
    for ax in fig.axes:
        entry: dict[str, Any] = {
            "position": _numbers(ax.get_position().bounds),
            "xlim": _numbers(ax.get_xlim()),
            "ylim": _numbers(ax.get_ylim()),
            "lines": [_line(line) for line in ax.lines],
            "collections": [_collection(c) for c in ax.collections],
            "patches": [_patch(p) for p in ax.patches],
        }
        if hasattr(ax, "get_zlim"):
            entry["zlim"] = _numbers(ax.get_zlim())
        if ax.images:  # only where there are images: other figures' data stay as they were
            entry["images"] = [_image(image) for image in ax.images]
        axes.append(entry)
    shown = [t for t in fig.findobj(Text) if t.get_visible() and t.get_text().strip()]
    chosen = {id(t) for t in _tick_labels(fig)}
    data = {"size": _numbers(fig.get_size_inches()), "axes": axes, "texts": [_text(t) for t in shown]}
    ticks = [i for i, t in enumerate(shown) if id(t) in chosen]
    if ticks:  # which texts the axes chose: another matplotlib may choose others (see compare)
        data["ticks"] = ticks
    return data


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
