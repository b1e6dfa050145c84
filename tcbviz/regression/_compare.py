"""Pure comparison of figures: images, the data behind them, and the verdict for one figure.

A figure passes its regression check when three layers agree with the baseline:

1. **data**: the numbers and strings it draws (:func:`compare_data`), to a tight float
   tolerance. It catches changes far too small to see (a tension change of 0.01) and
   changes of content that font rendering cannot fake (a label's text).
2. **graphics**: the figure with all text hidden, compared strictly. Font drift cannot
   touch it; a moved, recoloured or thickened curve or a shifted axes box fails here.
3. **image**: the whole figure, with an anti-aliasing-aware measure
   (``ImageDiff.unexplained``) that forgives pixels a neighbour explains. It absorbs
   text re-rasterisation (hinting, anti-aliasing) and catches gross damage.

When the PNG bytes equal the baseline's, layers 2 and 3 are equal by construction and the
graphics layer is not rendered at all; that fast path is what a clean run takes.
"""

from __future__ import annotations

from collections.abc import MutableMapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from tcbviz.regression._datadiff import ATOL, RTOL, DataDiff
from tcbviz.regression._drift import (
    judge_data,
    laid_out_as_the_baseline,
    library_choices_in_data,
    only_inside,
)
from tcbviz.regression._images import (
    DEFAULT_CHANNEL,
    ImageComparisonError,
    ImageDiff,
    compare_images,
    load_image,
)


class FigureMismatch(AssertionError):
    """A figure that differs from its baseline (an AssertionError, so pytest reports a failure)."""


@dataclass(frozen=True)
class Tolerance:
    """How far a figure may drift from its baseline and still pass.

    Attributes
    ----------
    data_rtol, data_atol : float
        Per-number tolerance of the data layer: ``|a - b| <= atol + rtol * |b|``. Data
        coordinates are in the figure's own units (a 300-unit canvas, seconds).
    graphics_pixels : int
        Pixels of the text-free layer allowed to differ by more than ``channel`` levels.
    image_unexplained : float
        Fraction of the full image's pixels allowed to be unexplained (see
        ``ImageDiff.unexplained``).
    channel : int
        Channel difference (0–255) below which a pixel counts as equal.
    """

    data_rtol: float = RTOL
    data_atol: float = ATOL
    graphics_pixels: int = 0
    image_unexplained: float = 0.002
    channel: int = DEFAULT_CHANNEL

    def __post_init__(self) -> None:
        """Refuse what would turn a layer off or crash later: every field is checked here.

        Raises
        ------
        TypeError
            For a value that is not a real number (a string, a bool, None), or not a whole
            number where one is needed.
        ValueError
            For NaN, an infinity, a negative value, ``image_unexplained`` above 1 or
            ``channel`` above 255.
        """
        for name, whole, upper in _TOLERANCE_FIELDS:
            value = getattr(self, name)
            number = isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(
                value, (bool, np.bool_)
            )
            if not number or (whole and not float(value).is_integer()):
                wanted = "a whole number" if whole else "a number"
                raise TypeError(f"tolerance {name} must be {wanted}; got {type(value).__name__} {value!r}")
            if not (np.isfinite(value) and 0 <= value <= upper):
                bound = f"from 0 to {upper:g}" if np.isfinite(upper) else "finite and at least 0"
                raise ValueError(f"tolerance {name} must be {bound}; got {value!r}")


#: Each field of :class:`Tolerance`: its name, whether it counts, and its upper bound.
_TOLERANCE_FIELDS = (
    ("data_rtol", False, np.inf),
    ("data_atol", False, np.inf),
    ("graphics_pixels", True, np.inf),
    ("image_unexplained", False, 1.0),
    ("channel", True, 255),
)


DEFAULT_TOLERANCE = Tolerance()


