"""Properties every TCB spline must have, each derived from the note, on random key frames."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from strategies import C1_RULES, RULE_NAMES, key_frames, left_derivative, parameters

from tcbviz import TCBSpline
from tcbviz.core._tangents import match_speed

OPEN_ENDS = ("natural", "duplicate", "reflect")


def scale(*arrays) -> float:
    return 1.0 + max(float(np.abs(a).max()) for a in arrays)


@given(frames=key_frames(), rule=st.sampled_from(RULE_NAMES), ends=st.sampled_from(OPEN_ENDS), data=st.data())
def test_passes_through_every_key_and_is_continuous(frames, rule, ends, data):
    """Property (eq 1's first two conditions): X(t_i) = P_i and segments join (C⁰)."""
    points, times = frames
    n = len(points)
    spline = TCBSpline(
        points,
        times,
        rule=rule,
        ends=ends,
        tension=data.draw(parameters(n)),
        continuity=data.draw(parameters(n)),
        bias=data.draw(parameters(n)),
    )
    tol = 1e-9 * scale(points, spline.incoming, spline.outgoing) * max(1.0, np.ptp(times))
    np.testing.assert_allclose(spline(times), points, atol=tol)
    for i in range(1, n):
        np.testing.assert_allclose(left_derivative(spline, i, order=0), points[i], atol=tol)


@given(frames=key_frames(min_keys=3), rule=st.sampled_from(C1_RULES), data=st.data())
def test_continuity_zero_is_c1_at_every_key(frames, rule, data):
    """Property (note §4): with γ = 0, eberly, span and barry-goldman are C¹ at every key."""
    points, times = frames
    n = len(points)
    spline = TCBSpline(
        points, times, rule=rule, tension=data.draw(parameters(n)), bias=data.draw(parameters(n))
    )
    tol = 1e-9 * scale(spline.incoming, spline.outgoing)
    for i in range(1, n - 1):
        right = spline.derivative(times[i])
        np.testing.assert_allclose(left_derivative(spline, i), right, atol=tol)
        np.testing.assert_allclose(spline.incoming[i], spline.outgoing[i], atol=tol)


@given(
    frames=key_frames(min_keys=3),
    rule=st.sampled_from(RULE_NAMES),
    ends=st.sampled_from(OPEN_ENDS),
    data=st.data(),
)
def test_match_speed_makes_speed_continuous(frames, rule, ends, data):
    """Property (eqs 12–13): with match_speed the speed is continuous at every key, any γ."""
    points, times = frames
    n = len(points)
    spline = TCBSpline(
        points,
        times,
        rule=rule,
        ends=ends,
        match_speed=True,
        tension=data.draw(parameters(n)),
        continuity=data.draw(parameters(n)),
        bias=data.draw(parameters(n)),
    )
    tol = 1e-9 * scale(spline.incoming, spline.outgoing)
    for i in range(1, n - 1):
        left = np.linalg.norm(left_derivative(spline, i))
        right = np.linalg.norm(spline.derivative(times[i]))
        assert abs(left - right) <= tol


@given(frames=key_frames(min_keys=3, uniform=True), rule=st.sampled_from(RULE_NAMES), data=st.data())
def test_uniform_times_give_equations_6_and_7(frames, rule, data):
    """Hand-derived: on t_i = i every rule is eqs (6)–(7), written out here from the note."""
    points, _ = frames
    n = len(points)
    tau, gamma, beta = (data.draw(parameters(n)) for _ in range(3))
    spline = TCBSpline(points, rule=rule, tension=tau, continuity=gamma, bias=beta)
    for i in range(1, n - 1):
        before, after = points[i] - points[i - 1], points[i + 1] - points[i]
        t, c, b = tau[i], gamma[i], beta[i]
        eq6 = (1 - t) * (1 + c) * (1 - b) / 2 * after + (1 - t) * (1 - c) * (1 + b) / 2 * before
        eq7 = (1 - t) * (1 - c) * (1 - b) / 2 * after + (1 - t) * (1 + c) * (1 + b) / 2 * before
        np.testing.assert_allclose(spline.incoming[i], eq6, atol=1e-12 * scale(points))
        np.testing.assert_allclose(spline.outgoing[i], eq7, atol=1e-12 * scale(points))


@given(frames=key_frames(min_keys=3, uniform=True), rule=st.sampled_from(RULE_NAMES))
def test_default_parameters_are_catmull_rom(frames, rule):
    """Hand-derived (eq 2): τγβ = 0 on uniform times gives T = (P[i+1] − P[i−1]) / 2."""
    points, _ = frames
    spline = TCBSpline(points, rule=rule)
    expected = (points[2:] - points[:-2]) / 2
    np.testing.assert_allclose(spline.incoming[1:-1], expected, atol=1e-12 * scale(points))
    np.testing.assert_allclose(spline.outgoing[1:-1], expected, atol=1e-12 * scale(points))


@given(frames=key_frames(), rule=st.sampled_from(RULE_NAMES), data=st.data())
def test_full_tension_gives_zero_tangents(frames, rule, data):
    """Property (eq 3): τ = 1 zeroes both tangents, whatever γ and β."""
    points, times = frames
    n = len(points)
    spline = TCBSpline(
        points,
        times,
        rule=rule,
        ends="duplicate",
        tension=1.0,
        continuity=data.draw(parameters(n)),
        bias=data.draw(parameters(n)),
    )
    assert not spline.incoming.any()
    assert not spline.outgoing.any()


@given(frames=key_frames(), rule=st.sampled_from(RULE_NAMES), data=st.data())
def test_natural_ends_have_zero_second_derivative(frames, rule, data):
    """Property: "natural" ends make X'' vanish at the first and the last key."""
    points, times = frames
    n = len(points)
    spline = TCBSpline(
        points, times, rule=rule, continuity=data.draw(parameters(n)), match_speed=data.draw(st.booleans())
    )
    second = spline.derivative([times[0], times[-1]], order=2)
    tol = 1e-8 * scale(points) / min(1.0, np.diff(times).min()) ** 2
    np.testing.assert_allclose(second, 0.0, atol=tol)


def test_two_points_with_natural_ends_are_a_straight_segment():
    """Hand-derived: two keys, natural ends: the line at constant velocity."""
    spline = TCBSpline([[0.0, 0.0], [3.0, 6.0]], [1.0, 4.0])
    t = np.linspace(1, 4, 7)
    np.testing.assert_allclose(spline(t), np.outer(t - 1, [1.0, 2.0]), atol=1e-14)
    np.testing.assert_allclose(spline.derivative(t), np.tile([1.0, 2.0], (7, 1)), atol=1e-14)


@given(frames=key_frames(min_keys=2), rule=st.sampled_from(C1_RULES), data=st.data())
def test_closed_loop_is_c1_across_the_seam(frames, rule, data):
    """Property: a closed loop with γ = 0 returns to P[0] with the tangent it left with."""
    points, times = frames
    n = len(points)
    extra = times[-1] + data.draw(st.floats(0.1, 10))
    spline = TCBSpline(
        points,
        np.append(times, extra),
        ends="closed",
        rule=rule,
        tension=data.draw(parameters(n)),
        bias=data.draw(parameters(n)),
    )
    tol = 1e-9 * scale(points, spline.outgoing)
    np.testing.assert_allclose(spline(extra), points[0], atol=tol)
    np.testing.assert_allclose(spline.derivative(extra), spline.derivative(times[0]), atol=tol)


@given(frames=key_frames(), rule=st.sampled_from(RULE_NAMES), ends=st.sampled_from(OPEN_ENDS), data=st.data())
def test_commutes_with_affine_maps(frames, rule, ends, data):
    """Property: the tangents are linear in the points, so X(A p + b) = A X(p) + b."""
    points, times = frames
    n, d = points.shape
    matrix = data.draw(st.lists(st.floats(-3, 3), min_size=d * d, max_size=d * d))
    matrix = np.array(matrix).reshape(d, d)
    shift = np.array(data.draw(st.lists(st.floats(-50, 50), min_size=d, max_size=d)))
    kwargs = dict(
        rule=rule,
        ends=ends,
        tension=data.draw(parameters(n)),
        continuity=data.draw(parameters(n)),
        bias=data.draw(parameters(n)),
    )
    t = np.linspace(times[0], times[-1], 50)
    moved = TCBSpline(points @ matrix.T + shift, times, **kwargs)(t)
    expected = TCBSpline(points, times, **kwargs)(t) @ matrix.T + shift
    tol = 1e-9 * scale(expected, moved) * max(1.0, np.abs(matrix).max())
    np.testing.assert_allclose(moved, expected, atol=tol)


@given(frames=key_frames(min_keys=3), data=st.data())
def test_speed_jump_of_the_kochanek_bartels_rule(frames, data):
    """Hand-derived (note §4): under eqs 8–9, |T^O| / |T^I| = (Δ₋/Δ₊)² at a key with γ = 0."""
    points, times = frames
    n = len(points)
    spline = TCBSpline(
        points,
        times,
        rule="kochanek-bartels",
        tension=data.draw(parameters(n)),
        bias=data.draw(parameters(n)),
    )
    for i in range(1, n - 1):
        len_in = np.linalg.norm(spline.incoming[i])
        len_out = np.linalg.norm(spline.outgoing[i])
        ratio = ((times[i] - times[i - 1]) / (times[i + 1] - times[i])) ** 2
        assert len_out == pytest.approx(ratio * len_in, rel=1e-9, abs=1e-12)


@given(st.data())
def test_match_speed_equalises_lengths_and_keeps_directions(data):
    """Hand-derived (eqs 12–13): equal lengths, directions kept, zero pairs stay zero."""
    rows = data.draw(st.integers(1, 6))
    vec = st.lists(st.floats(-10, 10), min_size=rows * 2, max_size=rows * 2)
    incoming = np.array(data.draw(vec)).reshape(rows, 2)
    outgoing = np.array(data.draw(vec)).reshape(rows, 2)
    v_in, v_out = match_speed(incoming, outgoing)
    np.testing.assert_allclose(np.linalg.norm(v_in, axis=1), np.linalg.norm(v_out, axis=1), atol=1e-12)
    for original, matched in ((incoming, v_in), (outgoing, v_out)):
        cross = original[:, 0] * matched[:, 1] - original[:, 1] * matched[:, 0]
        np.testing.assert_allclose(cross, 0.0, atol=1e-9)
        assert (np.einsum("ij,ij->i", original, matched) >= -1e-12).all()
    zero_in, zero_out = match_speed(np.zeros((1, 3)), np.zeros((1, 3)))
    assert not zero_in.any()
    assert not zero_out.any()


def test_match_speed_is_identity_where_lengths_already_agree():
    """Note §4: both eq (12)–(13) factors are 1 when |T^I| = |T^O| (e.g. γ = 0)."""
    incoming = np.array([[3.0, 4.0]])
    outgoing = np.array([[0.0, 5.0]])
    v_in, v_out = match_speed(incoming, outgoing)
    np.testing.assert_array_equal(v_in, incoming)
    np.testing.assert_array_equal(v_out, outgoing)


def test_derivative_at_interior_key_is_the_outgoing_side():
    """The segments are half-open: at t_i the derivative is T^O_i, not T^I_i."""
    spline = TCBSpline([[0, 0], [1, 1], [2, 0], [3, 1]], continuity=0.8)
    np.testing.assert_allclose(spline.derivative(1.0), spline.outgoing[1], atol=1e-14)
    np.testing.assert_allclose(spline.derivative(3.0), spline.incoming[3], atol=1e-14)
    assert not np.allclose(spline.incoming[1], spline.outgoing[1])


def test_explicit_end_tangents_are_used_as_given():
    """Given end tangents enter eq (1) unchanged, even with match_speed."""
    start, end = np.array([2.0, -1.0]), np.array([0.5, 0.5])
    spline = TCBSpline(
        [[0, 0], [1, 2], [3, 1]], [0, 2, 3], ends=(start, end), match_speed=True, continuity=0.5
    )
    np.testing.assert_allclose(spline.derivative(0.0), start, atol=1e-14)
    np.testing.assert_allclose(spline.derivative(3.0), end, atol=1e-14)


def test_shapes_of_evaluation():
    """Output shape is t.shape + (d,) for 0-d, 1-d and 2-d t and every derivative order."""
    spline = TCBSpline(np.arange(12.0).reshape(4, 3) ** 2)
    for t in (1.5, np.linspace(0, 3, 5), np.full((2, 3), 0.5), np.array([])):
        for order in range(4):
            assert spline.derivative(t, order).shape == (*np.shape(t), 3)
    np.testing.assert_allclose(spline.derivative(1.2, order=3), 6 * spline.coefficients[3, 1])


def test_result_arrays_are_read_only():
    """The tangents and coefficients are what was evaluated; they cannot be edited."""
    spline = TCBSpline([[0, 0], [1, 1], [2, 0]])
    for array in (
        spline.points,
        spline.times,
        spline.incoming,
        spline.outgoing,
        spline.coefficients,
        spline.tension,
    ):
        with pytest.raises(ValueError, match="read-only"):
            array[0] = 1.0


def test_builds_a_million_keys_vectorised():
    """No Python loop over keys: a million 2-D keys build and evaluate (size, not timing)."""
    rng = np.random.default_rng(0)
    points = rng.normal(size=(1_000_000, 2))
    spline = TCBSpline(
        points, np.cumsum(rng.uniform(0.5, 1.5, 1_000_000)), tension=0.2, rule="span", match_speed=True
    )
    assert spline.coefficients.shape == (4, 999_999, 2)
    np.testing.assert_allclose(spline(spline.times[::1000]), points[::1000], atol=1e-9)


@given(
    frames=key_frames(min_keys=3),
    rule=st.sampled_from(RULE_NAMES),
    ends=st.sampled_from(["duplicate", "reflect"]),
    data=st.data(),
)
def test_match_speed_matches_end_keys_with_phantom_neighbours(frames, rule, ends, data):
    """Issue spec: under duplicate/reflect an end key's pair is matched like any other key."""
    points, times = frames
    n = len(points)
    spline = TCBSpline(
        points, times, rule=rule, ends=ends, match_speed=True, continuity=data.draw(parameters(n))
    )
    for i in (0, n - 1):
        assert np.linalg.norm(spline.incoming[i]) == pytest.approx(
            np.linalg.norm(spline.outgoing[i]), rel=1e-9, abs=1e-9
        )


def test_natural_end_uses_the_already_matched_neighbour():
    """Issue spec: natural end tangents come from the neighbour's tangent after eqs 12–13."""
    from tcbviz.core._ends import natural_start

    points = np.array([[0.0, 0.0], [1.0, 2.0], [3.0, 1.0], [4.0, 3.0]])
    times = np.array([0.0, 1.0, 3.0, 4.0])
    spline = TCBSpline(points, times, continuity=[0, 0.7, 0, 0], match_speed=True)
    assert np.linalg.norm(spline.incoming[1]) == pytest.approx(np.linalg.norm(spline.outgoing[1]))
    expected = natural_start(points[0], points[1], 1.0, spline.incoming[1])
    np.testing.assert_allclose(spline.outgoing[0], expected, atol=1e-14)
    unmatched = TCBSpline(points, times, continuity=[0, 0.7, 0, 0])
    assert not np.allclose(unmatched.outgoing[0], spline.outgoing[0])
