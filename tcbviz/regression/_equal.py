"""Two figures compared with each other, no baseline: matplotlib's ``check_figures_equal``.

Both are drawn on the running stack, where the same figure is the same bytes, so the layers
are held strictly: the data within the data layer's float tolerance, the text-free layer and
the image within the pixel allowances of :class:`~tcbviz.regression.Tolerance`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any


@dataclass
class EqualityCheck:
    """The verdict: ``passed``, with a reason per layer that differs."""

    passed: bool
    reasons: list[str] = field(default_factory=list)


def check_figures_equal(
    test: Any, reference: Any, *, tolerance: Mapping[str, float] | None = None, style: Any = None
) -> EqualityCheck:
    """Whether ``test`` draws what ``reference`` draws, in all three layers.

    Parameters
    ----------
    test, reference : matplotlib Figure, pyvista Plotter or pyvista mesh
        Of the same kind.
    tolerance : mapping, optional
        Fields of :class:`tcbviz.regression.Tolerance`.

    Returns
    -------
    EqualityCheck
    """
    from tcbviz.regression._compare import DEFAULT_TOLERANCE
    from tcbviz.regression._datadiff import compare_data
    from tcbviz.regression._images import ImageComparisonError, compare_images
    from tcbviz.regression._user import kind_of, rendered

    if kind_of(test) != kind_of(reference):
        raise TypeError(
            "check_figures_equal compares figures of one kind: a matplotlib Figure with a Figure, "
            "a pyvista scene with a scene"
        )
    tol = replace(DEFAULT_TOLERANCE, **dict(tolerance or {}))
    a = rendered(test, "test", tolerance=tolerance, style=style)
    b = rendered(reference, "reference", tolerance=tolerance, style=style)
    reasons = []
    data = compare_data(b.data, a.data, tol.data_rtol, tol.data_atol)
    if not data.equal:
        reasons.append(f"data: {data.mismatches} of {data.compared} values differ; first: {data.details[0]}")
    for layer, x, y, allowed in (
        ("graphics (text hidden)", a.graphics_layer(), b.graphics_layer(), tol.graphics_pixels),
        ("image", a.files["png"], b.files["png"], tol.graphics_pixels),
    ):
        try:
            diff = compare_images(y, x, tol.channel)
        except ImageComparisonError as exc:
            reasons.append(f"{layer}: {exc}")
            continue
        if diff.differing > allowed:
            reasons.append(f"{layer}: {diff.differing} pixels differ, {allowed} allowed; RMS {diff.rms:.2f}")
    return EqualityCheck(not reasons, reasons)
