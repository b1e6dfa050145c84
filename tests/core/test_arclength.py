"""Arc length, its inverse and motion at a chosen speed.

Oracle: a 50-digit mpmath quadrature (tanh-sinh) of the same speed |P'(u)| from the same
coefficients, split at every real critical point of the speed found by mpmath's own
polynomial roots, over a hypothesis suite of every rule × end condition × match_speed, 1-D
to 3-D, uneven steps up to 10³, τ = 1 keys (zero speed at a key), 1-D motions that turn back
(zero speed inside a segment), repeated points, and magnitudes from 1e-100 to 1e100. Hand-
derived values for straight lines; properties (monotone, inverse) for the rest.
"""

from __future__ import annotations

import mpmath
import numpy as np
import pytest
from helpers import TESTS
from hypothesis import given, settings
from hypothesis import strategies as st

from tcbviz import TCBSpline

mpmath.mp.dps = 50


def _mp_segment(a, b, c, d, u_end):
    """∫_0^u_end |B + 2Cu + 3Du²| du in 50 digits, split at the speed's critical points."""
    # mpmath's quad stops on an absolute error estimate: integrate the speed scaled to ~1
    # (exact in 50 digits) and scale the length back
    unit = mpmath.mpf(float(max(np.abs(b).max(), np.abs(c).max(), np.abs(d).max()) or 1.0))
    B, C, D = ([mpmath.mpf(float(x)) / unit for x in v] for v in (b, c, d))

    def speed(u):
        return mpmath.sqrt(sum((B[k] + 2 * C[k] * u + 3 * D[k] * u * u) ** 2 for k in range(len(B))))

    dd = sum(x * x for x in D)
    cd = sum(x * y for x, y in zip(C, D))
    bd = sum(x * y for x, y in zip(B, D))
    cc = sum(x * x for x in C)
    bc = sum(x * y for x, y in zip(B, C))
    coefficients = [18 * dd, 18 * cd, 6 * bd + 4 * cc, 2 * bc]
    while coefficients and coefficients[0] == 0:
        coefficients.pop(0)
    cuts = []
    if len(coefficients) > 1:
        for root in mpmath.polyroots(coefficients[::-1], maxsteps=200, extraprec=200, asc=True):
            if abs(mpmath.im(root)) < mpmath.mpf(10) ** -30 and 0 < mpmath.re(root) < u_end:
                cuts.append(mpmath.re(root))
    points = [mpmath.mpf(0), *sorted(cuts), mpmath.mpf(float(u_end))]
    return unit * mpmath.quad(speed, points)


def mp_arc_length(spline: TCBSpline, t: float, whole: dict | None = None):
    """The oracle: arc length from the start to time t, 50 digits. ``whole`` keeps each
    whole segment's length once computed (pass one dict per spline)."""
    whole = {} if whole is None else whole
    times = spline.times
    i = min(int(np.searchsorted(times, t, side="right")) - 1, len(times) - 2)
    total = mpmath.mpf(0)
    a, b, c, d = spline.coefficients
    for k in range(i):
        if k not in whole:
            whole[k] = _mp_segment(a[k], b[k], c[k], d[k], 1.0)
        total += whole[k]
    u = (t - times[i]) / (times[i + 1] - times[i])
    if u > 0:
        total += _mp_segment(a[i], b[i], c[i], d[i], u)
    return total


@st.composite
def curves(draw):
    n = draw(st.integers(2, 6))
    dim = draw(st.integers(1, 3))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    points = rng.normal(size=(n, dim))
    kind = draw(st.sampled_from(["plain", "tension-1", "turn-back", "repeated"]))
    tension = rng.uniform(-1, 1, n) * draw(st.sampled_from([0.0, 1.0]))
    if kind == "tension-1":
        tension[draw(st.integers(0, n - 1))] = 1.0  # speed zero at a key
    if kind == "turn-back" and n >= 3:
        points[:, :] = 0.0
        points[1, 0] = 1.0  # a 1-D motion out and back: the speed vanishes inside a segment
    if kind == "repeated" and n >= 3:
        points[1] = points[2]  # a zero chord
    ratio = draw(st.sampled_from([1.0, 10.0, 1e3]))
    steps = np.exp(rng.uniform(0, np.log(ratio), n)) if ratio > 1 else np.ones(n)
    ends = draw(st.sampled_from(["natural", "duplicate", "reflect", "closed"]))
    times = np.concatenate([[0.0], np.cumsum(steps[: n if ends == "closed" else n - 1])])
    scale = 10.0 ** draw(st.sampled_from([-100, -10, 0, 10, 100]))
    time_scale = 10.0 ** draw(st.sampled_from([-50, 0, 50]))
    spline = TCBSpline(
        points * scale,
        times * time_scale,
        tension=tension,
        continuity=rng.uniform(-1, 1, n) * draw(st.sampled_from([0.0, 1.0])),
        bias=rng.uniform(-1, 1, n) * draw(st.sampled_from([0.0, 1.0])),
        rule=draw(st.sampled_from(["eberly", "kochanek-bartels", "span", "barry-goldman"])),
        ends=ends,
        match_speed=draw(st.booleans()),
    )
    return spline, rng


