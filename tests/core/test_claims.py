"""Claims the docs make, each backed here by a named oracle.

- VTK: the configuration that reproduces vtkKochanekSpline on the whole curve, ends included.
- Hand-derived: which motions each rule reproduces (x = t, x = t², x = t³) at uneven times.
- Algebra: continuity acts as +bias on the segment leaving a key and as -bias on the one
  arriving; tension 1 is C¹ but not G¹; the two tangents differ by (1−τ)γ[(1−β)c₊ − (1+β)c₋],
  so only equal chords stay C¹ for any continuity, and full bias keeps any continuity G¹.
- Hand-derived: the two readings of the note's eqs (8)-(9).
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from test_oracles import vtk_span

from tcbviz import TCBSpline
from tcbviz.core._ends import neighbours
from tcbviz.core._tangents import RULES, tcb_weights, unadjusted
from tcbviz.figures._draw import RED_KEY, at_red_key, note_spline

TIMES = np.array([0.0, 1.0, 4.0, 5.0, 7.0, 7.5])


def vtk_natural(points, times, tension, continuity, bias, t):
    """Oracle: vtkKochanekSpline per coordinate, end constraint 2 (second derivative) = 0."""
    return vtk_span(points, times, tension, continuity, bias, t, constraint=2)


@given(
    seed=st.integers(0, 2**32 - 1),
    tension=st.floats(-1, 1),
    continuity=st.floats(-1, 1),
    bias=st.floats(-1, 1),
)
def test_span_with_natural_ends_is_vtk_with_end_constraint_2(seed, tension, continuity, bias):
    """Oracle VTK: rule="span", ends="natural" (no speed matching) is vtkKochanekSpline with
    LeftConstraint = RightConstraint = 2 and values 0, on every segment, the ends included."""
    rng = np.random.default_rng(seed)
    points = rng.normal(size=(6, 2)) * 10
    times = np.concatenate([[0.0], np.cumsum(rng.uniform(0.2, 3.0, 5))])
    ours = TCBSpline(
        points, times, rule="span", ends="natural", tension=tension, continuity=continuity, bias=bias
    )
    t = np.linspace(times[0], times[-1], 97)
    expected = vtk_natural(points, times, tension, continuity, bias, t)
    np.testing.assert_allclose(ours(t), expected, atol=1e-11 * (1 + np.abs(expected).max()))


@given(
    seed=st.integers(0, 2**32 - 1),
    tension=st.floats(-1, 1),
    continuity=st.floats(-1, 1),
    bias=st.floats(-1, 1),
    slopes=st.tuples(st.floats(-5, 5), st.floats(-5, 5)),
)
def test_vtk_default_end_constraint_is_given_end_tangents(seed, tension, continuity, bias, slopes):
    """Oracle VTK: its default end constraint 1 (vtkSpline.cxx: LeftConstraint =
    1, LeftValue = 0.0) is ends=(zeros, zeros) with rule="span"; a nonzero VTK slope v is per
    unit of segment parameter, which is the time tangent v/Δ₀ at the start, v/Δ at the end."""
    import vtk

    rng = np.random.default_rng(seed)
    points = rng.normal(size=(5, 1)) * 10
    times = np.concatenate([[0.0], np.cumsum(rng.uniform(0.2, 3.0, 4))])
    t = np.linspace(times[0], times[-1], 61)
    for left, right in ((0.0, 0.0), slopes):
        curve = vtk.vtkKochanekSpline()
        curve.SetDefaultTension(tension)
        curve.SetDefaultContinuity(continuity)
        curve.SetDefaultBias(bias)
        curve.SetLeftValue(left)  # constraint 1 is the default: a given slope
        curve.SetRightValue(right)
        for time, value in zip(times, points[:, 0]):
            curve.AddPoint(float(time), float(value))
        curve.Compute()
        expected = np.array([curve.Evaluate(float(x)) for x in t])
        steps = np.diff(times)
        ends = ([left / steps[0]], [right / steps[-1]])
        ours = TCBSpline(
            points, times, rule="span", ends=ends, tension=tension, continuity=continuity, bias=bias
        )
        np.testing.assert_allclose(ours(t)[:, 0], expected, atol=1e-11 * (1 + np.abs(expected).max()))


def _interior_tangent_errors(rule, motion, velocity):
    points = motion(TIMES)[:, None]
    if rule == "unadjusted":
        around = neighbours(points, TIMES, "natural")
        zeros = np.zeros(len(TIMES))
        incoming, outgoing = unadjusted(around, tcb_weights(zeros, zeros, zeros))
    else:
        spline = TCBSpline(points, TIMES, rule=rule)
        incoming, outgoing = spline.incoming, spline.outgoing
    truth = velocity(TIMES)[:, None]
    return max(np.abs(incoming[1:-1] - truth[1:-1]).max(), np.abs(outgoing[1:-1] - truth[1:-1]).max())


MOTIONS = {
    "x = t": (lambda t: t, lambda t: np.ones_like(t)),
    "x = t²": (lambda t: t**2, lambda t: 2 * t),
    "x = t³": (lambda t: t**3, lambda t: 3 * t**2),
}
#: Hand-derived: with v± the one-sided chord slopes, x = t² gives v- = 2t - Δ-, v+ = 2t + Δ+;
#: eberly's mean is off by (Δ+ - Δ-)/2, span's by Δ+ - Δ-; barry-goldman's Δ-weighted mean is
#: exact (the parabola through three keys is x = t² itself). Exact means to 1e-12 here.
EXACT = {
    "eberly": {"x = t"},
    "span": {"x = t"},
    "barry-goldman": {"x = t", "x = t²"},
    "kochanek-bartels": set(),
    "unadjusted": set(),
}


@pytest.mark.parametrize("rule", [*RULES, "unadjusted"])
@pytest.mark.parametrize("motion", list(MOTIONS))
def test_which_motions_each_rule_reproduces(rule, motion):
    error = _interior_tangent_errors(rule, *MOTIONS[motion])
    assert (error < 1e-12) == (motion in EXACT[rule]), error


def test_the_quadratic_errors_by_hand():
    deltas = np.diff(TIMES)
    worst = np.abs(deltas[1:] - deltas[:-1]).max()  # max over interior keys of |Δ+ - Δ-|
    assert _interior_tangent_errors("eberly", *MOTIONS["x = t²"]) == pytest.approx(worst / 2)
    assert _interior_tangent_errors("span", *MOTIONS["x = t²"]) == pytest.approx(worst)


@given(gamma=st.floats(-1, 1), tension=st.floats(-1, 1))
def test_continuity_acts_as_plus_bias_leaving_and_minus_bias_arriving(gamma, tension):
    """Algebra of eqs (6)-(7): with β = 0, a = (1-τ)(1+γ), b = (1-τ)(1-γ) are the outgoing
    weights of bias β = γ; c = (1-τ)(1-γ), d = (1-τ)(1+γ) the incoming weights of β = -γ."""
    tau = at_red_key("tension", tension)
    with_gamma = note_spline(**at_red_key("continuity", gamma), **tau)
    as_bias = note_spline(**at_red_key("bias", gamma), **tau)
    as_minus_bias = note_spline(**at_red_key("bias", -gamma), **tau)
    np.testing.assert_allclose(with_gamma.outgoing[RED_KEY], as_bias.outgoing[RED_KEY], atol=1e-12)
    np.testing.assert_allclose(with_gamma.incoming[RED_KEY], as_minus_bias.incoming[RED_KEY], atol=1e-12)
    t = np.linspace(3, 4, 21)  # the whole segment leaving the red key is the same curve
    np.testing.assert_allclose(with_gamma(t), as_bias(t), atol=1e-9)


def test_full_tension_is_c1_but_not_g1():
    """At τ = 1 both tangents vanish (C¹), yet the direction of travel turns by 83.7° at
    the red key of the note's configuration: near the key the motion follows the
    one-sided accelerations, leaving along +a and arriving along -a."""
    spline = note_spline(**at_red_key("tension", 1.0))
    assert not spline.incoming[RED_KEY].any() and not spline.outgoing[RED_KEY].any()
    eps = 1e-6
    arriving = spline(3.0) - spline(3.0 - eps)
    leaving = spline(3.0 + eps) - spline(3.0)
    cos = arriving @ leaving / np.linalg.norm(arriving) / np.linalg.norm(leaving)
    assert np.degrees(np.arccos(cos)) == pytest.approx(83.7, abs=0.05)


@given(
    gamma=st.floats(-1, 1),
    tension=st.floats(-1, 1),
    bias=st.floats(-1, 1),
    seed=st.integers(0, 2**32 - 1),
)
def test_the_tangents_differ_by_the_continuity_bracket(gamma, tension, bias, seed):
    """Algebra from eqs (6)-(7) (checked in sympy):
    Tᴵ − Tᴼ = (1−τ)γ[(1−β)c₊ − (1+β)c₋], so they agree for every γ only where
    (1−β)c₊ = (1+β)c₋ (with no bias: equal chords), not wherever the chords are parallel."""
    points = np.random.default_rng(seed).normal(size=(3, 2)) * 10
    spline = TCBSpline(points, tension=tension, continuity=gamma, bias=bias)
    c_prev, c_next = points[1] - points[0], points[2] - points[1]
    expected = (1 - tension) * gamma * ((1 - bias) * c_next - (1 + bias) * c_prev)
    np.testing.assert_allclose(spline.incoming[1] - spline.outgoing[1], expected, atol=1e-9)


def test_only_equal_chords_keep_any_continuity_c1():
    """Equal chords: Tᴵ = Tᴼ for every γ. Parallel chords of other lengths: the same
    direction, other lengths (G¹, a speed jump); antiparallel chords: opposite tangents."""
    equal = TCBSpline([[0, 0], [1, 1], [2, 2], [3, 3]], continuity=0.5)
    np.testing.assert_allclose(equal.incoming[1], equal.outgoing[1])
    unequal = TCBSpline([[0, 0], [1, 1], [3, 3], [4, 4]], continuity=0.5)
    np.testing.assert_allclose(unequal.incoming[1], [1.75, 1.75])  # the continuity page's numbers
    np.testing.assert_allclose(unequal.outgoing[1], [1.25, 1.25])
    back = TCBSpline([[0, 0], [2, 0], [1, 0]], continuity=0.5)
    assert back.incoming[1][0] * back.outgoing[1][0] < 0  # opposite directions


@given(gamma=st.floats(-0.999, 0.999).filter(lambda g: abs(g) > 1e-3), tension=st.floats(-1, 0.99))
def test_full_bias_keeps_the_curve_g1_at_any_continuity(gamma, tension):
    """cb − ad = −4γ(1−τ)²(1−β²) = 0 at |β| = 1: both tangents lie along one chord, so the
     curve is G¹ (not C¹) at a bend for every |γ| < 1 (at |γ| = 1 one of them is zero)
    . The note's keys, γ = 0.5, β = 1:
     Tᴵ = (0, 85), Tᴼ = (0, 255)."""
    for bias in (1.0, -1.0):
        spline = note_spline(continuity=gamma, bias=bias, tension=tension)
        t_in, t_out = spline.incoming[RED_KEY], spline.outgoing[RED_KEY]
        assert abs(t_in[0] * t_out[1] - t_in[1] * t_out[0]) <= 1e-9 * (
            np.abs(t_in).max() * np.abs(t_out).max()
        )
        assert t_in @ t_out > 0  # the same direction, not opposite
    spline = note_spline(continuity=0.5, bias=1.0)
    np.testing.assert_allclose(spline.incoming[RED_KEY], [0, 85])
    np.testing.assert_allclose(spline.outgoing[RED_KEY], [0, 255])
    w = tcb_weights(np.array([0.3]), np.array([0.5]), np.array([0.2]))
    a, b, c, d = (float(getattr(w, k)[0, 0]) for k in "abcd")
    assert c * b - a * d == pytest.approx(-4 * 0.5 * (1 - 0.3) ** 2 * (1 - 0.2**2))


def test_a_zero_tangent_is_c1_and_says_nothing_about_direction():
    """Tension below 1 keeps the curve C¹, and G¹ only where the tangent is nonzero: keys
    (0,0), (1,1), (0,0) have a zero Catmull–Rom tangent at τ = 0, and the path turns back
    there."""
    spline = TCBSpline([[0, 0], [1, 1], [0, 0]], ends="duplicate")
    np.testing.assert_allclose(spline.incoming[1], [0, 0])
    before, after = spline(1.0) - spline(0.999), spline(1.001) - spline(1.0)
    assert before @ after < 0  # it comes back the way it came


def test_the_two_readings_of_equations_8_and_9():
    """Hand-derived, at γ = 0 and keys of the nonuniform-rules figure (steps 1, 3, 1, 2):
    read as time derivatives (the note's convention), eqs (8)-(9) give |Tᴼ|/|Tᴵ| = N-/N+ =
    Δ-/Δ+ = 1/3, 3, 1/2 at t = 1, 4, 5; read per unit of local parameter (rule
    "kochanek-bartels"), the speeds jump by (Δ-/Δ+)² = 1/9, 9, 1/4. An unadjusted spline
    read per segment already jumps by Δ-/Δ+, which eqs (8)-(9) square and span removes."""
    from tcbviz.figures._nonuniform import KEYS
    from tcbviz.figures._nonuniform import TIMES as FIGURE_TIMES

    points, times = np.array(KEYS), np.array(FIGURE_TIMES)
    steps = np.diff(times)
    d_prev, d_next = steps[:-1], steps[1:]
    np.testing.assert_allclose(d_prev / d_next, [1 / 3, 3, 1 / 2])
    chords = np.diff(points, axis=0)
    bracket = 0.5 * (chords[:-1] + chords[1:])  # eqs (6)-(7) at τγβ = 0
    time_in = (2 * d_next / (d_prev + d_next))[:, None] * bracket  # eq (8), N ∝ Δ
    time_out = (2 * d_prev / (d_prev + d_next))[:, None] * bracket  # eq (9)
    ratio = np.linalg.norm(time_out, axis=1) / np.linalg.norm(time_in, axis=1)
    np.testing.assert_allclose(ratio, d_prev / d_next)
    spline = TCBSpline(points, times, rule="kochanek-bartels")
    speed = np.linalg.norm(spline.outgoing[1:-1], axis=1) / np.linalg.norm(spline.incoming[1:-1], axis=1)
    np.testing.assert_allclose(speed, (d_prev / d_next) ** 2)
    # per segment, an unadjusted tangent is divided by the length of the segment it is used on
    np.testing.assert_allclose((1 / d_next) / (1 / d_prev), d_prev / d_next)


def test_barry_goldman_misses_a_parabola_only_on_the_natural_end_segments():
    """Hand-derived numbers the uneven-times page gives: x = t² at keys
    0, 1, 4, 5, 7, 7.5 is exact on the interior segments and off by 2/27 ≈ 0.074 on the first
    and 1/54 ≈ 0.019 on the last, where the natural end forces zero curvature."""
    spline = TCBSpline((TIMES**2)[:, None], TIMES, rule="barry-goldman")
    errors = []
    for a, b in itertools.pairwise(TIMES):
        t = np.linspace(a, b, 20001)
        errors.append(np.abs(spline(t)[:, 0] - t**2).max())
    assert max(errors[1:-1]) < 1e-12
    assert errors[0] == pytest.approx(2 / 27, rel=1e-6) and errors[-1] == pytest.approx(1 / 54, rel=1e-6)