@dataclass(frozen=True)
class FigureCheck:
    """The verdict on one figure against its baseline.

    Attributes
    ----------
    name : str
    passed : bool
        No hard failure: data and text-free graphics agree, and the full image does too, or
        differs only where the rasterising stack differs from the baseline's (see ``drift``).
    reasons : list of str
        Why it failed (empty when it passed).
    missing : list of Path
        Baseline files that do not exist.
    data, image, graphics : DataDiff, ImageDiff or None
        The comparisons that ran; ``image`` and ``graphics`` are None when the PNG bytes
        equal the baseline's (the images are then identical).
    results : dict
        What this run rendered, by layer (``"png"``, ``"graphics"``, ``"data"``), for the
        review page and for accepting.
    drift : list of str
        Full-image differences beyond tolerance that were reported rather than failed,
        because the figure's rasteriser (matplotlib, FreeType, VTK, pyvista, OpenGL) differs
        from the one that rendered the baseline. Empty in strict mode.
    stack : dict
        ``{entry: (baseline's, this run's)}`` for every stack entry that differs.
    """

    name: str
    passed: bool
    reasons: list[str]
    missing: list[Path]
    data: DataDiff | None
    image: ImageDiff | None
    graphics: ImageDiff | None
    results: dict[str, Any]
    drift: list[str] = field(default_factory=list)
    stack: dict[str, tuple[Any, Any]] = field(default_factory=dict)


def _recorded_digest(entry: Any, layer: str) -> str | None:
    """The SHA-256 a figure's manifest ``entry`` records for one layer, if any."""
    recorded = entry.get("sha256", {}) if isinstance(entry, dict) else {}
    value = recorded.get(layer) if isinstance(recorded, dict) else None
    return value if isinstance(value, str) else None


def _graphics_baseline_intact(entry: Any, stored: bytes, png: bytes) -> bool:
    """On the fast path (identical PNG), whether the graphics baseline can still be trusted.

    It must be the file the manifest recorded, or, without a record, a readable image of the
    figure's size: a junk or truncated graphics baseline must not pass unseen.
    """
    recorded = _recorded_digest(entry, "graphics")
    if recorded is not None:
        return _digest(stored) == recorded
    try:
        return load_image(stored).shape == load_image(png).shape
    except ImageComparisonError:
        return False


def check_figure(
    root: Path | str,
    rendered: Any,
    tolerance: Tolerance | None = None,
    *,
    strict: bool = False,
    cache: MutableMapping[str, Any] | None = None,
) -> FigureCheck:
    """Compare a rendered figure with its baseline under ``root``.

    Reads the baseline (:meth:`tcbviz.regression.Baselines.load`) and passes it to
    :func:`~tcbviz.regression.judge`, which decides.

    Parameters
    ----------
    root : path
        The baseline folder (``figures/``).
    rendered : tcbviz.regression.Rendered
    tolerance, strict, cache
        As for :func:`~tcbviz.regression.judge`.

    Returns
    -------
    FigureCheck
    """
    from tcbviz.regression._baseline import BaselineError, Baselines

    try:
        stored = Baselines(root).load(rendered.subject.name)
    except BaselineError as exc:
        results = {"png": rendered.files["png"], "graphics": rendered.graphics, "data": rendered.data}
        return FigureCheck(rendered.subject.name, False, [str(exc)], [], None, None, None, results)
    return judge(stored, rendered, tolerance, strict=strict, cache=cache)


@dataclass(frozen=True)
class _Context:
    """What a verdict depends on besides the images: the stacks and how strict to be."""

    tol: Tolerance
    stack: dict[str, tuple[Any, Any]]
    raster_drift: bool
    same_stack: bool


def _context(stored: Any, rendered: Any, tolerance: Tolerance | None, strict: bool, current: Any) -> _Context:
    from dataclasses import replace

    from tcbviz import _stacks as stacks

    subject = rendered.subject
    tol = tolerance or replace(DEFAULT_TOLERANCE, **dict(subject.tolerance))
    recorded = stored.stack or {}
    running = current if current is not None else stacks.for_kind(subject.kind)
    stack = stacks.differences(recorded, running) if recorded else {}
    # On the stack that wrote the baselines the same figure is the same bytes, so there any
    # image difference is a real change (a hand edit, a change of the code): no tolerance.
    return _Context(
        tol,
        stack,
        any(key in stack for key in stacks.RASTERISERS[subject.kind]) and not strict,
        bool(recorded) and not any(key in stack for key in stacks.FILE_WRITERS[subject.kind]),
    )