@settings(max_examples=40)
@given(curves())
def test_arc_length_equals_a_50_digit_quadrature(case):
    spline, rng = case
    t = np.concatenate([spline.times, rng.uniform(spline.times[0], spline.times[-1], 4)])
    ours = spline.arc_length(t)
    whole: dict = {}
    for value, time in zip(ours, t):
        expected = mp_arc_length(spline, float(time), whole)
        if expected == 0:
            assert value == 0.0
            continue
        error = abs(mpmath.mpf(float(value)) - expected) / expected
        assert error <= 1e-13, (float(time), float(value), float(expected), float(error))
    np.testing.assert_array_equal(ours[: len(spline.times)], spline.arc_length(spline.times))
    assert spline.length == ours[len(spline.times) - 1]


@settings(max_examples=40)
@given(curves())
def test_time_at_length_inverts_arc_length_and_is_monotone(case):
    spline, rng = case
    total = spline.length
    if total == 0.0:
        with pytest.raises(ValueError, match="the curve has length 0"):
            spline.time_at_length(0.0)
        return
    s = np.concatenate([np.linspace(0.0, total, 201), rng.uniform(0, total, 50)])
    t = spline.time_at_length(s)
    assert np.all((t >= spline.times[0]) & (t <= spline.times[-1]))
    back = spline.arc_length(t)
    assert np.abs(back - s).max() <= 1e-12 * total
    ordered = spline.time_at_length(np.linspace(0.0, total, 201))
    assert np.all(np.diff(ordered) >= 0)  # monotone in s


def test_a_straight_line_by_hand():
    """Hand-derived: keys (0,0), (3,4) at t = 0, 2 with natural ends are a line of length 5
    travelled at constant speed 2.5."""
    line = TCBSpline([[0, 0], [3, 4]], [0, 2])
    assert line.length == 5.0
    np.testing.assert_allclose(line.arc_length([0.0, 0.5, 1.0, 2.0]), [0.0, 1.25, 2.5, 5.0], rtol=1e-15)
    np.testing.assert_allclose(line.time_at_length([0.0, 1.25, 5.0]), [0.0, 0.5, 2.0], rtol=1e-15)
    np.testing.assert_allclose(line.speed([0.0, 1.3]), [2.5, 2.5], rtol=1e-15)
    np.testing.assert_allclose(line.at_length(2.5), [1.5, 2.0], rtol=1e-15)
    np.testing.assert_allclose(line.at_length([1.0, 4.0], order=1), [[0.6, 0.8], [0.6, 0.8]], rtol=1e-15)
    np.testing.assert_allclose(line.at_length(1.0, order=2), [0.0, 0.0], atol=1e-15)


def test_curvature_of_a_circle_like_loop_points_inward():
    """Properties: the curvature vector is orthogonal to the unit tangent, points towards the
    inside of a convex closed loop, and its length integrates to the total turning, 2π."""
    angles = np.linspace(0, 2 * np.pi, 9)[:-1]
    loop = TCBSpline(np.c_[np.cos(angles), np.sin(angles)] * 10, ends="closed")
    s = np.linspace(0, loop.length, 33)[:-1]
    tangent, curvature, where = loop.at_length(s, 1), loop.at_length(s, 2), loop.at_length(s)
    np.testing.assert_allclose(np.linalg.norm(tangent, axis=1), 1.0, rtol=1e-14)
    np.testing.assert_allclose(np.einsum("ij,ij->i", tangent, curvature), 0.0, atol=1e-12)
    assert np.all(np.einsum("ij,ij->i", curvature, -where) > 0)
    fine = np.linspace(0, loop.length, 20001)
    kappa = np.linalg.norm(loop.at_length(fine, 2), axis=1)
    turning = np.sum((kappa[1:] + kappa[:-1]) / 2 * np.diff(fine))  # trapezoid
    assert turning == pytest.approx(2 * np.pi, rel=1e-6)


def test_at_zero_speed_the_tangent_is_the_acceleration_direction_and_curvature_is_refused():
    spline = TCBSpline([[0, 0], [1, 1], [2, 0]], tension=[0, 1, 0], ends="duplicate")
    s = float(spline.arc_length(1.0))
    assert spline.speed(1.0) == 0.0
    direction = spline.at_length(s, order=1)
    acceleration = spline.derivative(1.0, 2)
    np.testing.assert_allclose(direction, acceleration / np.linalg.norm(acceleration))
    with pytest.raises(ValueError, match="the curvature is not defined where the speed is zero"):
        spline.at_length(s, order=2)


def test_beads_at_equal_arc_length():
    spline = TCBSpline([[14, 256], [14, 86], [142, 86], [142, 256], [270, 256], [270, 86]], ends="duplicate")
    times = spline.at_constant_speed(21)
    gaps = np.diff(spline.arc_length(times))
    np.testing.assert_allclose(gaps, spline.length / 20, rtol=1e-12)
    assert times[0] == spline.times[0] and times[-1] == spline.times[-1]


