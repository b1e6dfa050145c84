"""Image and data comparison against hand-derived values, and its errors."""

from __future__ import annotations

import io
import math

import numpy as np
import pytest
from PIL import Image

from tcbviz.regression._compare import FigureMismatch
from tcbviz.regression._datadiff import compare_data
from tcbviz.regression._images import ImageComparisonError, compare_images, diff_image, load_image


def png(array: np.ndarray) -> bytes:
    buffer = io.BytesIO()
    Image.fromarray(array.astype(np.uint8)).save(buffer, format="png")
    return buffer.getvalue()


WHITE = np.full((10, 10, 3), 255, dtype=np.uint8)


def test_identical_images():
    diff = compare_images(png(WHITE), png(WHITE))
    assert diff.identical
    assert (diff.rms, diff.max_difference, diff.differing, diff.unexplained) == (0.0, 0, 0, 0)
    assert diff.size == (10, 10)
    assert diff.pixels == 100


def test_one_black_pixel_by_hand():
    """Hand-derived: one pixel off by 255 in 3 of 300 channels: RMS = sqrt(3·255²/300) = 25.5;
    a lone black pixel on white is nothing a neighbour explains."""
    changed = WHITE.copy()
    changed[4, 6] = 0
    diff = compare_images(png(WHITE), png(changed))
    assert diff.rms == pytest.approx(math.sqrt(3 * 255**2 / 300))
    assert diff.rms == pytest.approx(25.5)
    assert (diff.max_difference, diff.differing, diff.unexplained) == (255, 1, 1)


def test_antialiasing_along_an_edge_is_explained():
    """A grey pixel on a black/white edge lies within its neighbourhood's range: explained."""
    edge = WHITE.copy()
    edge[:, :5] = 0
    softened = edge.copy()
    softened[3, 5] = 128  # the edge pixel re-rasterised half-covered
    diff = compare_images(png(edge), png(softened))
    assert diff.differing == 1
    assert diff.unexplained == 0


def test_a_one_pixel_shift_is_within_the_neighbourhood_but_counted_as_differing():
    """An edge moved by one pixel: every pixel along it differs (the strict graphics layer
    catches it), yet each is explained by a neighbour (the lenient image layer forgives it)."""
    edge = WHITE.copy()
    edge[:, :5] = 0
    shifted = WHITE.copy()
    shifted[:, :6] = 0
    diff = compare_images(png(edge), png(shifted))
    assert diff.differing == 10
    assert diff.unexplained == 0


def test_channel_threshold():
    nudged = WHITE.copy()
    nudged[0, 0] = 253
    assert compare_images(png(WHITE), png(nudged), channel=2).differing == 0
    assert compare_images(png(WHITE), png(nudged), channel=1).differing == 1


def test_arrays_and_paths_are_accepted(tmp_path):
    path = tmp_path / "a.png"
    path.write_bytes(png(WHITE))
    assert compare_images(path, WHITE).identical
    assert compare_images(str(path), png(WHITE)).identical


def test_errors_name_the_problem(tmp_path):
    with pytest.raises(ImageComparisonError, match=r"expected image .*missing.png does not exist"):
        compare_images(tmp_path / "missing.png", png(WHITE))
    garbage = tmp_path / "garbage.png"
    garbage.write_bytes(b"not a png at all")
    with pytest.raises(ImageComparisonError, match=r"actual image .*garbage.png is not a readable"):
        compare_images(png(WHITE), garbage)
    with pytest.raises(ImageComparisonError, match=r"images differ in size: expected 10×10, got 12×10"):
        compare_images(png(WHITE), png(np.full((10, 12, 3), 255)))
    with pytest.raises(ImageComparisonError, match="not a readable image"):
        load_image(b"\x89PNG broken")


def test_diff_image_marks_the_changed_pixel():
    changed = WHITE.copy()
    changed[2, 3] = 0
    marked = load_image(diff_image(png(WHITE), png(changed)))
    assert tuple(marked[2, 3]) == (255, 0, 200)
    assert (marked[0, 0] == 255).all()


def test_mismatch_is_an_assertion_error():
    assert issubclass(FigureMismatch, AssertionError)
    assert issubclass(ImageComparisonError, ValueError)


def test_data_within_tolerance_is_equal():
    base = {"axes": [{"xy": [[0.0, 1.0], [2.0, 3.0]], "style": "-"}], "texts": [{"text": "a"}]}
    near = {"axes": [{"xy": [[0.0, 1.0 + 1e-12], [2.0, 3.0]], "style": "-"}], "texts": [{"text": "a"}]}
    diff = compare_data(base, near)
    assert diff.equal
    assert diff.compared == 6


def test_data_differences_are_located():
    base = {"axes": [{"xy": [[0.0, 1.0], [2.0, 3.0]]}], "texts": [{"text": "a", "size": 10.0}]}
    moved = {"axes": [{"xy": [[0.0, 1.0], [2.0, 3.01]]}], "texts": [{"text": "b", "size": 10.0}]}
    diff = compare_data(base, moved)
    assert diff.mismatches == 2
    assert diff.max_abs == pytest.approx(0.01)
    assert diff.details == ["axes[0].xy[1][1]: 3.0 -> 3.01", "texts[0].text: 'a' -> 'b'"]


def test_data_structure_changes_count():
    base = {"axes": [{"xy": [[0.0, 1.0]]}], "texts": []}
    diff = compare_data(base, {"axes": [{"xy": [[0.0, 1.0], [1.0, 1.0]]}], "texts": [], "extra": 1})
    assert diff.mismatches == 2
    assert any("shape (1, 2) -> (2, 2)" in d for d in diff.details)
    assert any(d.startswith("extra: '<absent>' -> 1") for d in diff.details)


def test_a_cache_of_verdicts_gives_the_same_verdicts_and_never_hides_a_change(tmp_path):
    """check_figure with a cache: the same verdict from the cache, and a different render
    (a real change) is a different key."""
    from helpers import copy_baselines
    from mutations import font_drift, swapped_tangents

    from tcbviz.figures import REGISTRY, render
    from tcbviz.regression._compare import check_figure

    # hinting drift is tolerated only where FreeType differs from the baselines'
    root = copy_baselines(tmp_path / "figures", kinds=("2d",), freetype="2.6.1")
    cache: dict = {}
    with font_drift():  # the PNG differs from its baseline: the image layers run
        first = check_figure(root, render(REGISTRY["note-5-continuity"], graphics=False), cache=cache)
        again = check_figure(root, render(REGISTRY["note-5-continuity"], graphics=False), cache=cache)
    assert first.passed and again.passed and len(cache) == 2
    assert (first.image, first.graphics) == (again.image, again.graphics)
    with swapped_tangents():
        changed = check_figure(root, render(REGISTRY["note-5-continuity"], graphics=False), cache=cache)
    assert not changed.passed and any(r.startswith("graphics") for r in changed.reasons)
