"""What a figure draws, as numbers and strings: the data layer of the regression checks.

:func:`figure_data` reads a matplotlib figure's artists back, :func:`mesh_data` a pyvista
scene's actors and camera. Both give JSON-like trees (dicts, lists, numbers, strings) that
``tcbviz.regression._datadiff`` compares, free of anything that changes from one
matplotlib, VTK or pyvista version to the next without the drawing changing.
"""

from __future__ import annotations

import contextlib
from typing import Any

import numpy as np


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


def _as_drawn(image: Any, array: np.ndarray) -> tuple[np.ndarray, list[float], list[str]]:
    """The image's values as it is drawn: row 0 at the bottom of its extent in data
    coordinates and column 0 at its left, with the extent as (left, right, bottom, top); and
    what was flipped to get there. ``origin="upper"`` puts row 0 at the extent's last y, and
    an extent may run backwards: two images that draw one picture (an artist that flips its
    array for ``origin="upper"``) are then the same data."""
    x0, x1, y0, y1 = (float(v) for v in image.get_extent())
    flipped = []
    row_0_y, other_y = (y1, y0) if getattr(image, "origin", "lower") == "upper" else (y0, y1)
    if row_0_y > other_y:
        array, flipped = array[::-1], ["rows"]
    if x0 > x1:
        array, flipped = array[:, ::-1], [*flipped, "columns"]
    return array, [min(x0, x1), max(x0, x1), min(y0, y1), max(y0, y1)], flipped


