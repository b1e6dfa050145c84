"""Image and data comparison against hand-derived values, and its errors."""

from __future__ import annotations

import io
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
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


def test_an_array_that_is_not_rgb_uint8_is_a_type_error():
    with pytest.raises(
        TypeError, match=r"actual image must be .* uint8 array; got a float64 array of shape \(10, 10, 3\)"
    ):
        compare_images(WHITE, WHITE / 255.0)
    with pytest.raises(TypeError, match=r"expected image .*got a uint8 array of shape \(10, 10\)"):
        compare_images(WHITE[..., 0], WHITE)


def _by_the_formula(a, b, channel):
    """The counts written out in int16 arithmetic over whole images, as the definitions of
    ImageDiff's fields read (the 3×3 neighbourhood by padding with the border pixel)."""
    a16, b16 = a.astype(np.int16), b.astype(np.int16)
    difference = np.abs(a16 - b16)
    largest = difference.max(axis=2)
    h, w = largest.shape

    def neighbourhood(image):
        padded = np.pad(image, ((1, 1), (1, 1), (0, 0)), mode="edge")
        windows = [padded[1 + dy : 1 + dy + h, 1 + dx : 1 + dx + w] for dy in (-1, 0, 1) for dx in (-1, 0, 1)]
        return np.min(windows, axis=0), np.max(windows, axis=0)

    (low_a, high_a), (low_b, high_b) = neighbourhood(a16), neighbourhood(b16)
    b_in_a = ((b16 >= low_a - channel) & (b16 <= high_a + channel)).all(axis=2)
    a_in_b = ((a16 >= low_b - channel) & (a16 <= high_b + channel)).all(axis=2)
    differing = largest > channel
    return dict(
        size=(w, h),
        rms=float(np.sqrt(np.mean(difference.astype(np.float64) ** 2))),
        max_difference=int(difference.max()),
        differing=int(differing.sum()),
        unexplained=int((differing & ~(b_in_a & a_in_b)).sum()),
        changed=int((largest > 0).sum()),
    )


@settings(max_examples=60)
@given(
    st.integers(1, 12),
    st.integers(1, 12),
    st.integers(0, 2**32 - 1),
    st.sampled_from([0, 2, 40]),
    st.sampled_from([0.0, 0.02, 0.5, 1.0]),
)
def test_image_counts_are_the_formulas_to_the_bit(height, width, seed, channel, share):
    """Oracle: ImageDiff's fields computed from their definitions, in int16 over the whole
    image (compare_images works in uint8 and visits only the pixels that differ)."""
    rng = np.random.default_rng(seed)
    a = rng.integers(0, 256, size=(height, width, 3), dtype=np.uint8)
    b = a.copy()
    moved = rng.random((height, width)) < share
    b[moved] = rng.integers(0, 256, size=(int(moved.sum()), 3), dtype=np.uint8)
    b[rng.random((height, width)) < share] += np.uint8(1)  # near misses, wrapping at 255
    diff = compare_images(a, b, channel)
    assert vars(diff) == _by_the_formula(a, b, channel)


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
