"""Other projects' TCB splines, adapted to the conformance harness: VTK and ``splines``.

Each adapter calls only the tool's public API, and says which cases the tool cannot express
(:class:`~tcbviz.conformance.NotApplicable`) rather than bending them. Neither
tool evaluates the limit from the left at a key: for ``splines`` it is taken from the
segment's documented monomial coefficients, for VTK (positions only) at the float just
below the key's time, which moves it by one step of the float grid times the velocity, far
inside the tolerance.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from tcbviz.conformance._harness import CaseInputs, NotApplicable


def _left_of_key(inputs: CaseInputs, segment: int, t: float) -> float:
    """``t``, or the float just below it when it is the end of a segment that is not the last."""
    if segment < len(inputs.times) - 2 and t == inputs.times[segment + 1]:
        return float(np.nextafter(t, -np.inf))
    return t


class _VTKBuilt:
    def __init__(self, inputs: CaseInputs, curves: list[Any]) -> None:
        self.inputs, self.curves = inputs, curves

    def tangents(self) -> None:
        return None  # VTK keeps its tangents inside vtkKochanekSpline

    def evaluate(self, segment: int, t: float, order: int) -> Any:
        if order:
            return None  # vtkSpline.Evaluate gives values only
        x = _left_of_key(self.inputs, segment, t)
        return np.array([curve.Evaluate(x) for curve in self.curves])


def vtk_kochanek_spline(inputs: CaseInputs) -> _VTKBuilt:
    """VTK's ``vtkKochanekSpline``, one per coordinate, with VTK's one τ, γ, β per spline.

    End conditions: ``natural`` is VTK's end constraint 2 with value 0, given tangents are
    constraint 1 with VTK's slope per unit of segment parameter, Δ·dX/dt (tests/core/test_claims.py
    shows both). VTK has no per-key dials here, no speed matching, no phantom-key ends, and
    its closed curves close with a segment of its own choosing: those cases do not apply.
    """
    import vtk

    if not inputs.global_dials:
        raise NotApplicable("vtkKochanekSpline takes one tension, continuity and bias per spline")
    if inputs.match_speed:
        raise NotApplicable("vtkKochanekSpline has no speed matching (eqs 12-13)")
    if inputs.ends not in ("natural", "tangents"):
        raise NotApplicable(f"vtkKochanekSpline has no {inputs.ends!r} end condition")
    steps = np.diff(inputs.times)
    curves = []
    for k in range(inputs.points.shape[1]):
        curve = vtk.vtkKochanekSpline()
        curve.SetDefaultTension(float(inputs.tension[0]))
        curve.SetDefaultContinuity(float(inputs.continuity[0]))
        curve.SetDefaultBias(float(inputs.bias[0]))
        if inputs.ends == "natural":
            curve.SetLeftConstraint(2)
            curve.SetRightConstraint(2)
            curve.SetLeftValue(0.0)
            curve.SetRightValue(0.0)
        else:
            start, stop = inputs.end_tangents  # type: ignore[misc]
            curve.SetLeftConstraint(1)
            curve.SetRightConstraint(1)
            curve.SetLeftValue(float(start[k] * steps[0]))
            curve.SetRightValue(float(stop[k] * steps[-1]))
        for time, value in zip(inputs.times, inputs.points[:, k]):
            curve.AddPoint(float(time), float(value))
        curve.Compute()
        curves.append(curve)
    return _VTKBuilt(inputs, curves)


class _SplinesBuilt:
    def __init__(self, inputs: CaseInputs, spline: Any) -> None:
        self.inputs, self.spline = inputs, spline

    def tangents(self) -> None:
        return None  # the splines package does not expose its tangents

    def evaluate(self, segment: int, t: float, order: int) -> Any:
        spline = self.spline
        if t != _left_of_key(self.inputs, segment, t):
            # the left limit: the segment's documented monomial coefficients (decreasing
            # degree in u = (t - t_i)/Δ, Monomial's ``segments``) at u = 1
            delta = spline.grid[segment + 1] - spline.grid[segment]
            a3, a2, a1, a0 = (np.asarray(c, dtype=np.float64) for c in spline.segments[segment])
            values = (a3 + a2 + a1 + a0, (3 * a3 + 2 * a2 + a1) / delta, (6 * a3 + 2 * a2) / delta**2)
            return values[order].reshape(-1)
        return np.asarray(spline.evaluate(t, order), dtype=np.float64).reshape(-1)


def splines_kochanek_bartels(inputs: CaseInputs) -> _SplinesBuilt:
    """The ``splines`` package's ``KochanekBartels``: τ, γ, β per key, its own tangent rule.

    Its end conditions are ``natural``, ``closed`` and a pair of tangents ("clamped"); it has
    no speed matching and no phantom-key ends. On an open curve it takes dials for the interior
    keys only, so a case whose end keys' dials differ from 0 still applies (they do not enter
    any end condition it has).
    """
    import splines

    if inputs.match_speed:
        raise NotApplicable("splines.KochanekBartels has no speed matching (eqs 12-13)")
    if inputs.ends not in ("natural", "closed", "tangents"):
        raise NotApplicable(f"splines.KochanekBartels has no {inputs.ends!r} end condition")
    dials = np.stack([inputs.tension, inputs.continuity, inputs.bias], axis=1)
    vertices = inputs.points if inputs.points.shape[1] > 1 else inputs.points[:, 0]
    if inputs.ends == "closed":
        ends: Any = "closed"
    elif inputs.ends == "natural":
        ends, dials = "natural", dials[1:-1]
    else:
        start, stop = inputs.end_tangents  # type: ignore[misc]
        # lists: splines compares endconditions with "closed", which an array cannot answer
        ends = [start.tolist() if len(start) > 1 else start[0], stop.tolist() if len(stop) > 1 else stop[0]]
        dials = dials[1:-1]
    if len(dials) == 0:  # two keys: no interior key to take dials
        dials = np.zeros((0, 3))
    spline = splines.KochanekBartels(list(vertices), list(inputs.times), tcb=dials, endconditions=ends)
    return _SplinesBuilt(inputs, spline)


#: The peers by the name ``tcbviz vectors --run`` takes.
PEERS = {"vtk": vtk_kochanek_spline, "splines": splines_kochanek_bartels}
