"""What another stack may change without the figure changing: the drift rules.

The baselines' own stack draws the same figure as the same bytes, so there every difference
is a real change. Another matplotlib or FreeType chooses some things itself: the text
extents (and so where a legend's frame and its handles go), how an image is resampled, and
which tick labels an axis picks. These rules say when a difference lies only in such a
choice, so that :func:`tcbviz.regression._compare.judge` reports it instead of failing: the
data layer compares everything the figure's own code decided (:func:`judge_data`), and the
text-free layer's pixels may differ only inside the frames of what the stack lays out
(:func:`only_inside`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from tcbviz.regression._datadiff import DataDiff, compare_data, describe_data
from tcbviz.regression._images import ImageComparisonError, load_image

if TYPE_CHECKING:
    from tcbviz.regression._compare import Tolerance, _Context


_RESAMPLED = "this matplotlib resamples otherwise than the baselines'; the images' values are equal"


def _comparable(data: dict[str, Any], labels: bool = False, placed: bool = False) -> dict[str, Any]:
    """The data as the data layer compares them.

    Never the images' frames: a frame marks where the PNG holds an image, for the drift rule
    of :func:`only_inside`; it follows from the axes recorded beside it and, in a PNG
    cropped to ``savefig.bbox: tight``, from the extent of the text, which is the font's
    choice. With ``labels`` without the texts the axes chose (``ticks``), and
    with ``placed`` without the positions matplotlib derives from the text's extents: those
    of the texts it places beside others (``placed``) and, under a tight or constrained
    layout engine (``layout``), the axes'.
    """
    rest = dict(data)
    if placed:
        rest.pop("placed", None)
        rest["texts"] = _unplaced(data)
    if isinstance(data.get("axes"), list):
        rest["axes"] = [_frameless(ax, position=not (placed and data.get("layout"))) for ax in data["axes"]]
    if isinstance(data.get("legends"), list):  # a legend's frame is laid out from its text
        rest["legends"] = [
            {k: v for k, v in lg.items() if k != "frame"} if isinstance(lg, dict) else lg
            for lg in data["legends"]
        ]
    if labels:
        chosen = set(data.get("ticks", []))
        rest.pop("ticks", None)
        rest["texts"] = [t for i, t in enumerate(rest.get("texts", [])) if i not in chosen]
    return rest


def _unplaced(data: dict[str, Any]) -> list[Any]:
    """The texts, those matplotlib placed beside others (``placed``) without their positions."""
    where = set(data.get("placed", []))
    return [
        {k: v for k, v in t.items() if k != "position"} if i in where and isinstance(t, dict) else t
        for i, t in enumerate(data.get("texts", []))
    ]


def _frameless(ax: Any, position: bool = True) -> Any:
    if not isinstance(ax, dict):
        return ax
    if not position:
        ax = {k: v for k, v in ax.items() if k != "position"}
    if not isinstance(ax.get("images"), list):
        return ax
    images = [
        {k: v for k, v in im.items() if k not in ("frame", "drawn")} if isinstance(im, dict) else im
        for im in ax["images"]
    ]
    return {**ax, "images": images}


def library_choices_in_data(stored: Any, rendered: Any, ctx: _Context) -> list[str]:
    """When the data differ only in what matplotlib decides from the text and the stack that
    draws it differs from the baselines', that is the library's choice, not the figure's:
    drift. The tick labels an axis picks (its locators and formatters: 3.9 and 3.11 label a
    log axis differently), and the positions it derives from text extents (an axis label
    beside its tick labels, a title above them, and under a tight or constrained layout
    engine the axes themselves). Everything the figure's own code decided must still agree.
    """
    if not ctx.raster_drift:
        return []
    labels = "ticks" in stored.data and "ticks" in rendered.data
    placed = ("placed" in stored.data and "placed" in rendered.data) or (
        stored.data.get("layout") is not None and stored.data.get("layout") == rendered.data.get("layout")
    )
    for strip_labels, strip_placed in ((labels, False), (False, placed), (labels, placed)):
        if not (strip_labels or strip_placed):
            continue
        expected = _comparable(stored.data, labels=strip_labels, placed=strip_placed)
        actual = _comparable(rendered.data, labels=strip_labels, placed=strip_placed)
        _as_recorded_then(expected, actual)
        if compare_data(expected, actual, ctx.tol.data_rtol, ctx.tol.data_atol).equal:
            return _choices(stored, rendered, ctx, strip_labels, strip_placed)
    return []


def _choices(stored: Any, rendered: Any, ctx: _Context, labels: bool, placed: bool) -> list[str]:
    from tcbviz import _stacks as stacks

    found = []
    if labels:
        before, after = len(stored.data["ticks"]), len(rendered.data["ticks"])
        found.append(f"only the axes' tick labels differ ({before} -> {after} labels); the axis chooses them")
    if placed:
        layout = stored.data.get("layout")
        axes = f", and the axes, which the {layout} layout places around the text" if layout else ""
        found.append(
            "only positions matplotlib derives from the text's extents differ (axis labels and titles "
            f"beside their tick labels{axes}); the font measures the text"
        )
    return [f"data: {'; '.join(found)} (reported, not failed: {stacks.describe(ctx.stack)})"]


def laid_out_as_the_baseline(stored: Any, rendered: Any, ctx: _Context) -> list[list[float]] | None:
    """The baseline's axes positions, where a layout engine placed this run's axes elsewhere
    from the text's extents on a stack that measures text otherwise, and the figure can be
    drawn again at them (:attr:`Rendered.draw_graphics_at`); else None. Drawn there, the
    text-free layer is the drawing the baseline's text extents laid out, and must agree
    with its baseline pixel for pixel."""
    layout = stored.data.get("layout")
    if not ctx.raster_drift or not layout or rendered.data.get("layout") != layout:
        return None
    if getattr(rendered, "draw_graphics_at", None) is None:
        return None
    old = [ax.get("position") for ax in stored.data.get("axes", []) if isinstance(ax, dict)]
    new = [ax.get("position") for ax in rendered.data.get("axes", []) if isinstance(ax, dict)]
    if len(old) != len(new) or old == new or not all(isinstance(p, list) and len(p) == 4 for p in old):
        return None
    return old


def _image_frames(data: Any) -> list[list[float]]:
    if not isinstance(data, dict):
        return []
    return [
        image["frame"] for ax in data.get("axes", []) for image in ax.get("images", []) if "frame" in image
    ]


def _legend_frames(data: Any) -> list[list[float]]:
    if not isinstance(data, dict) or not isinstance(data.get("legends"), list):
        return []
    return [lg["frame"] for lg in data["legends"] if isinstance(lg, dict) and "frame" in lg]


_LEGENDS = (
    "legends, which are laid out from their entries' text extents, the font's choice; their "
    "place, entries and handles' colours are data and agree"
)


def only_inside(stored: Any, rendered: Any, results: dict[str, Any], ctx: _Context) -> str | None:
    """On a stack whose rasteriser differs, while the data agree: what the text-free layer's
    differences all lie inside, if they do (within 2 px), else None. Images: the library
    resampling the same values otherwise (matplotlib 3.9 and 3.11 do). Legends, this run's
    frame and the baseline's: laid out from the width of the hidden text, which another
    FreeType or matplotlib measures otherwise."""
    legends = _legend_frames(rendered.data) + _legend_frames(stored.data)
    images = _image_frames(rendered.data) + _image_frames(stored.data)  # stored: a re-laid drawing
    if not ctx.raster_drift or not (legends or images) or results.get("graphics") is None:
        return None
    try:
        a = load_image(stored.graphics, "graphics baseline").astype(np.int16)
        b = load_image(results["graphics"], "graphics layer").astype(np.int16)
    except ImageComparisonError:
        return None
    if a.shape != b.shape:
        return None
    differing = np.abs(a - b).max(axis=2) > ctx.tol.channel
    if images and _differences_inside(differing, ctx, images):
        return f"images, which {_RESAMPLED}"
    if legends and _differences_inside(differing, ctx, images + legends):
        return _LEGENDS if not images else f"images and {_LEGENDS}"
    return None


def _differences_inside(differing: np.ndarray, ctx: _Context, frames: list[list[float]]) -> bool:
    """Whether the differing pixels (a mask of the text-free layer) all lie inside
    ``frames``, 2 px wide."""
    differing = differing.copy()
    height, width = differing.shape
    for x0, y0, x1, y1 in frames:  # fractions of the PNG, origin bottom left; rows from the top
        left, right = max(0, int(x0 * width) - 2), min(width, int(np.ceil(x1 * width)) + 2)
        top, bottom = (
            max(0, int(height - y1 * height) - 2),
            min(height, int(np.ceil(height - y0 * height)) + 2),
        )
        differing[top:bottom, left:right] = False
    return int(differing.sum()) <= ctx.tol.graphics_pixels


def judge_data(stored: Any, rendered: Any, tol: Tolerance) -> tuple[DataDiff | None, list[str]]:
    """The data layer: its diff and what fails. The images' and legends' frames are not
    compared, and a baseline recorded before tcbviz recorded some of the data is compared
    without them (see :func:`_as_recorded_then`). An image's values are compared as drawn,
    whatever its origin and extent's direction."""
    if stored.data_error is not None:
        return None, [f"data: {stored.data_error}"]
    expected, actual = _comparable(stored.data), _comparable(rendered.data)
    _as_recorded_then(expected, actual)
    data = compare_data(expected, actual, tol.data_rtol, tol.data_atol)
    if data.equal:
        return data, []
    return data, [
        f"data: {describe_data(data)}; first: {data.details[0]}",
        *_read_in_stored_order(stored, rendered),
    ]


