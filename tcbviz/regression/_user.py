"""Anyone's figure as a :class:`~tcbviz.regression.Rendered`: the three layers of a matplotlib
Figure, a pyvista Plotter or a pyvista mesh, drawn as the user drew it.

No style is forced on the figure: it is saved as it is, with only the metadata that would
make two saves differ (timestamps, the software string) left out. A ``style`` (a matplotlib
style name, file or dict) may be given per check; it applies to the saving, as
``matplotlib.style.context`` does.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from contextlib import nullcontext
from typing import Any

from tcbviz.errors import TCBVizError
from tcbviz.regression._rendered import Rendered, Subject

_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9._-]*")
#: The longest figure name: NAME.png and the temporary files beside it must fit 255 bytes.
MAX_NAME = 200


class FigureNameError(TCBVizError):
    """A figure name that cannot name baseline files (the message says why)."""


def check_name(name: object) -> str:
    """A figure name: letters, digits, ``.``, ``_`` and ``-``, not starting with ``.``; it
    names the files ``NAME.png``, ``graphics/NAME.png`` and ``data/NAME.json``."""
    if not isinstance(name, str):
        raise TypeError(f"name must be a string; got {type(name).__name__} {name!r}")
    if "/" in name or "\\" in name:
        raise FigureNameError(
            f"name must not hold a path separator; got {name!r} (it names files in one folder)"
        )
    if len(name) > MAX_NAME:
        raise FigureNameError(
            f"name must be at most {MAX_NAME} characters (it names files, and file systems allow "
            f"255 bytes); got {len(name)}: {name[:40]!r}..."
        )
    if not _NAME.fullmatch(name):
        raise FigureNameError(
            f"name must be letters, digits, '.', '_' and '-', starting with a letter or digit; got {name!r}"
        )
    return name


def kind_of(figure: object) -> str:
    """``"2d"`` for a matplotlib Figure, ``"3d"`` for a pyvista Plotter or mesh.

    Raises
    ------
    TypeError
        For anything else, naming what was given.
    """
    module = type(figure).__module__.split(".")[0]
    if module == "matplotlib":
        from matplotlib.figure import Figure

        if isinstance(figure, Figure):
            return "2d"
    if module == "pyvista" or module == "vtkmodules":
        import pyvista as pv

        if isinstance(figure, (pv.Plotter, pv.DataSet)):
            return "3d"
    raise TypeError(
        "a figure check takes a matplotlib Figure, a pyvista Plotter or a pyvista mesh; got "
        f"{type(figure).__module__}.{type(figure).__qualname__}"
        + (
            " (matplotlib Axes: pass ax.figure)"
            if hasattr(figure, "get_figure") and module == "matplotlib"
            else ""
        )
    )


def close(figure: Any) -> None:
    """Free what a user's figure holds once it is rendered: a pyvista Plotter's render window,
    or pyplot's hold on a figure it made (pyplot keeps every figure until it is closed, and
    warns past 20). A matplotlib Figure made without pyplot holds nothing to close."""
    import sys

    method = getattr(figure, "close", None)
    if callable(method) and type(figure).__module__.startswith("pyvista"):
        method()
        return
    pyplot = sys.modules.get("matplotlib.pyplot")  # a figure pyplot made: pyplot is imported
    manager = getattr(getattr(figure, "canvas", None), "manager", None)
    if pyplot is not None and manager is not None and type(figure).__module__.startswith("matplotlib"):
        pyplot.close(figure)


def subject(
    name: str, kind: str, tolerance: Mapping[str, float] | None = None, source: str = "user figure"
) -> Subject:
    """The :class:`~tcbviz.regression.Subject` of a user's figure, every field checked.

    Raises
    ------
    FigureNameError
        For a name that cannot name a baseline file.
    TypeError, ValueError
        For a tolerance that is not a mapping of :class:`~tcbviz.regression.Tolerance`
        fields with valid values.
    """
    from tcbviz.regression._compare import Tolerance

    if tolerance is not None and not isinstance(tolerance, Mapping):
        raise TypeError(
            f"tolerance must be a mapping of Tolerance fields; got {type(tolerance).__name__} {tolerance!r}"
        )
    tolerance = dict(tolerance or {})
    known = set(Tolerance.__dataclass_fields__)
    unknown = sorted(set(tolerance) - known, key=str)
    if unknown:
        raise ValueError(f"tolerance has no field {unknown[0]!r}; the fields are {', '.join(sorted(known))}")
    Tolerance(**tolerance)  # every value checked here, at the door
    return Subject(check_name(name), kind, tolerance, source)  # type: ignore[arg-type]


def _style(style: Any) -> Any:
    if style is None:
        return nullcontext()
    import matplotlib.style

    return matplotlib.style.context(style)


def rendered(
    figure: Any,
    name: str,
    *,
    tolerance: Mapping[str, float] | None = None,
    style: Any = None,
    source: str = "user figure",
    savefig: Mapping[str, Any] | None = None,
) -> Rendered:
    """The PNG, the data layer and (deferred) the text-free layer of a user's figure.

    Parameters
    ----------
    figure : matplotlib.figure.Figure, pyvista.Plotter or pyvista.DataSet
        A mesh is shown in tcbviz's off-screen plotter (fixed size, background, lighting).
    name : str
        The baseline's name (see :func:`tcbviz.regression.check_name`).
    tolerance : mapping, optional
        Fields of :class:`tcbviz.regression.Tolerance` to change for this figure.
    style : str, dict or path, optional
        A matplotlib style for the saving; none by default (the figure as drawn).
    savefig : mapping, optional
        More keywords for ``Figure.savefig`` (a matplotlib figure only), as pytest-mpl's
        ``savefig_kwargs``.

    Returns
    -------
    tcbviz.regression.Rendered
    """
    kind = kind_of(figure)
    identity = subject(name, kind, tolerance, source)
    if kind == "2d":
        from tcbviz.rendering import _mpl as r2d
        from tcbviz.rendering._data import figure_data

        with _style(style):
            png = r2d.save(figure, "png", savefig)
            data = figure_data(figure)

        def draw_graphics() -> bytes:
            with _style(style):
                return r2d.graphics_png(figure, savefig)

        def draw_graphics_at(positions: list[list[float]]) -> bytes:
            with _style(style):
                return r2d.graphics_png(figure, savefig, positions)

        return Rendered(identity, {"png": png}, None, data, draw_graphics, draw_graphics_at)
    import pyvista as pv

    from tcbviz.rendering import _vtk as render3d
    from tcbviz.rendering._data import mesh_data

    plotter = figure
    if isinstance(figure, pv.DataSet):
        plotter = render3d.new_plotter()
        plotter.add_mesh(figure)
    else:
        render3d.ensure_headless()
    png = render3d.screenshot_png(plotter)
    data = mesh_data(plotter)
    layer = render3d.graphics_png(plotter)
    if plotter is not figure:
        plotter.close()
    return Rendered(identity, {"png": png}, layer, data)