def judge(
    stored: Any,
    rendered: Any,
    tolerance: Tolerance | None = None,
    *,
    strict: bool = False,
    cache: MutableMapping[str, Any] | None = None,
    current_stack: dict[str, Any] | None = None,
) -> FigureCheck:
    """The verdict on a rendered figure against its stored baseline: data in, verdict out.

    Nothing here reads the baseline folder; ``stored`` holds what it had.

    Parameters
    ----------
    stored : tcbviz.regression._baseline.StoredBaseline
        The figure's baseline files and manifest entry, as
        :meth:`~tcbviz.regression.Baselines.load` reads them.
    rendered : tcbviz.regression.Rendered
    tolerance : Tolerance, optional
        Default: the figure's own (its registry entry's ``tolerance``) over
        ``DEFAULT_TOLERANCE``.
    strict : bool
        Fail on the full-image layer even where the rasterising stack differs from the
        baseline's (by default such differences are reported in ``drift``).
    cache : mutable mapping, optional
        Where to remember passing verdicts of the text-free layer. On a stack other than
        the baselines' every PNG differs, and the text-free layer costs one more
        rasterisation; its verdict is a function of the PNG just rendered, the graphics
        baseline, the tcbviz code and the stack, which together are the key. The pytest
        plugin passes pytest's cache.
    current_stack : dict, optional
        The running software stack (default: ``tcbviz._stacks.for_kind``).

    Returns
    -------
    FigureCheck
        ``passed`` is False when a baseline file is missing or unreadable: a comparison
        that did not run is not a pass.
    """
    ctx = _context(stored, rendered, tolerance, strict, current_stack)
    results = {"png": rendered.files["png"], "graphics": rendered.graphics, "data": rendered.data}

    def verdict(reasons: list[str], missing: tuple[Path, ...] = (), **layers: Any) -> FigureCheck:
        return FigureCheck(
            stored.name, not reasons, reasons, list(missing), layers.get("data"), layers.get("image"),
            layers.get("graphics"), results, layers.get("drift", []), ctx.stack,
        )  # fmt: skip

    if stored.missing:
        return verdict([f"no baseline {p}" for p in stored.missing], stored.missing)
    data, reasons = judge_data(stored, rendered, ctx.tol)
    unrecorded = _unrecorded(stored)
    drift_data = library_choices_in_data(stored, rendered, ctx) if reasons and data is not None else []
    if drift_data:
        reasons = []
    reasons = unrecorded + reasons
    if stored.hash_only:
        found, drift = _judge_hashes(stored, rendered, results, ctx)
        return verdict(reasons + found, data=data, drift=drift_data + drift)
    if stored.png == rendered.files["png"]:  # the fast path of every clean run
        if _graphics_baseline_intact(stored.entry, stored.graphics, stored.png):
            return verdict(reasons, data=data, drift=drift_data)
        results["graphics"] = rendered.graphics_layer()
        graphics, findings = _compare_graphics(
            stored.paths.graphics, stored.graphics, results["graphics"], ctx.tol
        )
        return verdict(reasons + findings, data=data, graphics=graphics, drift=drift_data)
    reasons += _tampered(stored)
    try:
        image = _remembered(
            cache,
            ["image", _digest(stored.png), _digest(rendered.files["png"]), str(ctx.tol.channel)],
            lambda: compare_images(stored.png, rendered.files["png"], ctx.tol.channel),
        )
    except ImageComparisonError as exc:
        return verdict([*reasons, f"image: {exc}"], data=data)
    graphics, drift = None, list(drift_data)
    if not image.identical:
        # rasterised from the figure already drawn (Rendered.graphics_layer): no second build
        graphics, findings = _cached_graphics(cache, stored, rendered, results, ctx.tol)
        positions = laid_out_as_the_baseline(stored, rendered, ctx) if findings and not reasons else None
        if positions is not None:  # a layout engine placed the axes from the text: redraw at the baseline's
            results["graphics"] = rendered.draw_graphics_at(positions)
            graphics, findings = _compare_graphics(
                stored.paths.graphics, stored.graphics, results["graphics"], ctx.tol
            )
            if not findings:
                drift.append(
                    f"graphics (text hidden): the {stored.data['layout']} layout placed the axes from the "
                    "text's extents; drawn where the baseline's text placed them, it agrees (reported, not "
                    "failed)"
                )
        findings += _laid_out_before(stored, rendered) if findings else []
        inside = only_inside(stored, rendered, results, ctx) if findings and not reasons else None
        if inside:
            drift += [f"{f} (reported, not failed: only inside {inside})" for f in findings]
            findings = []
        found, image_drift = _judge_image(image, ctx)
        reasons += findings + found
        drift += image_drift
    return verdict(reasons, data=data, image=image, graphics=graphics, drift=drift)