#: What tcbviz's data layer came to record after its first baselines: the figure's keys, and
#: each image's. An older baseline lacks them, and is compared as it was made.
_ADDED = ("ticks", "legends", "placed", "layout")
_ADDED_TO_IMAGES = ("colors", "alpha")


def _as_recorded_then(expected: dict[str, Any], actual: dict[str, Any]) -> None:
    """Leave out of ``actual`` what an older baseline (``expected``) did not record yet
    (``_ADDED``, ``_ADDED_TO_IMAGES``), so that it is compared as it was made."""
    for key in _ADDED:
        if key not in expected:
            actual.pop(key, None)
    for old, new in zip(expected.get("axes") or [], actual.get("axes") or []):
        if not (isinstance(old, dict) and isinstance(new, dict)):
            continue
        for a, b in zip(old.get("images") or [], new.get("images") or []):
            if isinstance(a, dict) and isinstance(b, dict):
                for key in _ADDED_TO_IMAGES:
                    if key not in a:
                        b.pop(key, None)


def _read_in_stored_order(stored: Any, rendered: Any) -> list[str]:
    """Why an image's values may differ only in their order: the baseline was recorded
    before tcbviz read images as drawn (no ``drawn``), and this one had to be flipped."""
    pairs = zip(stored.data.get("axes") or [], rendered.data.get("axes") or [])
    for k, (old, new) in enumerate(pairs):
        for j, (a, b) in enumerate(zip(old.get("images") or [], new.get("images") or [])):
            if isinstance(a, dict) and isinstance(b, dict) and "drawn" not in a and b.get("drawn"):
                return [
                    f"data: axes {k} image {j} was recorded in its stored order, before tcbviz read "
                    f"images as drawn; this one is drawn with its {' and '.join(b['drawn'])} the other "
                    "way round: accept it again (--tcbviz-accept) to record it as drawn"
                ]
    return []
