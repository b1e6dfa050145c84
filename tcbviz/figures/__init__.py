"""The figure registry: every figure tcbviz draws, as data.

Each :class:`FigureSpec` names a figure, captions it, says which part of the note it shows
and points to a builder with its parameters. Builders draw from :class:`~tcbviz.TCBSpline`
only. Adding a figure is adding one entry to a family's ``FIGURES`` list.
"""

from __future__ import annotations

import difflib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, Literal

from tcbviz.errors import TCBVizError
from tcbviz.regression._rendered import Rendered, Subject

__all__ = [
    "REGISTRY",
    "FigureSpec",
    "UnknownFigureError",
    "explorer_state",
    "get",
    "render",
    "select",
    "subject_of",
]


@dataclass(frozen=True)
class FigureSpec:
    """One figure: what it is, where in the note it belongs, and how to draw it.

    Attributes
    ----------
    name : str
        Stable identifier; the baseline files are ``figures/<name>.png`` and friends.
    caption : str
        What the figure shows, in our words.
    source : str
        The part of the note it illustrates (``"Figure 3"``, ``"§4, eqs 8–13"``) or
        ``"new"`` with the section it serves.
    kind : {"2d", "3d"}
        Drawn with matplotlib or with pyvista.
    builder : callable
        ``builder(**params)`` returns a matplotlib Figure (2-D) or a pyvista Plotter (3-D).
    params : mapping
        Keyword arguments of the builder: the figure's configuration.
    tolerance : mapping
        Image-comparison tolerances for the regression tests (fields of :class:`tcbviz.regression.Tolerance`).
    explore : mapping or None
        The explorer's starting state for this figure (its main curve: ``points``,
        ``times``, per-key ``tension``/``continuity``/``bias``, ``rule``, ``ends``,
        ``matchSpeed``), behind its "Open in the explorer" link; None for figures the
        2-D explorer cannot show.
    style : "tcbviz", None, or a matplotlib style
        What a 2-D figure is drawn and saved in: tcbviz's own style (its figures), none (a
        project's figure as its builder draws it), or any style ``matplotlib.style.context``
        takes.
    """

    name: str
    caption: str
    source: str
    kind: Literal["2d", "3d"]
    builder: Callable[..., Any]
    params: Mapping[str, Any] = field(default_factory=dict)
    tolerance: Mapping[str, float] = field(default_factory=dict)
    explore: Mapping[str, Any] | None = None
    style: Any = "tcbviz"


def explorer_state(
    points: Any,
    times: Any = None,
    *,
    rule: str = "eberly",
    ends: Any = "natural",
    match_speed: bool = False,
    **per_key: Any,
) -> dict[str, Any]:
    """The explorer's state (JSON-ready) for a curve given as TCBSpline takes it.

    ``times`` has one entry per key, and one more (the closing time) for a closed curve;
    given end tangents are kept as two lists.
    """
    rows = [[float(x) for x in p] for p in points]
    n = len(rows)
    closed = isinstance(ends, str) and ends == "closed"
    count = n + 1 if closed else n  # a closed curve keeps its closing time
    state: dict[str, Any] = {
        "points": rows,
        "times": [float(t) for t in (times if times is not None else range(count))][:count],
        "rule": rule,
        "ends": ends if isinstance(ends, str) else [[float(x) for x in v] for v in ends],
        "matchSpeed": bool(match_speed),
    }
    for name in ("tension", "continuity", "bias"):
        value = per_key.get(name, 0.0)
        state[name] = [float(v) for v in value] if hasattr(value, "__len__") else [float(value)] * n
    return state


class UnknownFigureError(TCBVizError):
    """A figure name that is not in the registry; the message suggests the closest names."""


#: The entry-point group through which a project adds its figures to the registry: each
#: entry point names a list of :class:`FigureSpec` (``mypkg.figures:FIGURES``), so that
#: ``tcbviz list`` and ``tcbviz figures --accept --out DIR`` work on them.
ENTRY_POINTS = "tcbviz.figures"


def _project_figures() -> list[tuple[str, FigureSpec]]:
    from importlib.metadata import entry_points

    found = []
    for point in sorted(entry_points(group=ENTRY_POINTS), key=lambda p: p.name):
        try:
            specs = point.load()
        except Exception as exc:  # a broken plugin must say which it is, not break tcbviz silently
            raise RuntimeError(
                f"the {ENTRY_POINTS} entry point {point.name!r} ({point.value}) failed: {exc}"
            ) from exc
        if not isinstance(specs, (list, tuple)) or not all(isinstance(s, FigureSpec) for s in specs):
            raise RuntimeError(
                f"the {ENTRY_POINTS} entry point {point.name!r} ({point.value}) must name a list of "
                f"tcbviz.figures.FigureSpec; got {type(specs).__name__}"
            )
        found += [(point.name, spec) for spec in specs]
    return found


