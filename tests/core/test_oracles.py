"""TCBSpline against implementations no one here wrote: scipy, VTK and the splines package."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.interpolate import CubicHermiteSpline, PPoly
from strategies import RULE_NAMES, key_frames, parameters

from tcbviz import TCBSpline


def scipy_from_tangents(spline: TCBSpline) -> PPoly:
    """Oracle: scipy builds each Hermite segment itself from our keys and tangents."""
    times = spline.times
    points = np.vstack([spline.points, spline.points[:1]])[: len(times)]
    arriving = np.vstack([spline.incoming, spline.incoming[:1]])[: len(times)]
    pieces = [
        CubicHermiteSpline(
            times[i : i + 2], points[i : i + 2], np.stack([spline.outgoing[i], arriving[i + 1]])
        ).c
        for i in range(len(times) - 1)
    ]
    return PPoly(np.concatenate(pieces, axis=1), times)


@given(
    frames=key_frames(),
    rule=st.sampled_from(RULE_NAMES),
    ends=st.sampled_from(["natural", "duplicate", "reflect", "closed"]),
    match=st.booleans(),
    data=st.data(),
)
def test_matches_scipy_hermite_segments(frames, rule, ends, match, data):
    """Oracle scipy.CubicHermiteSpline: same curve and derivatives 1–3 to ~1e-12."""
    points, times = frames
    n = len(points)
    if ends == "closed":
        times = np.append(times, times[-1] + 1.0)
    spline = TCBSpline(
        points,
        times,
        rule=rule,
        ends=ends,
        match_speed=match,
        tension=data.draw(parameters(n)),
        continuity=data.draw(parameters(n)),
        bias=data.draw(parameters(n)),
    )
    oracle = scipy_from_tangents(spline)
    t = np.linspace(times[0], times[-1], 97)
    magnitude = 1.0 + np.abs(spline.coefficients).max()
    for order in range(4):
        expected = oracle(t, nu=order)
        tol = 1e-12 * magnitude / np.diff(times).min() ** order
        np.testing.assert_allclose(spline.derivative(t, order), expected, atol=tol, rtol=0)


def test_matches_scipy_cubic_hermite_spline_where_tangents_agree():
    """Oracle scipy.CubicHermiteSpline with one slope per key: γ = 0 gives Tᴵ = Tᴼ."""
    rng = np.random.default_rng(3)
    points = rng.normal(size=(9, 3))
    times = np.cumsum(rng.uniform(0.2, 2.0, 9))
    spline = TCBSpline(points, times, tension=rng.uniform(-1, 1, 9), bias=rng.uniform(-1, 1, 9))
    np.testing.assert_allclose(spline.incoming[1:-1], spline.outgoing[1:-1], atol=1e-13)
    oracle = CubicHermiteSpline(times, points, spline.outgoing)
    t = np.linspace(times[0], times[-1], 301)
    np.testing.assert_allclose(spline(t), oracle(t), atol=1e-12)


def vtk_span(points, times, tension, continuity, bias, t, constraint=None):
    """Oracle: one vtkKochanekSpline per coordinate with one global τ, γ, β; ``constraint``
    sets both of VTK's end constraints with value 0 (VTK's default when None)."""
    # imported here, not at module level, so that collecting the suite stays fast; VTK ships
    # with pyvista's wheel and is a test dependency: a missing VTK fails, it is never skipped
    import vtk

    columns = []
    for k in range(points.shape[1]):
        curve = vtk.vtkKochanekSpline()
        curve.SetDefaultTension(tension)
        curve.SetDefaultContinuity(continuity)
        curve.SetDefaultBias(bias)
        if constraint is not None:
            curve.SetLeftConstraint(constraint)
            curve.SetLeftValue(0.0)
            curve.SetRightConstraint(constraint)
            curve.SetRightValue(0.0)
        for time, value in zip(times, points[:, k]):
            curve.AddPoint(float(time), float(value))
        curve.Compute()
        columns.append([curve.Evaluate(float(x)) for x in t])
    return np.array(columns).T


@given(
    frames=key_frames(min_keys=4),
    tension=st.floats(-1, 1),
    continuity=st.floats(-1, 1),
    bias=st.floats(-1, 1),
)
def test_span_rule_matches_vtk_kochanek_spline(frames, tension, continuity, bias):
    """Oracle VTK vtkKochanekSpline: the span rule on interior segments to ~1e-12."""
    points, times = frames
    spline = TCBSpline(points, times, rule="span", tension=tension, continuity=continuity, bias=bias)
    t = np.linspace(times[1], times[-2], 41)
    expected = vtk_span(points, times, tension, continuity, bias, t)
    np.testing.assert_allclose(spline(t), expected, atol=1e-12 * (1 + np.abs(expected).max()))


def test_vtk_tells_the_rules_apart():
    """The VTK oracle can fail: on non-uniform times only the span rule matches it."""
    points = np.array([[0, 0], [1, 2], [3, 1], [4, 4], [6, 0.0]])
    times = np.array([0, 1, 3.5, 4, 7.0])
    t = np.linspace(1, 4, 31)
    expected = vtk_span(points, times, 0.2, 0.3, -0.4, t)
    errors = {
        rule: np.abs(
            TCBSpline(points, times, rule=rule, tension=0.2, continuity=0.3, bias=-0.4)(t) - expected
        ).max()
        for rule in RULE_NAMES
    }
    assert errors["span"] < 1e-12
    assert min(e for r, e in errors.items() if r != "span") > 1e-3


@given(frames=key_frames(min_keys=3), data=st.data())
def test_barry_goldman_rule_matches_splines_package(frames, data):
    """Oracle splines.KochanekBartels (natural ends): the barry-goldman rule to ~1e-10."""
    import splines  # a test dependency (see vtk_span on why it is imported here)

    points, times = frames
    n = len(points)
    tau, gamma, beta = (data.draw(parameters(n)) for _ in range(3))
    tcb = list(zip(tau[1:-1], gamma[1:-1], beta[1:-1]))
    oracle = splines.KochanekBartels(points, list(times), tcb=tcb, endconditions="natural")
    spline = TCBSpline(points, times, rule="barry-goldman", tension=tau, continuity=gamma, bias=beta)
    t = np.linspace(times[0], times[-1], 53)
    expected = np.asarray(oracle.evaluate(t)).reshape(len(t), -1)
    np.testing.assert_allclose(spline(t), expected, atol=1e-10 * (1 + np.abs(expected).max()))


@pytest.mark.parametrize(
    ("rule", "incoming", "outgoing"),
    [
        ("span", (0.75, 0.0), (0.75, 0.0)),
        ("barry-goldman", (11 / 12, 2 / 3), (11 / 12, 2 / 3)),
        ("eberly", (5 / 6, 1 / 3), (5 / 6, 1 / 3)),
        ("kochanek-bartels", (2.25, 0.0), (0.25, 0.0)),
    ],
)
def test_worked_example_of_the_reference_sheet(rule, incoming, outgoing):
    """Hand-derived (REFERENCE.md §2): P = (0,0), (1,1), (3,0) at t = 0, 1, 4, τγβ = 0."""
    spline = TCBSpline([[0, 0], [1, 1], [3, 0]], [0, 1, 4], rule=rule)
    np.testing.assert_allclose(spline.incoming[1], incoming, atol=1e-15)
    np.testing.assert_allclose(spline.outgoing[1], outgoing, atol=1e-15)


def test_duplicate_and_reflect_ends_by_hand():
    """Hand-derived phantom keys at the first key of P = (0,0), (2,0), (2,2), t = 0, 1, 3."""
    points, times = [[0, 0], [2, 0], [2, 2]], [0, 1, 3]
    # duplicate: P[-1] = P[0] at t = -1: eberly T = ½(0/1 + (2,0)/1) = (1, 0)
    np.testing.assert_allclose(TCBSpline(points, times, ends="duplicate").outgoing[0], [1, 0])
    # reflect: P[-1] = (-2, 0) at t = -1: eberly T = ½((2,0) + (2,0)) = (2, 0)
    np.testing.assert_allclose(TCBSpline(points, times, ends="reflect").outgoing[0], [2, 0])
    # natural: T^O_0 = ½(3 (2,0)/1 − T^I_1), T^I_1 = ½((2,0)/1 + (0,2)/2) = (1, 0.5)
    np.testing.assert_allclose(TCBSpline(points, times).outgoing[0], [2.5, -0.25])