@pytest.mark.parametrize(
    ("s", "error", "match"),
    [
        (-1.0, ValueError, r"s=-1.0 is outside the curve's length range \[0.0, 5.0\]"),
        ([1.0, 5.5], ValueError, r"s\[1\]=5.5 is outside the curve's length range"),
        ([0.5, np.nan], ValueError, r"s must be finite: s\[1\]=nan"),
        (np.inf, ValueError, r"s must be finite: s=inf"),
        ("1", TypeError, r"s must be real numbers, not str '1'"),
        ([True], TypeError, r"s\[0\]=True is bool"),
    ],
)
def test_bad_lengths_get_one_line_errors(s, error, match):
    line = TCBSpline([[0, 0], [3, 4]])
    with pytest.raises(error, match=match):
        line.time_at_length(s)


def test_a_curve_of_length_zero_says_so():
    dot = TCBSpline([[1, 1], [1, 1], [1, 1]])
    assert dot.length == 0.0 and dot.arc_length([0.0, 2.0]).tolist() == [0.0, 0.0]
    with pytest.raises(ValueError, match=r"the curve has length 0 \(every key at one point\)"):
        dot.time_at_length(0.0)
    with pytest.raises(ValueError, match="n must be a whole number of at least 2"):
        TCBSpline([[0, 0], [1, 1]]).at_constant_speed(1)


# -- motion at a chosen speed -------------------------------------------------------------

NOTE = [[14, 256], [14, 86], [142, 86], [142, 256], [270, 256], [270, 86]]


def test_constant_speed_motion_covers_equal_lengths_in_equal_times():
    spline = TCBSpline(NOTE, ends="duplicate", tension=[0, 0, 0, 1, 0, 0])
    motion = spline.motion(duration=10.0)
    tau = np.linspace(0, 10, 101)
    np.testing.assert_allclose(
        spline.arc_length(motion.time(tau)), spline.length * tau / 10, rtol=1e-12, atol=1e-9
    )
    speed = np.linalg.norm(motion.velocity(tau[1:-1]), axis=1)
    np.testing.assert_allclose(speed, spline.length / 10, rtol=1e-12)
    same = spline.motion(speed=spline.length / 10)
    assert same.duration == pytest.approx(10.0, rel=1e-15)
    np.testing.assert_allclose(same(tau), motion(tau), atol=1e-9)


def test_a_speed_table_is_integrated_exactly():
    """Hand-derived: speed rising linearly from 0 to v over T covers v·T/2, and the distance
    at τ is v·τ²/(2T) (Eberly's motion with a specified speed)."""
    spline = TCBSpline([[0, 0], [3, 4]])  # length 5
    motion = spline.motion(speed=([0.0, 2.0], [0.0, 5.0]))  # covers 5 in exactly 2
    assert motion.duration == pytest.approx(2.0, rel=1e-15)
    tau = np.array([0.0, 0.5, 1.0, 2.0])
    np.testing.assert_allclose(motion.distance(tau), 5.0 * tau**2 / 4, rtol=1e-15)
    np.testing.assert_allclose(np.linalg.norm(motion.velocity([1.0]), axis=1), 2.5, rtol=1e-14)


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({}, TypeError, "motion needs a speed or a duration"),
        ({"speed": 1.0, "duration": 2.0}, TypeError, "not both"),
        ({"duration": 0.0}, ValueError, "duration must be a positive finite number; got 0.0"),
        ({"speed": -1.0}, ValueError, "speed must be a positive finite number; got -1.0"),
        ({"speed": True}, TypeError, "speed must be a number or a pair"),
        ({"speed": ([0, 1], [1, -1])}, ValueError, r"speeds must not be negative: speeds\[1\]=-1.0"),
        ({"speed": ([0, 1], [1, 1])}, ValueError, "the speed table covers 1.0 of the curve's length 5.0"),
        ({"speed": ([1, 0], [1, 1])}, ValueError, "times must increase strictly"),
    ],
)
def test_bad_motions_get_one_line_errors(kwargs, error, match):
    with pytest.raises(error, match=match):
        TCBSpline([[0, 0], [3, 4]]).motion(**kwargs)


def test_a_zero_speed_key_beside_a_complex_zero_of_the_speed():
    """Regression (found by the browser's independent quadrature): at a key with τ = 1 the
    speed is exactly zero, q = u²·|R(u)|², and |R|² may have a complex zero pair close to
    the segment (here about 0.36 ± 0.13i) that the speed's real critical points do not
    show. The pieces must respect every zero of the quartic; the first version was 6.6e-7
    off on segment 0."""
    import json

    # the curve as tests/site/test_tcbjs.py's seeded case 48 drew it
    options = json.loads((TESTS / "data" / "arc_complex_zero.json").read_text())
    spline = TCBSpline(options.pop("points"), options.pop("times"), **options)
    _, b, c, d = spline.coefficients
    assert np.all(b[0] == 0)  # the zero-speed key
    table = spline.arc_length(spline.times)
    for i in range(len(b)):
        expected = _mp_segment(None, b[i], c[i], d[i], 1.0)
        got = table[i + 1] - table[i]
        assert abs(mpmath.mpf(float(got)) - expected) <= 1e-13 * expected, i
