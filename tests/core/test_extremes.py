"""The evaluator across the whole float range: right answers or clear errors, never silent damage.

Oracle: scale equivariance. A TCB spline is linear in its points, so scaling every point by
a power of two (exact in floating point) must scale every position, tangent and derivative
by the same power of two. Any intermediate that overflows or underflows breaks that.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from tcbviz import RULES, TCBSpline
from tcbviz.core._tangents import lengths, match_speed

POINTS = np.array([[0.0, 0.0], [1.0, 1.0], [3.0, 0.0], [4.0, 2.0], [2.0, 3.0]])
TIMES = [0.0, 1.0, 4.0, 5.0, 7.5]
T = np.linspace(0.0, 7.5, 41)


@pytest.mark.parametrize("rule", list(RULES))
@given(exponent=st.integers(-1000, 1000))
def test_scaling_by_a_power_of_two_scales_the_curve_exactly(rule, exponent):
    """Property: P -> 2**k P maps positions, tangents and derivatives 1-2 by 2**k, for every
    k whose points stay normal floats; with speed matching on (its norm squared its input,
    so 1e-170 gave zero tangents and 1e154 a false overflow)."""
    scale = 2.0**exponent
    kwargs = dict(rule=rule, continuity=0.5, bias=-0.3, match_speed=True)
    ref = TCBSpline(POINTS, TIMES, **kwargs)
    big = TCBSpline(POINTS * scale, TIMES, **kwargs)
    for order in (0, 1, 2):
        expected = ref.derivative(T, order) * scale
        np.testing.assert_allclose(big.derivative(T, order), expected, rtol=1e-14, atol=1e-14 * scale)
    np.testing.assert_allclose(big.outgoing, ref.outgoing * scale, rtol=1e-14, atol=1e-14 * scale)


@pytest.mark.parametrize("magnitude", [1e-170, 1e-300, 1e154, 1e300])
def test_match_speed_at_extreme_magnitudes_by_hand(magnitude):
    """Hand-derived: eqs (12)-(13) on T_in = (3, 4) m, T_out = (0, 1) m give lengths 5m and
    m, so both become 2*5*1/(5+1) m = 5/3 m long: (1, 4/3) m and (0, 5/3) m."""
    incoming = np.array([[3.0, 4.0]]) * magnitude
    outgoing = np.array([[0.0, 1.0]]) * magnitude
    v_in, v_out = match_speed(incoming, outgoing)
    np.testing.assert_allclose(v_in / magnitude, [[1.0, 4.0 / 3.0]], rtol=1e-15)
    np.testing.assert_allclose(v_out / magnitude, [[0.0, 5.0 / 3.0]], rtol=1e-15)
    np.testing.assert_allclose(lengths(incoming) / magnitude, [[5.0]], rtol=1e-15)


def test_match_speed_keeps_a_zero_pair_zero_and_a_one_sided_pair_finite():
    v_in, v_out = match_speed(np.zeros((1, 2)), np.zeros((1, 2)))
    assert not v_in.any() and not v_out.any()
    v_in, v_out = match_speed(np.array([[1e-310, 0.0]]), np.zeros((1, 2)))
    assert np.isfinite(v_in).all() and not v_in.any() and not v_out.any()


def test_chords_that_would_overflow_are_fine_when_the_curve_is_representable():
    """Points at ±3.5e307 have a chord of -7e307, and 3 × chord in eq (1) overflowed (the
    old code refused them); every coefficient is at most 1.75e308 and every position is
    representable, so the curve must build and interpolate."""
    points = np.array([[0.0], [3.5e307], [-3.5e307]])
    spline = TCBSpline(points, [0.0, 4.0, 8.0], ends="duplicate", tension=0.5)
    np.testing.assert_allclose(spline([0.0, 4.0, 8.0]), points, rtol=1e-15)


def test_a_derivative_that_overflows_is_an_error_not_inf():
    """Order 3 on points near 1e307 exceeds float64; the position does not."""
    spline = TCBSpline([[0.0], [1e307], [-1e307], [1e307]])
    assert np.isfinite(spline(np.linspace(0, 3, 31))).all()
    with pytest.raises(ValueError, match=r"the jerk \(order 3\) overflows float64 at t\[2\]=1.0; rescale"):
        spline.derivative(np.linspace(0, 3, 7), 3)
    with pytest.raises(ValueError, match=r"overflows float64 at t=1.0"):
        spline.derivative(1.0, 3)


def test_tiny_time_steps_do_not_overflow_a_representable_power_coefficient():
    """D/Δ³ for Δ = 1e-110 and a chord of 1e-300: 1e30, although 1/Δ³ alone overflows."""
    spline = TCBSpline([[0.0], [1e-300], [2e-300]], [0.0, 1e-110, 2e-110])
    np.testing.assert_allclose(spline([0.0, 1e-110, 2e-110]), [[0.0], [1e-300], [2e-300]], rtol=1e-15)


@pytest.mark.parametrize(
    ("points", "match"),
    [
        ([[10**400, 0], [1, 2]], r"points must fit in float64 .*points\[0, 0\] is an integer of 401 digits"),
        ([[0, Fraction(10**400, 3)], [1, 2]], r"points\[0, 1\] is Fraction"),
    ],
)
def test_numbers_beyond_float64_are_a_value_error(points, match):
    with pytest.raises(ValueError, match=match):
        TCBSpline(points)


def test_times_whose_difference_overflows_are_a_value_error():
    with pytest.raises(ValueError, match=r"times\[1\] - times\[0\] = 1e\+308 - -1e\+308 overflows float64"):
        TCBSpline(POINTS[:2], [-1e308, 1e308])


def test_masked_points_are_refused_not_unmasked():
    """A -999 sentinel behind a mask must not silently become a key."""
    masked = np.ma.masked_equal([[0.0, 0.0], [-999.0, 1.0], [2.0, 2.0]], -999.0)
    with pytest.raises(
        ValueError, match=r"points is a masked array with masked entries, first points\[1, 0\]"
    ):
        TCBSpline(masked)
    times = np.ma.masked_array([0.0, 1.0, 2.0], mask=[False, True, False])
    with pytest.raises(ValueError, match=r"times is a masked array .* first times\[1\]"):
        TCBSpline(POINTS[:3], times)


def test_a_masked_array_with_nothing_masked_is_its_data():
    data = np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 0.0]])
    spline = TCBSpline(np.ma.masked_array(data, mask=False))
    np.testing.assert_array_equal(spline.points, data)


@pytest.mark.parametrize("rule", list(RULES))
@given(exponent=st.integers(-900, 900))
def test_scaling_the_times_by_a_power_of_two_scales_time_exactly(rule, exponent):
    """Property: t -> 2**k t keeps every position and divides the derivative of order ν by
    2**(kν). Steps near 1e300 made D/Δ³ underflow and the curve NaN, silently."""
    scale = 2.0**exponent
    ref = TCBSpline(POINTS, TIMES, rule=rule, tension=0.2)
    scaled = TCBSpline(POINTS, np.asarray(TIMES) * scale, rule=rule, tension=0.2)
    np.testing.assert_allclose(scaled(T * scale), ref(T), rtol=1e-13, atol=1e-13)
    for order in (1, 2):
        if order * abs(exponent) > 1000:  # the true derivative is 2**(-kν): beyond float64
            continue
        got = scaled.derivative(T * scale, order)
        expected = ref.derivative(T, order)
        np.testing.assert_allclose(np.ldexp(got, order * exponent), expected, rtol=1e-12, atol=1e-12)


@given(
    st.lists(st.sampled_from([0.0, 1.0, 3.5, 1e150, 1e300, np.inf, np.nan]), min_size=8 * 3, max_size=8 * 3),
    st.lists(st.sampled_from([1e-300, 0.5, 1.0, 1e150]), min_size=2, max_size=2),
)
def test_derivative_bounds_count_inf_as_the_largest_float_and_nan_as_inf(magnitudes, steps):
    """Oracle: each order's bound as numpy's nan_to_num(bound, nan=inf).max() gives it, with
    the four Horner sums written out by hand; overflowing sums included."""
    from tcbviz.core._hermite_spline import _derivative_bounds

    power = np.array(magnitudes).reshape(4, 2, 3)
    delta = np.array(steps)
    c3, c2, c1, c0 = np.abs(power)
    h = delta[:, None]
    with np.errstate(over="ignore", invalid="ignore"):
        sums = [
            c0 + h * (c1 + h * (c2 + h * c3)),
            c1 + h * (2 * c2 + h * 3 * c3),
            2 * c2 + h * 6 * c3,
            6 * c3,
        ]
    expected = [np.nan_to_num(b, nan=np.inf).max() for b in sums]
    np.testing.assert_array_equal(_derivative_bounds(power, delta), expected)


def _outcome(make, *args, **options):
    """What ``make(*args, **options)`` gives, or the message of the ValueError it raises."""
    try:
        return make(*args, **options)
    except ValueError as error:
        return str(error)


def test_tangents_first_gives_the_splines_tangents_and_errors_to_the_bit():
    """Oracle: TCBSpline itself, built in one step. The diagnosis reads a variant's tangents
    before its segments; both halves must be the spline's, overflow errors included (points
    near the float limit over long steps have finite tangents but segments that overflow)."""
    import itertools

    from tcbviz.core._spline import tangents_first

    seen = set()
    for size, step, ends, rule, matched in itertools.product(
        [1.0, 1e-300, 1e300, 4e307],
        [1.0, 1e-200, 4.0, 1e200],
        ["natural", "reflect", "closed"],
        RULES,
        [0, 1],
    ):
        points = POINTS * size * np.array([1.0, -1.0])
        times = np.append(TIMES, 9.0) * step if ends == "closed" else np.asarray(TIMES) * step
        options = dict(
            tension=0.3, continuity=-0.4, bias=0.2, rule=rule, match_speed=bool(matched), ends=ends
        )
        whole = _outcome(TCBSpline, points, times, **options)
        first = _outcome(tangents_first, points, times, **options)
        if isinstance(first, str):
            assert whole == first
            seen.add("tangents overflow")
            continue
        incoming, outgoing, build = first
        built = _outcome(build)
        if isinstance(whole, str):
            assert built == whole
            seen.add("segments overflow")
            continue
        assert np.array_equal(incoming, whole.incoming) and np.array_equal(outgoing, whole.outgoing)
        assert np.array_equal(built.coefficients, whole.coefficients)
        assert np.array_equal(built(T * step), whole(T * step))
        seen.add("built")
    assert seen == {"tangents overflow", "segments overflow", "built"}