def _laid_out_before(stored: Any, rendered: Any) -> list[str]:
    """Why a text-free layer may differ on the baselines' own stack: it was recorded before
    tcbviz kept a layout engine from laying the figure out again without its text."""
    if rendered.data.get("layout") and "layout" not in stored.data:
        return [
            f"graphics (text hidden): the baseline was recorded before tcbviz kept the "
            f"{rendered.data['layout']} layout of the PNG for the text-free layer (it used to lay the "
            "figure out again without its text): accept it again (--tcbviz-accept) to record it"
        ]
    return []


def _judge_hashes(
    stored: Any, rendered: Any, results: dict[str, Any], ctx: _Context
) -> tuple[list[str], list[str]]:
    """Hash-only baselines: the two images as their recorded SHA-256 (reasons, drift).

    Equal bytes pass. On the baselines' own stack the same figure is the same bytes, so a
    different hash is a real change; on a stack whose rasteriser differs every hash
    differs, and with no pixels kept there is nothing to measure: it is reported, not
    failed, and the data layer alone guards the figure there.
    """
    if _digest(rendered.files["png"]) == _recorded_digest(stored.entry, "png"):
        return [], []
    results["graphics"] = rendered.graphics_layer()
    same_graphics = _digest(results["graphics"]) == _recorded_digest(stored.entry, "graphics")
    layer = "image" if same_graphics else "graphics (text hidden)"
    if ctx.raster_drift:
        return [], [
            f"{layer}: its SHA-256 differs from the baseline's (reported, not failed: the stack "
            "differs, and hash-only baselines keep no pixels to compare)"
        ]
    return [
        f"{layer}: its SHA-256 differs from the baseline's, on the baselines' own stack (hash-only "
        "baselines keep no PNG to show where: the review page has this run's image)"
    ], []


def _unrecorded(stored: Any) -> list[str]:
    """A baseline the manifest has no record of cannot be verified (an edited PNG would pass
    on the lenient path): that fails, naming why and the fix."""
    layers = ("png", "graphics", "data")
    if all(_recorded_digest(stored.entry, layer) is not None for layer in layers):
        return []
    from tcbviz.regression._baseline import MANIFEST

    manifest = stored.paths.png.parent / MANIFEST
    why = getattr(stored, "manifest_error", None) or (
        f"{manifest} has no record of it"
        if stored.entry is None
        else f"its record in {manifest} lacks the SHA-256 of a layer"
    )
    return [
        f"baseline: {why}, so its files cannot be verified (an edited file would pass unseen); "
        "--accept re-records it"
    ]


def _tampered(stored: Any) -> list[str]:
    """A PNG baseline that is not what the manifest recorded (edited after it was written)."""
    recorded_png = _recorded_digest(stored.entry, "png")
    if recorded_png is None or recorded_png == _digest(stored.png):
        return []
    return [
        f"image: baseline {stored.paths.png} is not the PNG the manifest records (SHA-256 "
        f"{_digest(stored.png)[:12]}… against {recorded_png[:12]}…): it was changed after "
        "it was written; --accept re-renders it"
    ]


