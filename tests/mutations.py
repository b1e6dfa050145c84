"""Mutations and rendering drift for testing figure regression checks themselves.

Each function is a context manager that changes a real code path of tcbviz for as long as it
is active, so that a test can prove a regression check fails on a real change (a mutation)
and passes on re-render noise (drift). Nothing here edits an image by hand.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from typing import Any
from unittest import mock


@contextlib.contextmanager
def perturbed_parameter(name: str = "tension", index: int = 3, delta: float = 0.01) -> Iterator[None]:
    """Add ``delta`` to one key's tension, continuity or bias in every spline built; where that
    would leave [-1, 1] (a key already at 1), subtract it instead: a change all the same."""
    from tcbviz.core import _validate

    original = _validate.as_parameter

    def perturbed(value: Any, which: str, length: int) -> Any:
        array = original(value, which, length)
        if which == name and index < length:
            array = array.copy()
            moved = array[index] + delta
            array[index] = moved if -1.0 <= moved <= 1.0 else array[index] - delta
        return array

    with mock.patch.object(_validate, "as_parameter", perturbed):
        yield


@contextlib.contextmanager
def swapped_tangents() -> Iterator[None]:
    """Every tangent rule returns its incoming and outgoing tangents the wrong way round."""
    from tcbviz.core._tangents import RULES

    def swap(rule: Any) -> Any:
        def swapped(*args: Any) -> Any:
            incoming, outgoing = rule(*args)
            return outgoing, incoming

        return swapped

    with mock.patch.dict(RULES, {name: swap(rule) for name, rule in RULES.items()}):
        yield


@contextlib.contextmanager
def weight_sign_error() -> Iterator[None]:
    """A sign error in one weight of eq (7): ``b = (1-τ)(1+γ)(1-β)`` instead of ``(1-γ)``."""
    from tcbviz.core import _spline as spline
    from tcbviz.core._tangents import TCBWeights, tcb_weights

    def wrong(tension: Any, continuity: Any, bias: Any) -> TCBWeights:
        right = tcb_weights(tension, continuity, bias)
        b = ((1.0 - tension) * (1.0 + continuity) * (1.0 - bias))[:, None]
        return right._replace(b=b)

    with mock.patch.object(spline, "tcb_weights", wrong):
        yield


@contextlib.contextmanager
def shifted_drawing(pixels: int = 1) -> Iterator[None]:
    """Every matplotlib axes is placed ``pixels`` to the right (at the saving resolution)."""
    from matplotlib.figure import Figure

    original = Figure.add_axes

    def shifted(self: Any, rect: Any = None, *args: Any, **kwargs: Any) -> Any:
        if rect is not None and not hasattr(rect, "get_position"):
            width_px = self.get_figwidth() * 150  # savefig.dpi of the tcbviz style
            rect = (rect[0] + pixels / width_px, *rect[1:])
        return original(self, rect, *args, **kwargs)

    with mock.patch.object(Figure, "add_axes", shifted):
        yield


@contextlib.contextmanager
def _styled(**rc: Any) -> Iterator[None]:
    """Draw inside the tcbviz style with some rcParams changed."""
    from tcbviz.rendering import _mpl as render

    original = render.style

    @contextlib.contextmanager
    def changed() -> Iterator[None]:
        import matplotlib as mpl

        with original():
            mpl.rcParams.update(rc)
            yield

    with mock.patch.object(render, "style", changed):
        yield


def math_font_changed() -> contextlib.AbstractContextManager[None]:
    """Typeset maths in Computer Modern instead of DejaVu Sans: same strings, other glyphs.

    A real change that only the full-image layer can see: the data layer holds the strings
    (unchanged) and the graphics layer hides all text.
    """
    return _styled(**{"mathtext.fontset": "cm"})


def font_drift() -> contextlib.AbstractContextManager[None]:
    """Re-rasterise every text with other hinting: a stand-in for a FreeType upgrade."""
    return _styled(**{"text.hinting": "no_hinting"})


#: Real changes a figure regression check must catch, by name.
MUTATIONS = {
    "tension +0.01 at key 3": perturbed_parameter,
    "incoming and outgoing swapped": swapped_tangents,
    "sign error in weight b": weight_sign_error,
    "drawing shifted by 1 px": shifted_drawing,
    "math typeset in another font": math_font_changed,
}
