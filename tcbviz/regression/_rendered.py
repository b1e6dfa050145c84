"""What the engine compares: a figure's identity (:class:`Subject`) and its rendering.

The engine knows nothing of how a figure was drawn or of what it shows. A client (tcbviz's
own figures, a project's pytest suite) hands it a :class:`Rendered`: the PNG, the data layer
and the text-free layer (or a way to rasterise it when first asked), under a
:class:`Subject` that says what the baseline is called, how it was drawn (2-D or 3-D, which
decides the stack that matters), its tolerance and how to re-record it.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, Literal

__all__ = ["Rendered", "Subject"]


@dataclass(frozen=True)
class Subject:
    """A figure as the engine sees it.

    Attributes
    ----------
    name : str
        The baseline's name: ``NAME.png``, ``graphics/NAME.png``, ``data/NAME.json``.
    kind : {"2d", "3d"}
        Drawn by matplotlib or by VTK: which software stack its pixels depend on.
    tolerance : mapping
        Fields of :class:`tcbviz.regression.Tolerance` to change for this figure.
    source : str
        What the manifest records the figure as (a part of a document, "user figure").
    approve_with : str or None
        ``"module:function"``, a function ``(names, baselines) -> str`` that gives the
        command re-recording figures ``names`` into the folder ``baselines``; None when the
        figure is drawn by a test, which re-records it (``pytest --tcbviz-accept``).
    """

    name: str
    kind: Literal["2d", "3d"]
    tolerance: Mapping[str, float] = field(default_factory=dict)
    source: str = "user figure"
    approve_with: str | None = None


@dataclass
class Rendered:
    """A rendered figure: its files by format, its text-free PNG layer and its data.

    ``graphics`` may be None with ``draw_graphics`` given: the layer is then rasterised by
    :meth:`graphics_layer` the first time a check needs it (only when the PNG differs from
    its baseline). ``draw_graphics_at``, where given, rasterises the text-free layer with the
    axes at other positions (one ``[left, bottom, width, height]`` per axes, in figure
    coordinates): a baseline's, when a layout engine placed the axes from the text's extents
    and another stack measures the text otherwise.
    """

    subject: Subject
    files: dict[str, bytes]
    graphics: bytes | None
    data: dict[str, Any]
    draw_graphics: Callable[[], bytes] | None = field(default=None, repr=False, compare=False)
    draw_graphics_at: Callable[[list[list[float]]], bytes] | None = field(
        default=None, repr=False, compare=False
    )

    def __post_init__(self) -> None:
        if self.graphics is None and self.draw_graphics is None:
            raise ValueError(
                f"figure {self.subject.name!r}: a Rendered needs its graphics layer or a "
                "draw_graphics function that rasterises it"
            )

    def graphics_layer(self) -> bytes:
        """The text-free PNG layer, rasterised from the same figure the first time it is asked for."""
        if self.graphics is None:
            assert self.draw_graphics is not None  # __post_init__ holds it
            self.graphics = self.draw_graphics()
            self.draw_graphics = None  # the figure can go
        return self.graphics