def _collect() -> dict[str, FigureSpec]:
    from tcbviz.figures import _gallery as gallery
    from tcbviz.figures import _nonuniform as nonuniform
    from tcbviz.figures import _note as note
    from tcbviz.figures import _smoothness as smoothness
    from tcbviz.figures import _space as space
    from tcbviz.figures import _speed as speed

    registry: dict[str, FigureSpec] = {}
    for family in (note, nonuniform, speed, gallery, smoothness, space):
        for spec in family.FIGURES:
            if spec.name in registry:
                raise RuntimeError(f"two figures are named {spec.name!r}")
            registry[spec.name] = spec
    for plugin, spec in _project_figures():
        if spec.name in registry:
            raise RuntimeError(
                f"the {ENTRY_POINTS} entry point {plugin!r} names a figure {spec.name!r} that exists"
            )
        registry[spec.name] = spec
    return registry


#: Every figure by name, in the order of the note.
REGISTRY: Mapping[str, FigureSpec] = MappingProxyType(_collect())


def get(name: str) -> FigureSpec:
    """The figure called ``name``.

    Raises
    ------
    UnknownFigureError
        If there is none; the message lists the closest names.
    """
    try:
        return REGISTRY[name]
    except KeyError:
        close = difflib.get_close_matches(name, list(REGISTRY), n=3, cutoff=0.4)
        if not close:
            close = [n for n in REGISTRY if name.lower() in n][:3]
        hint = f"; did you mean {', '.join(map(repr, close))}?" if close else ""
        raise UnknownFigureError(
            f"no figure named {name!r}{hint} (`tcbviz list` shows all {len(REGISTRY)})"
        ) from None


def select(names: list[str] | None) -> list[FigureSpec]:
    """The figures called ``names`` in registry order, or all of them for ``None``/``[]``."""
    if not names:
        return list(REGISTRY.values())
    wanted = {get(name).name for name in names}
    return [spec for spec in REGISTRY.values() if spec.name in wanted]


def _style_of(spec: FigureSpec) -> Any:
    """The style context a 2-D figure is drawn in (see :attr:`FigureSpec.style`)."""
    from contextlib import nullcontext

    from tcbviz.rendering import _mpl as r2d

    if spec.style == "tcbviz":
        return r2d.style()
    if spec.style is None:
        return nullcontext()
    import matplotlib.style

    return matplotlib.style.context(spec.style)


def subject_of(spec: FigureSpec) -> Subject:
    """What the regression engine knows of ``spec``: its name, kind, tolerance and source, and
    that ``tcbviz figures --accept`` re-records it."""
    return Subject(spec.name, spec.kind, spec.tolerance, spec.source, "tcbviz._advice:approve_command")


def render(spec: FigureSpec, formats: tuple[str, ...] = ("png",), *, graphics: bool = True) -> Rendered:
    """Draw a figure and encode it in ``formats``, with its data and graphics layer.

    The PNG is always made (it is the baseline); SVG and PDF on request. A 3-D figure's SVG
    and PDF embed its PNG, and its graphics layer is the scene without its 2-D actors
    (labels, legends, scalar bars).
    ``graphics=False`` defers the text-free PNG of a 2-D figure (one more rasterisation),
    which a regression check needs only when the PNG differs from its baseline: the figure
    is kept, and :meth:`tcbviz.regression.Rendered.graphics_layer` rasterises it on demand without drawing it
    again.
    """
    from tcbviz.rendering import _data as drawn
    from tcbviz.rendering import _mpl as r2d

    wanted = ("png", *(f for f in formats if f != "png"))
    subject = subject_of(spec)
    if spec.kind == "2d":
        with _style_of(spec):
            fig = spec.builder(**spec.params)
            files = {"png": r2d.save(fig, "png")}
            data = drawn.figure_data(fig)  # read as the PNG was drawn, before any other draw
            files.update({fmt: r2d.save(fig, fmt) for fmt in wanted[1:]})
            if graphics:
                return Rendered(subject, files, r2d.graphics_png(fig), data)

        def draw_graphics() -> bytes:
            with _style_of(spec):
                return r2d.graphics_png(fig)

        return Rendered(subject, files, None, data, draw_graphics)
    from tcbviz.rendering import _vtk as render3d

    plotter = spec.builder(**spec.params)
    try:
        png = render3d.screenshot_png(plotter)
        data = drawn.mesh_data(plotter)
        layer = render3d.graphics_png(plotter)  # text, legends and scalar bars hidden
    finally:
        plotter.close()
    files = {"png": png}
    if len(wanted) > 1:
        files.update(r2d.embed_png(png, [f for f in wanted if f != "png"]))
    return Rendered(subject, files, layer, data)