def _judge_image(image: ImageDiff, ctx: _Context) -> tuple[list[str], list[str]]:
    """The full-image layer of a PNG that differs: (reasons it fails, drift reported)."""
    from tcbviz import _stacks as stacks

    allowed = int(ctx.tol.image_unexplained * image.pixels)
    if ctx.same_stack:
        changed = image.changed or image.differing  # a remembered diff may predate the count
        counted = "1 pixel differs" if changed == 1 else f"{changed} pixels differ"
        return [
            f"image: {counted} (largest channel difference "
            f"{image.max_difference}, RMS {image.rms:.2f}) from a baseline rendered on this "
            "same stack, where the same figure is the same bytes"
        ], []
    if image.unexplained <= allowed:
        return [], []
    finding = f"image: {image.unexplained} pixels differ beyond anti-aliasing, {allowed} allowed"
    finding += f"; RMS {image.rms:.2f}"
    if ctx.raster_drift:
        return [], [f"{finding} (reported, not failed: {stacks.describe(ctx.stack)})"]
    return [finding], []


def _remembered(
    cache: MutableMapping[str, Any] | None, parts: list[str], compute: Any, keep: Any = lambda diff: True
) -> ImageDiff | None:
    """``compute()``, or the :class:`ImageDiff` it gave before for the same ``parts``.

    ``keep(diff)`` says whether a result may be remembered.
    """
    if cache is None:
        return compute()
    import hashlib

    key = "tcbviz/imagediff/" + hashlib.sha256("\n".join(parts).encode()).hexdigest()
    known = cache.get(key)
    if isinstance(known, dict):
        return ImageDiff(**{**known, "size": tuple(known["size"])})
    diff = compute()
    if diff is not None and keep(diff):
        cache[key] = {**diff.__dict__, "size": list(diff.size)}
    return diff


def _digest(blob: bytes) -> str:
    import hashlib

    return hashlib.sha256(blob).hexdigest()


def _cached_graphics(
    cache: MutableMapping[str, Any] | None,
    stored: Any,
    rendered: Any,
    results: dict[str, Any],
    tol: Tolerance,
) -> tuple[ImageDiff | None, list[str]]:
    """:func:`_compare_graphics`, or its remembered passing verdict for the same inputs.

    The text-free layer is not an input here (rendering it is what the cache saves): the key
    is the full PNG just rendered with the tcbviz code and the stack that rendered it, which
    together determine that layer, and the graphics baseline. Only a pass is remembered; the
    layer is rasterised (into ``results``, for the review page) when it is compared.
    """
    import json

    from tcbviz import _stacks as stacks

    parts = [
        "graphics",
        _digest(rendered.files["png"]),
        _digest(stored.graphics),
        stacks.code_digest(),
        json.dumps(stacks.for_kind(rendered.subject.kind), sort_keys=True),
        repr(tol),
    ]
    findings: list[str] = []

    def compare() -> ImageDiff | None:
        results["graphics"] = rendered.graphics_layer()
        diff, found = _compare_graphics(stored.paths.graphics, stored.graphics, results["graphics"], tol)
        findings.extend(found)
        return diff

    diff = _remembered(cache, parts, compare, keep=lambda diff: not _graphics_findings(diff, tol))
    return diff, findings


def _graphics_findings(diff: ImageDiff, tol: Tolerance) -> list[str]:
    """Why a text-free layer's comparison fails (nothing when it passes)."""
    if diff.differing > tol.graphics_pixels:
        return [
            f"graphics (text hidden): {diff.differing} pixels differ, "
            f"{tol.graphics_pixels} allowed; RMS {diff.rms:.2f}"
        ]
    return []


def _compare_graphics(
    path: Path, stored: bytes, layer: bytes, tol: Tolerance
) -> tuple[ImageDiff | None, list[str]]:
    """Compare a text-free layer with its baseline (``stored``, the file at ``path``)
    strictly: the diff and what fails. An unreadable baseline is a finding, not a crash.
    """
    try:
        graphics = compare_images(stored, layer, tol.channel)
    except ImageComparisonError as exc:
        return None, [f"graphics (text hidden): baseline {path}: {exc}"]
    return graphics, _graphics_findings(graphics, tol)