def _image(image: Any, saved: tuple[float, float, float, float] | None) -> dict[str, Any]:
    """An image's placement, colour mapping (its map's name and nine of its colours, and the
    image's alpha) and values as drawn (:func:`_as_drawn`),
    block-averaged to at most 16 × 16, and where it is drawn (``frame``, see :func:`_frame`;
    ``saved`` is :func:`_saved_box`)."""
    stored = np.ma.filled(np.ma.asarray(image.get_array(), dtype=np.float64), np.nan)
    array, extent, flipped = _as_drawn(image, stored)
    rows, cols = array.shape[:2]
    step_r, step_c = max(1, -(-rows // 16)), max(1, -(-cols // 16))
    blocks = [
        [np.nanmean(array[r : r + step_r, c : c + step_c], axis=(0, 1)) for c in range(0, cols, step_c)]
        for r in range(0, rows, step_r)
    ]
    entry = {
        "extent": _numbers(extent),
        "shape": list(array.shape),
        "clim": _no_nan(_numbers([np.nan if v is None else v for v in image.get_clim()])),
        "cmap": image.get_cmap().name,
        # what the map paints, not only its name: two maps may share one ("custom")
        "colors": _numbers(image.get_cmap()(np.linspace(0.0, 1.0, 9))),
        "alpha": None if image.get_alpha() is None else float(image.get_alpha()),
        "values": _no_nan(_numbers(blocks)),  # a fully masked block is None, not NaN (JSON)
        "drawn": flipped,  # not compared: what reading it as drawn flipped
    }
    frame = _frame(image, saved)
    if frame is not None:
        entry["frame"] = frame
    return entry


def _legend(legend: Any, saved: tuple[float, float, float, float] | None) -> dict[str, Any]:
    """A legend as data: where its code asked for it (``loc``) and how each handle is drawn
    (colours, widths, markers: the figure's choices), and where it lies (``frame``, as an
    image's): the frame and the handles' places are laid out from the entries' text extents,
    the font's choice, so they mark a region and are not compared (the entries' strings are
    texts of the data layer)."""
    handles = getattr(legend, "legend_handles", None) or getattr(legend, "legendHandles", [])
    entry: dict[str, Any] = {
        "loc": legend._loc if isinstance(legend._loc, int) else _numbers(legend._loc),
        "handles": [_handle(h) for h in handles if h is not None],
    }
    frame = _frame(legend, saved)
    if frame is not None:
        entry["frame"] = frame
    return entry


def _handle(handle: Any) -> dict[str, Any]:
    """How a legend handle is drawn, without where (its place follows the text)."""
    out: dict[str, Any] = {"kind": type(handle).__name__}
    for name in ("color", "facecolor", "edgecolor", "markerfacecolor", "markeredgecolor"):
        getter = getattr(handle, f"get_{name}", None)
        if callable(getter):
            with contextlib.suppress(TypeError, ValueError):  # not a colour: left out
                out[name] = _color(getter())
    for name in ("linewidth", "markersize", "alpha"):
        getter = getattr(handle, f"get_{name}", None)
        if callable(getter) and getter() is not None:
            out[name] = _numbers(getter())
    for name in ("linestyle", "marker", "hatch"):
        getter = getattr(handle, f"get_{name}", None)
        if callable(getter) and getter() is not None:
            out[name] = str(getter())
    return out


def _frame(image: Any, saved: tuple[float, float, float, float] | None) -> list[float] | None:
    """Where an image (or a legend) is drawn, as fractions of the text-free layer's PNG (x0, y0, x1, y1;
    origin bottom left), the layer the drift rule reads: the whole figure, or with
    ``savefig.bbox: tight`` the box matplotlib crops that PNG to (the tight box of the figure
    without its text, padded by ``savefig.pad_inches``): ``saved``, in inches."""
    figure = image.get_figure()
    if figure is None or saved is None:
        return None
    box = image.get_window_extent()
    if box is None or not np.all(np.isfinite(box.extents)):
        return None
    x0, y0, x1, y1 = (value / figure.dpi for value in box.extents)  # inches, as the crop box
    left, bottom, width, height = saved
    return _numbers(
        [(x0 - left) / width, (y0 - bottom) / height, (x1 - left) / width, (y1 - bottom) / height]
    )


def _saved_box(figure: Any) -> tuple[float, float, float, float] | None:
    """The part of the figure its text-free PNG holds, in inches (left, bottom, width,
    height), as ``savefig`` chooses it from the rcParams; None for an empty figure."""
    import matplotlib

    from tcbviz.rendering._mpl import texts_hidden

    if matplotlib.rcParams["savefig.bbox"] != "tight":
        width, height = figure.get_size_inches()
        return 0.0, 0.0, float(width), float(height)
    with texts_hidden(figure):
        tight = figure.get_tightbbox().padded(
            matplotlib.rcParams["savefig.pad_inches"]
        )  # as savefig crops (text measured at figure dpi)
    if tight.width <= 0 or tight.height <= 0:
        return None
    return float(tight.x0), float(tight.y0), float(tight.width), float(tight.height)


def _fixed(locator: Any) -> bool:
    """Whether the tick positions are the code's: a FixedLocator (``set_xticks``), also inside
    the locator a polar axis wraps around it (``RadialLocator.base``, ``ThetaLocator.base``)."""
    from matplotlib.ticker import FixedLocator

    for _ in range(4):
        if isinstance(locator, FixedLocator):
            return True
        locator = getattr(locator, "base", None)
    return False


def _labels_are_the_codes(axis: Any, which: str) -> bool:
    """Whether the figure's code wrote this axis's ``which`` ("major", "minor") tick labels.

    Fixed strings (``set_xticklabels``, ``set_xticks(labels=…)``, ``set_thetagrids(labels=…)``
    install a FuncFormatter over a dict of them, or a FixedFormatter where the positions are
    not fixed), categories, or the code's own format at the code's own positions. Everything
    else, the default locators and formatters, is the axis's choice, which another matplotlib
    may make otherwise (3.9 and 3.11 label a log axis differently).
    """
    from matplotlib.category import StrCategoryFormatter
    from matplotlib.ticker import FixedFormatter, FormatStrFormatter, FuncFormatter, StrMethodFormatter

    formatter = axis.get_major_formatter() if which == "major" else axis.get_minor_formatter()
    locator = axis.get_major_locator() if which == "major" else axis.get_minor_locator()
    if isinstance(formatter, FixedFormatter | StrCategoryFormatter):
        return True
    return isinstance(formatter, FuncFormatter | StrMethodFormatter | FormatStrFormatter) and _fixed(locator)


def _tick_labels(fig: Any) -> list[Any]:
    """Every visible tick label that the axis chose (its locator and formatter, not the code)."""
    found = []
    for ax in fig.axes:
        for axis in (getattr(ax, name, None) for name in ("xaxis", "yaxis", "zaxis")):
            if axis is None:
                continue
            for which in ("major", "minor"):
                if _labels_are_the_codes(axis, which):
                    continue
                texts = axis.get_majorticklabels() if which == "major" else axis.get_minorticklabels()
                found += [t for t in texts if t.get_visible() and t.get_text().strip()]
    return found


def _layout_from_text(fig: Any) -> str | None:
    """``"tight"`` or ``"constrained"`` when such a layout engine places the figure's axes
    (from the extents of the text around them), else None."""
    engine = fig.get_layout_engine()
    name = type(engine).__name__ if engine is not None else ""
    return {"TightLayoutEngine": "tight", "ConstrainedLayoutEngine": "constrained"}.get(name)


def _placed_from_text(fig: Any) -> list[Any]:
    """The texts matplotlib places from other texts' extents as it draws: each axis's label
    (beside its tick labels), its offset text, and the axes' titles (raised above top tick
    labels). Their strings, sizes and colours are the code's; their positions the font's."""
    found = []
    for ax in fig.axes:
        for axis in (getattr(ax, name, None) for name in ("xaxis", "yaxis", "zaxis")):
            if axis is None:
                continue
            found.append(axis.get_offset_text())
            if getattr(axis, "_autolabelpos", True):  # not where set_label_coords placed it
                found.append(axis.label)
        if getattr(ax, "_autotitlepos", None) is not False:  # not where set_title(y=...) put it
            found += [
                getattr(ax, name) for name in ("title", "_left_title", "_right_title") if hasattr(ax, name)
            ]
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


def _axes(ax: Any, saved: tuple[float, float, float, float] | None) -> dict[str, Any]:
    """One axes' position, limits, lines, collections, patches (and z limits, and images)."""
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
        entry["images"] = [_image(image, saved) for image in ax.images]
    return entry


def figure_data(fig: Any) -> dict[str, Any]:
    """The numbers and strings a figure draws, read back from its artists.

    Every axes' position and limits, every line's vertices, every collection's offsets and
    paths, every patch's outline, every visible text with its position (and, under ``ticks``,
    which of them are tick labels the axis chose, not the figure's code: see
    ``_labels_are_the_codes``): what the data layer
    of the regression tests compares. It is read from the finished figure, so it holds what
    is drawn, not what a builder meant to draw. Call it right after the figure was saved as
    PNG: drawing settles some positions (axes titles), and a later draw with other artists
    hidden may move them.
    """
    from matplotlib.text import Text

    # where the PNG's crop lies, once for the figure (a tight box costs a layout of its artists)
    legends = [
        lg
        for lg in [*(ax.get_legend() for ax in fig.axes), *fig.legends]
        if lg is not None and lg.get_visible()
    ]
    saved = _saved_box(fig) if legends or any(ax.images for ax in fig.axes) else None
    axes = [_axes(ax, saved) for ax in fig.axes]
    shown = [t for t in fig.findobj(Text) if t.get_visible() and t.get_text().strip()]
    data = {"size": _numbers(fig.get_size_inches()), "axes": axes, "texts": [_text(t) for t in shown]}
    if legends:  # only where there are legends: other figures' data stay as they were
        data["legends"] = [_legend(lg, saved) for lg in legends]
    return {**data, **_library_marks(fig, shown)}


def _library_marks(fig: Any, shown: list[Any]) -> dict[str, Any]:
    """What of the figure's data matplotlib decided from the text, for the drift rules: the
    tick labels the axes chose (``ticks``), the texts it placed beside others (``placed``),
    both as indices into ``shown``, and the layout engine that placed the axes (``layout``).
    Each only where there is one: other figures' data stay as they were."""
    marks: dict[str, Any] = {}
    layout = _layout_from_text(fig)
    if layout:
        marks["layout"] = layout
    for key, texts in (("placed", _placed_from_text(fig)), ("ticks", _tick_labels(fig))):
        chosen = {id(t) for t in texts}
        indices = [i for i, t in enumerate(shown) if id(t) in chosen]
        if indices:
            marks[key] = indices
    return marks


def scene_texts(plotter: Any) -> list[str]:
    """Every string a 3-D scene draws, sorted: its text actors, its legends' entries and its
    scalar bars' titles (with their number of labels and label format), so that the data
    layer checks what the image alone would otherwise (VTK draws them, not matplotlib)."""
    found = []
    for renderer in plotter.renderers:
        props = renderer.GetViewProps()  # every prop, 2-D ones included (GetActors2D is deprecated)
        for i in range(props.GetNumberOfItems()):
            actor = props.GetItemAsObject(i)
            if actor.IsA("vtkScalarBarActor"):
                found.append(
                    f"scalar bar: {actor.GetTitle()!s} ({actor.GetNumberOfLabels()} labels, "
                    f"format {actor.GetLabelFormat()!s})"
                )
            elif actor.IsA("vtkLegendBoxActor"):
                found += [f"legend: {actor.GetEntryString(k)!s}" for k in range(actor.GetNumberOfEntries())]
            elif actor.IsA("vtkCornerAnnotation"):
                found += [f"corner: {actor.GetText(k)}" for k in range(8) if actor.GetText(k)]
            elif actor.IsA("vtkTextActor"):
                found.append(f"text: {actor.GetInput()!s}")
    return sorted(found)


def mesh_data(plotter: Any, max_points: int = 1500) -> dict[str, Any]:
    """The geometry a 3-D figure draws, independent of the VTK and pyvista versions.

    For every actor: its number of points and cells, its bounds, its colour and up to
    ``max_points`` of its points. Points are taken as float32 (what VTK stores, whichever
    precision a filter computed in) and sorted into a canonical order, since filters of
    other versions emit the same points in another order; no class names or storage types
    are recorded. Actors are ordered by their geometry. The camera is recorded too, and
    every string the scene draws (``scene_texts``).
    """
    import pyvista as pv

    from tcbviz.rendering._vtk import WINDOW_SIZE

    actors = []
    for actor in plotter.actors.values():
        mapper = actor.GetMapper()
        dataset = mapper.GetInput() if mapper is not None else None
        # text, legends and scalar bars are 2-D actors without a dataset: not geometry
        if not hasattr(dataset, "GetNumberOfPoints") or not dataset.GetNumberOfPoints():
            continue
        points = np.asarray(pv.wrap(dataset).points, dtype=np.float32).astype(np.float64)
        points = points[np.lexsort(points.T[::-1])]  # by x, then y, then z
        step = max(1, len(points) // max_points)
        actors.append(
            {
                "n_points": len(points),
                "n_cells": int(dataset.GetNumberOfCells()),
                "bounds": np.column_stack([points.min(axis=0), points.max(axis=0)]).ravel().tolist(),
                "points": points[::step].tolist(),
                "color": [float(c) for c in actor.GetProperty().GetColor()],
            }
        )
    actors.sort(key=lambda a: (a["n_points"], a["bounds"]))
    camera = plotter.camera
    return {
        "texts": scene_texts(plotter),
        "window": list(WINDOW_SIZE),
        "camera": {
            "position": [float(v) for v in camera.position],
            "focal_point": [float(v) for v in camera.focal_point],
            "up": [float(v) for v in camera.up],
            "view_angle": float(camera.view_angle),
        },
        "actors": actors,
    }
