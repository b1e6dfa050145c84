"""Every bad input gets a ValueError or TypeError that names the parameter, index and value."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from tcbviz import TCBSpline

GOOD = [[0.0, 0.0], [1.0, 1.0], [2.0, 0.0]]


@pytest.mark.parametrize(
    ("points", "error", "match"),
    [
        ([[0.0, 0.0]], ValueError, r"at least 2 keys; got 1"),
        ([[0.0, 0.0], [1.0]], ValueError, r"rectangular array; row 1 has 1 entries while row 0 has 2"),
        ([], ValueError, r"shape \(n, d\).*1-d array of shape \(0,\)"),
        (np.zeros((3, 0)), ValueError, r"at least 1 coordinate"),
        (5.0, ValueError, r"0-d array"),
        (np.zeros((2, 2, 2)), ValueError, r"3-d array of shape \(2, 2, 2\)"),
        ([1.0, 2.0, 3.0], ValueError, r"for scalar keys pass points\[:, None\]"),
        ([["a", "b"], ["c", "d"]], TypeError, r"points must be real numbers; points\[0, 0\]='a' is str"),
        ([[0, 0], [1, "a"]], TypeError, r"points must be real numbers; points\[1, 1\]='a' is str"),
        ([[0, 0], [True, 1], [2, 0]], TypeError, r"points must be real numbers; points\[1, 0\]=True is bool"),
        ([[0.0, None], [1.0, 1.0]], TypeError, r"points\[0, 1\]=None is NoneType"),
        ("01", TypeError, r"points must be real numbers, not str"),
        ([[True, False], [False, True]], TypeError, r"points\[0, 0\]=True is bool"),
        (np.array([[True, False], [False, True]]), TypeError, r"not booleans"),
        ([[1j, 0], [0, 1]], TypeError, r"points\[0, 0\]=1j is complex"),
        (np.array([[1j, 0], [0, 1]]), TypeError, r"not complex"),
        ([[0.0, 0.0], [1.0, np.nan]], ValueError, r"points must be finite: points\[1, 1\]=nan"),
        ([[0.0, np.inf], [1.0, 1.0]], ValueError, r"points\[0, 1\]=inf"),
    ],
)
def test_bad_points(points, error, match):
    with pytest.raises(error, match=match):
        TCBSpline(points)


@pytest.mark.parametrize(
    ("times", "kwargs", "match"),
    [
        ([0, 1], {}, r"times must have shape \(3,\); got shape \(2,\)"),
        ([0, 1, 2], {"ends": "closed"}, r"shape \(4,\) \(n \+ 1 entries for a closed curve\)"),
        ([0, 2, 2], {}, r"times\[2\]=2.0 is not greater than times\[1\]=2.0"),
        ([0, 3, 1], {}, r"increase strictly: times\[2\]=1.0"),
        ([0, np.nan, 2], {}, r"times must be finite: times\[1\]=nan"),
        ([[0, 1, 2]], {}, r"shape \(3,\); got shape \(1, 3\)"),
    ],
)
def test_bad_times(times, kwargs, match):
    with pytest.raises(ValueError, match=match):
        TCBSpline(GOOD, times, **kwargs)


def test_non_numeric_times():
    with pytest.raises(TypeError, match=r"times must be real numbers"):
        TCBSpline(GOOD, ["0", "1", "2"])


@pytest.mark.parametrize("name", ["tension", "continuity", "bias"])
@pytest.mark.parametrize(
    ("value", "error", "match"),
    [
        (1.5, ValueError, r"{name}=1.5 is outside the valid range \[-1, 1\]"),
        ([0, -1.01, 0], ValueError, r"{name}\[1\]=-1.01 is outside the valid range \[-1, 1\]"),
        (
            [0, 0],
            ValueError,
            r"{name} must be a scalar or have one value per key, shape \(3,\); got shape \(2,\)",
        ),
        (np.nan, ValueError, r"{name} must be finite"),
        ([0, 0, np.inf], ValueError, r"{name} must be finite: {name}\[2\]=inf"),
        ("0.5", TypeError, r"{name} must be real numbers, not str"),
    ],
)
def test_bad_parameters(name, value, error, match):
    with pytest.raises(error, match=match.format(name=name)):
        TCBSpline(GOOD, **{name: value})


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        (
            {"rule": "catmull"},
            ValueError,
            r"rule must be one of 'eberly', 'kochanek-bartels', 'span', 'barry-goldman'; got 'catmull'",
        ),
        ({"rule": None}, TypeError, r"rule must be one of .*; got NoneType None"),
        (
            {"ends": "clamped"},
            ValueError,
            r"ends must be one of 'natural', 'duplicate', 'reflect', 'closed'; got 'clamped'",
        ),
        ({"ends": 3}, TypeError, r"ends must be one of .*; got int 3"),
        ({"ends": ([1, 0],)}, ValueError, r"a pair \(start_tangent, end_tangent\); got 1 items"),
        (
            {"ends": ([1, 0, 0], [0, 1])},
            ValueError,
            r"ends\[0\] \(start tangent\) must have shape \(2,\) like a point; got shape \(3,\)",
        ),
        ({"ends": ([1, 0], [0, np.nan])}, ValueError, r"ends\[1\] \(end tangent\)\[1\]=nan"),
        ({"match_speed": "yes"}, TypeError, r"match_speed must be True or False; got str 'yes'"),
    ],
)
def test_bad_options(kwargs, error, match):
    with pytest.raises(error, match=match):
        TCBSpline(GOOD, **kwargs)


@pytest.mark.parametrize(
    ("t", "error", "match"),
    [
        (2.5, ValueError, r"t=2.5 is outside the curve's time range \[0.0, 2.0\]"),
        ([0.5, -0.1], ValueError, r"t\[1\]=-0.1 is outside the curve's time range"),
        ([[0.0, 1.0], [3.0, 1.0]], ValueError, r"t\[1, 0\]=3.0 is outside"),
        ([0.5, np.nan], ValueError, r"t must be finite: t\[1\]=nan"),
        (np.inf, ValueError, r"t must be finite: t=inf"),
        ("1.0", TypeError, r"t must be real numbers, not str"),
        ([1j], TypeError, r"t must be real numbers; t\[0\]=1j is complex"),
        (np.array([1j]), TypeError, r"t must be real numbers, not complex"),
        ([True, 2.0], TypeError, r"t must be real numbers; t\[0\]=True is bool"),
        (True, TypeError, r"t must be real numbers, not booleans"),
    ],
)
def test_bad_evaluation_times(t, error, match):
    spline = TCBSpline(GOOD)
    with pytest.raises(error, match=match):
        spline(t)


@pytest.mark.parametrize(
    ("order", "error", "match"),
    [
        (4, ValueError, r"order must be 0, 1, 2 or 3; got 4"),
        (-1, ValueError, r"got -1"),
        (1.0, TypeError, r"order must be an integer"),
        (True, TypeError, r"order must be an integer"),
    ],
)
def test_bad_derivative_order(order, error, match):
    with pytest.raises(error, match=match):
        TCBSpline(GOOD).derivative(1.0, order=order)


def test_no_nan_reaches_the_user_on_degenerate_but_valid_input():
    """Coincident points and zero tangents are valid: the curve stays finite."""
    spline = TCBSpline([[1.0, 1.0]] * 4, match_speed=True, continuity=0.5)
    assert np.isfinite(spline(np.linspace(0, 3, 31))).all()
    assert np.isfinite(spline.derivative(np.linspace(0, 3, 31), 3)).all()


@pytest.mark.parametrize(
    ("points", "times"),
    [
        ([[0.0, 0.0], [1e308, -1e308], [-1e308, 1e308]], None),
        ([[0.0, 0.0], [1.0, 1.0], [2.0, 0.0]], [0.0, 1e-300, 1.0]),
    ],
)
def test_overflow_is_an_error_not_a_nan(points, times):
    """Finite input whose tangents overflow float64 is refused, with no numpy warning."""
    with pytest.raises(ValueError, match=r"overflow float64: .*rescale the points or the times"):
        TCBSpline(points, times)


JUNK = st.one_of(
    st.none(),
    st.booleans(),
    st.text(max_size=3),
    st.floats(allow_nan=True),
    st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=4),
    st.lists(st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=3), max_size=5),
    st.lists(st.one_of(st.none(), st.text(max_size=2), st.integers()), max_size=4),
)


@given(
    points=JUNK,
    times=JUNK,
    tension=JUNK,
    ends=st.one_of(JUNK, st.sampled_from(["natural", "closed", "reflect"])),
    t=JUNK,
)
def test_any_input_gives_a_curve_or_a_clear_error(points, times, tension, ends, t):
    """Property: junk of any shape, kind or value gives a result or a ValueError/TypeError,
    never an IndexError, a ZeroDivisionError, a warning or a NaN."""
    try:
        spline = TCBSpline(
            points,
            times,
            tension=0.0 if tension is None else tension,
            ends="natural" if ends is None else ends,
        )
    except (ValueError, TypeError):
        return
    assert np.isfinite(spline.coefficients).all()
    try:
        value = spline(spline.domain[0] if t is None else t)
    except (ValueError, TypeError):
        return
    assert np.isfinite(value).all()


def test_every_tcbviz_error_has_one_base():
    """``except TCBVizError`` catches each error tcbviz raises about files, figures and formats
    (and each is still a ValueError, as before). Oracle: the classes themselves."""
    from tcbviz import TCBVizError
    from tcbviz.conformance._identify import IdentifyError
    from tcbviz.export import ExportError
    from tcbviz.export._gltf import GLTFError
    from tcbviz.figures import UnknownFigureError, get
    from tcbviz.keyfile import KeyFileError
    from tcbviz.regression._baseline import BaselineError
    from tcbviz.regression._images import ImageComparisonError
    from tcbviz.regression._user import FigureNameError

    errors = [
        IdentifyError, ExportError, GLTFError, UnknownFigureError, KeyFileError, BaselineError,
        ImageComparisonError, FigureNameError,
    ]  # fmt: skip
    assert all(issubclass(e, TCBVizError) and issubclass(e, ValueError) for e in errors)
    with pytest.raises(TCBVizError, match="no figure named"):
        get("no-such-figure")
