"""A TCB curve as Hermite keys and as cubic Bézier segments: the same curve, exactly.

Oracles: the Bernstein form of a cubic Bézier curve and glTF 2.0's CUBICSPLINE formula
(Appendix C of the specification), each evaluated here in numpy from the converted
numbers alone, against TCBSpline at 10^4 random times per case; and TCBSpline itself,
which a HermiteSpline given its tangents must equal to the last bit.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from strategies import RULE_NAMES, key_frames, parameters

from tcbviz import HermiteSpline, TCBSpline

ENDS = ("natural", "duplicate", "reflect", "closed", "tangents")


@st.composite
def splines(draw):
    points, times = draw(key_frames(min_keys=2, max_keys=7))
    n, d = points.shape
    ends = draw(st.sampled_from(ENDS))
    if ends == "closed":
        times = np.concatenate([times, [times[-1] + draw(st.floats(0.1, 10))]])
    elif ends == "tangents":
        ends = tuple(draw(st.lists(st.floats(-10, 10), min_size=d, max_size=d)) for _ in range(2))
    dials = {name: draw(parameters(n)) for name in ("tension", "continuity", "bias")}
    return TCBSpline(
        points,
        times,
        rule=draw(st.sampled_from(RULE_NAMES)),
        match_speed=draw(st.booleans()),
        ends=ends,
        **dials,
    )


def _random_times(spline, count=10_000, seed=0):
    rng = np.random.default_rng(seed)
    return np.sort(rng.uniform(spline.times[0], spline.times[-1], count))


def _scale(spline):
    steps = np.diff(spline.times)
    return np.abs(spline.points).max() + steps.max() * max(
        np.abs(spline.incoming).max(), np.abs(spline.outgoing).max()
    )


@given(spline=splines())
def test_bezier_segments_are_the_curve(spline):
    control = spline.bezier()  # (m, 4, d)
    t = _random_times(spline)
    i = np.clip(np.searchsorted(spline.times, t, side="right") - 1, 0, len(spline.times) - 2)
    u = ((t - spline.times[i]) / np.diff(spline.times)[i])[:, None]
    p0, p1, p2, p3 = (control[i, k] for k in range(4))
    bernstein = (1 - u) ** 3 * p0 + 3 * (1 - u) ** 2 * u * p1 + 3 * (1 - u) * u**2 * p2 + u**3 * p3
    np.testing.assert_allclose(bernstein, spline(t), rtol=0, atol=1e-12 * _scale(spline) + 1e-300)


@given(spline=splines())
def test_hermite_keys_through_the_gltf_formula_are_the_curve(spline):
    keys = spline.hermite_keys()
    closed = spline.ends == "closed"
    assert len(keys.times) == len(spline.points) + closed
    assert not keys.incoming[0].any() and not keys.outgoing[-1].any()  # glTF: written as zeros
    t = _random_times(spline)
    k = np.clip(np.searchsorted(keys.times, t, side="right") - 1, 0, len(keys.times) - 2)
    td = (keys.times[k + 1] - keys.times[k])[:, None]
    s = (t[:, None] - keys.times[k][:, None]) / td
    gltf = (
        (2 * s**3 - 3 * s**2 + 1) * keys.values[k]
        + td * (s**3 - 2 * s**2 + s) * keys.outgoing[k]
        + (-2 * s**3 + 3 * s**2) * keys.values[k + 1]
        + td * (s**3 - s**2) * keys.incoming[k + 1]
    )
    np.testing.assert_allclose(gltf, spline(t), rtol=0, atol=1e-12 * _scale(spline) + 1e-300)


@given(spline=splines())
def test_a_hermite_spline_with_the_tcb_tangents_is_the_same_curve_to_the_bit(spline):
    copy = HermiteSpline(
        spline.points,
        spline.times,
        incoming=spline.incoming,
        outgoing=spline.outgoing,
        closed=spline.ends == "closed",
    )
    t = _random_times(spline, 257)
    tiny = np.finfo(np.float64).tiny
    lossy = any(np.any((x != 0) & (np.abs(x) < tiny)) for x in (spline.incoming, spline.outgoing))
    if lossy:
        # Tangents below 2**-1022 are subnormal: reported, they have lost the low bits that
        # the spline computed with (on points scaled by a power of two), so the copy built
        # from them differs there, by those bits and no more (hypothesis found points near
        # 1e-309). The curve is the same to the spacing of subnormals, scaled by each order.
        step = float(np.diff(spline.times).min())
        for order in range(4):
            np.testing.assert_allclose(
                copy.derivative(t, order),
                spline.derivative(t, order),
                rtol=1e-12,
                atol=2.0**-1060 / step**order,
            )
        return
    for order in range(4):
        assert np.array_equal(copy.derivative(t, order), spline.derivative(t, order))
    assert np.array_equal(copy.coefficients, spline.coefficients)


@pytest.mark.parametrize(
    ("kwargs", "error", "message"),
    [
        (
            {"incoming": [[0, 0]], "outgoing": [[0, 0], [1, 1]]},
            ValueError,
            r"incoming must have the shape of points, \(2, 2\)",
        ),
        (
            {"incoming": [[0, 0], [1, 1]], "outgoing": [[0, 0], [1, np.nan]]},
            ValueError,
            r"outgoing must be finite: outgoing\[1, 1\]=nan",
        ),
        ({"incoming": "0", "outgoing": [[0, 0], [1, 1]]}, TypeError, "incoming must be real numbers"),
        (
            {"incoming": [[0, 0], [1, 1]], "outgoing": [[0, 0], [1, 1]], "closed": 1},
            TypeError,
            "closed must be True or False",
        ),
    ],
)
def test_hermite_spline_refuses_bad_tangents(kwargs, error, message):
    with pytest.raises(error, match=message):
        HermiteSpline([[0, 0], [1, 1]], **kwargs)


def test_call_takes_scipys_nu():
    """scipy's convention (PPoly.__call__(x, nu)): spline(t, nu=k) is spline.derivative(t, k)."""
    spline = TCBSpline([[0, 0], [1, 2], [3, 1], [4, 4]], [0, 1, 3.5, 4], tension=0.3)
    t = np.linspace(0, 4, 33)
    for k in range(4):
        assert np.array_equal(spline(t, nu=k), spline.derivative(t, k))
        assert np.array_equal(spline(t, k), spline.derivative(t, k))
    with pytest.raises(ValueError, match="order must be 0, 1, 2 or 3; got 4"):
        spline(t, nu=4)
