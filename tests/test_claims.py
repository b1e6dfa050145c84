"""Claims the docs make, each backed here by a named oracle.

- VTK: the configuration that reproduces vtkKochanekSpline on the whole curve, ends included.
- Hand-derived: which motions each rule reproduces (x = t, x = t², x = t³) at uneven times.
- Algebra: continuity acts as +bias on the segment leaving a key and as -bias on the one
  arriving; tension 1 is C¹ but not G¹; collinear keys stay C¹ for any continuity.
- Hand-derived: the two readings of the note's eqs (8)-(9).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from test_oracles import vtk_span

from tcbviz import TCBSpline
from tcbviz.ends import neighbours
from tcbviz.figures._draw import RED_KEY, at_red_key, note_spline
from tcbviz.tangents import RULES, tcb_weights, unadjusted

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


def test_vtk_default_end_constraint_is_not_any_of_our_phantom_ends():
    """VTK's default (constraint 1, slope 0 per unit of segment parameter) is none of
    duplicate or reflect: the first segment differs (the quick start used to say otherwise)."""
    import vtk

    points = np.array([[0.0], [1.0], [3.0], [4.0]])
    times = np.array([0.0, 1.0, 3.0, 4.0])
    curve = vtk.vtkKochanekSpline()
    for time, value in zip(times, points[:, 0]):
        curve.AddPoint(float(time), float(value))
    curve.Compute()
    t = np.linspace(0, 1, 11)
    expected = np.array([curve.Evaluate(float(x)) for x in t])
    for ends in ("reflect", "duplicate"):
        ours = TCBSpline(points, times, rule="span", ends=ends)(t)[:, 0]
        assert np.abs(ours - expected).max() > 0.05, ends


def _interior_tangent_errors(rule, motion, velocity):
    points = motion(TIMES)[:, None]
    if rule == "unadjusted":
        around = neighbours(points, TIMES, "natural")
        zeros = np.zeros(len(TIMES))
        incoming, outgoing = unadjusted(*around, tcb_weights(zeros, zeros, zeros))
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


@given(gamma=st.floats(-1, 1), scale=st.floats(0.1, 10))
def test_collinear_keys_stay_c1_for_any_continuity(gamma, scale):
    """Where both chords point the same way (and the steps are uniform), reweighting them
    changes nothing: Tᴵ = Tᴼ for every γ, so "a corner at every γ ≠ 0" needs a bend."""
    points = np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [3.0, 3.0]]) * scale
    spline = TCBSpline(points, continuity=gamma)
    np.testing.assert_allclose(spline.incoming[1:-1], spline.outgoing[1:-1], atol=1e-12)


def test_the_two_readings_of_equations_8_and_9():
    """Hand-derived, at γ = 0 and keys of the nonuniform-rules figure (steps 1, 3, 1, 2):
    read as time derivatives (the note's convention), eqs (8)-(9) give |Tᴼ|/|Tᴵ| = N-/N+ =
    Δ-/Δ+ = 1/3, 3, 1/2 at t = 1, 4, 5; read per unit of local parameter (rule
    "kochanek-bartels"), the speeds jump by (Δ-/Δ+)² = 1/9, 9, 1/4. An unadjusted spline
    read per segment already jumps by Δ-/Δ+, which eqs (8)-(9) square and span removes."""
    from tcbviz.figures.nonuniform import KEYS
    from tcbviz.figures.nonuniform import TIMES as FIGURE_TIMES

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
