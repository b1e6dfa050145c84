"""The regression engine at its edges: non-finite data, one name for two tests, tolerances
checked at the door, and messages whose numbers say what differs.

Oracles: pytest's own outcome counts and output (pytester), hand-built data trees whose
differences are known, and the pixels of hand-made images.
"""

from __future__ import annotations

import io
import math

import numpy as np
import pytest

from tcbviz.regression._compare import Tolerance
from tcbviz.regression._datadiff import compare_data, describe_data, from_json, to_json
from tcbviz.regression._images import compare_images

NAN_PROJECT = """
import numpy as np
from matplotlib.figure import Figure

GAP = {gap}


def test_broken_line(figure_regression):
    fig = Figure(figsize=(2, 1.5), dpi=40)
    ax = fig.add_subplot()
    ax.plot([0, GAP, 1, 2])
    ax.scatter([0, 1, 2], [1, np.inf, 0])
    figure_regression.check(fig, name="broken")
"""


def test_nan_and_infinity_in_a_figure_are_recorded_and_compared(pytester):
    """matplotlib's idiom for a broken line (a NaN) must be approvable, and a NaN that
    becomes a number must fail."""
    pytester.makepyfile(test_nan=NAN_PROJECT.format(gap="np.nan"))
    pytester.makeini("[pytest]\n")
    pytester.runpytest_subprocess("-p", "no:cacheprovider", "--tcbviz-accept").assert_outcomes(passed=1)
    recorded = (pytester.path / "figures" / "data" / "broken.json").read_text()
    assert '{"$float":"nan"}' in recorded and '{"$float":"inf"}' in recorded
    pytester.runpytest_subprocess("-p", "no:cacheprovider").assert_outcomes(passed=1)
    pytester.makepyfile(test_nan=NAN_PROJECT.format(gap="0.5"))
    changed = pytester.runpytest_subprocess("-p", "no:cacheprovider")
    changed.assert_outcomes(failed=1)
    assert "nan -> 0.5" in changed.stdout.str()


def test_non_finite_values_round_trip_and_compare():
    tree = {"a": [1.0, math.nan, -math.inf], "b": math.inf, "c": "nan"}
    assert from_json(to_json(tree))["c"] == "nan"  # a text stays a text
    back = from_json(to_json(tree))
    assert math.isnan(back["a"][1]) and back["a"][2] == -math.inf and back["b"] == math.inf
    assert compare_data(tree, back).equal
    assert not compare_data({"a": [1.0, math.nan]}, {"a": [1.0, 2.0]}).equal
    assert not compare_data({"b": math.inf}, {"b": 1e308}).equal
    assert not compare_data({"b": math.inf}, {"b": -math.inf}).equal


DUPLICATE_PROJECT = """
from matplotlib.figure import Figure


def draw(k):
    fig = Figure(figsize=(2, 1.5), dpi=40)
    fig.add_subplot().plot([0, k, 1])
    return fig


def test_one(figure_regression):
    figure_regression.check(draw(1), name="shared")


def test_two(figure_regression):
    figure_regression.check(draw(2), name="shared")
"""


@pytest.mark.parametrize("workers", [None, "2"], ids=["serial", "xdist"])
def test_one_name_for_two_tests_fails_naming_both(pytester, workers):
    pytester.makepyfile(test_dup=DUPLICATE_PROJECT)
    pytester.makeini("[pytest]\n")
    args = ["-p", "no:cacheprovider", "--tcbviz-accept", *(["-n", workers] if workers else [])]
    run = pytester.runpytest_subprocess(*args)
    run.assert_outcomes(passed=1, failed=1)
    out = run.stdout.str()
    assert "is checked by two tests" in out
    assert "test_dup.py::test_one" in out and "test_dup.py::test_two" in out


@pytest.mark.parametrize(
    ("fields", "error", "match"),
    [
        ({"data_rtol": math.nan}, ValueError, r"tolerance data_rtol must be finite and at least 0; got nan"),
        ({"data_atol": -1e-9}, ValueError, r"tolerance data_atol must be finite and at least 0"),
        ({"channel": "2"}, TypeError, r"tolerance channel must be a whole number; got str '2'"),
        ({"channel": True}, TypeError, r"tolerance channel must be a whole number; got bool True"),
        ({"channel": 300}, ValueError, r"tolerance channel must be from 0 to 255; got 300"),
        ({"graphics_pixels": 1.5}, TypeError, r"tolerance graphics_pixels must be a whole number"),
        ({"image_unexplained": 2.0}, ValueError, r"tolerance image_unexplained must be from 0 to 1"),
        ({"data_rtol": None}, TypeError, r"tolerance data_rtol must be a number; got NoneType None"),
    ],
)
def test_tolerances_are_checked_at_the_door(fields, error, match):
    with pytest.raises(error, match=match):
        Tolerance(**fields)
    from tcbviz.regression._user import subject

    with pytest.raises(error, match=match):  # what a check's tolerance= meets first
        subject("fig", "2d", fields)


def test_tolerance_that_is_not_a_mapping_is_a_type_error():
    from tcbviz.regression._user import subject

    with pytest.raises(TypeError, match="tolerance must be a mapping of Tolerance fields; got str"):
        subject("fig", "2d", "tight")  # type: ignore[arg-type]


def test_largest_by_counts_scalars_and_texts_say_so():
    """A width 1.5 -> 1.6 beside arrays that agree to 5e-12 is a difference of 0.1."""
    expected = {"lines": [{"width": 1.5, "xy": [[0.0, 1.0], [2.0, 3.0]]}], "title": "a"}
    actual = {"lines": [{"width": 1.6, "xy": [[0.0, 1.0 + 5e-12], [2.0, 3.0]]}], "title": "a"}
    diff = compare_data(expected, actual)
    assert diff.mismatches == 1 and diff.max_abs == pytest.approx(0.1)
    assert describe_data(diff) == "1 of 6 values differ (largest by 0.1)"
    retitled = compare_data({"title": "a", "x": [1.0]}, {"title": "b", "x": [1.0]})
    assert (
        describe_data(retitled)
        == "1 of 2 values differ (texts, flags or structure; no number beyond the tolerance)"
    )


def _png(pixels: np.ndarray) -> bytes:
    from PIL import Image

    buffer = io.BytesIO()
    Image.fromarray(pixels).save(buffer, format="png")
    return buffer.getvalue()


def test_a_change_below_the_channel_tolerance_counts_its_pixels():
    """On the baselines' own stack a 1-level change fails: the message must not say 0 pixels."""
    from tcbviz.regression._compare import _Context, _judge_image

    base = np.full((10, 10, 3), 200, np.uint8)
    changed = base.copy()
    changed[2:4, 2:5] = 201  # six pixels, one level: below channel=2
    diff = compare_images(_png(base), _png(changed))
    assert diff.differing == 0 and diff.changed == 6
    reasons, _ = _judge_image(diff, _Context(Tolerance(), {}, False, True))
    assert reasons[0].startswith("image: 6 pixels differ (largest channel difference 1")
