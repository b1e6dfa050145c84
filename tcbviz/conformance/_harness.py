"""Run an implementation of TCB splines against the conformance vectors.

An implementation is a function that takes one case's inputs (:class:`CaseInputs`) and
returns a :class:`Built` curve: its tangents, if the tool exposes them, and a way to
evaluate one segment's cubic at a time and derivative order. It raises
:class:`~tcbviz.conformance.NotApplicable` for cases the tool cannot express
(per-key dials in VTK, say).

>>> from tcbviz.conformance._harness import run, tcbviz_implementation
>>> report = run(tcbviz_implementation)
>>> report.failed
[]
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from tcbviz.conformance import _vectors as _vectors

FloatArray = NDArray[np.float64]
QUANTITIES = ("position", "velocity", "acceleration")


class NotApplicable(Exception):
    """The implementation cannot express this case (the message says why)."""


def _float(pair: Sequence[str]) -> float:
    value = float(pair[0])
    if value.hex() != pair[1] and float.fromhex(pair[1]) != value:  # the two forms must agree
        raise ValueError(f"the decimal {pair[0]!r} and the hex {pair[1]!r} are different float64s")
    return value


def _array(rows: Any) -> FloatArray:
    if rows and isinstance(rows[0][0], list):
        return np.array([[_float(x) for x in row] for row in rows])
    return np.array([_float(x) for x in rows])


@dataclass(frozen=True)
class CaseInputs:
    """One case's inputs as float64 arrays, with the case's own record in ``record``."""

    id: str
    points: FloatArray
    times: FloatArray
    tension: FloatArray
    continuity: FloatArray
    bias: FloatArray
    rule: str
    ends: str
    match_speed: bool
    end_tangents: tuple[FloatArray, FloatArray] | None
    record: dict[str, Any] = field(repr=False)

    @classmethod
    def from_record(cls, record: dict[str, Any]) -> CaseInputs:
        given = record["end_tangents"]
        return cls(
            id=record["id"],
            points=_array(record["points"]),
            times=_array(record["times"]),
            tension=_array(record["tension"]),
            continuity=_array(record["continuity"]),
            bias=_array(record["bias"]),
            rule=record["rule"],
            ends=record["ends"],
            match_speed=bool(record["match_speed"]),
            end_tangents=None if given is None else (_array(given[0]), _array(given[1])),
            record=record,
        )

    @property
    def global_dials(self) -> bool:
        """Whether every key has the same τ, γ and β (all a VTK spline can hold)."""
        return all(bool(np.all(v == v[0])) for v in (self.tension, self.continuity, self.bias))


class Built(Protocol):
    """What an implementation returns for one case."""

    def tangents(self) -> tuple[FloatArray, FloatArray] | None:
        """Incoming and outgoing tangents, shape (n, d) each, in dX/dt; None if not exposed."""

    def evaluate(self, segment: int, t: float, order: int) -> FloatArray | None:
        """Derivative ``order`` (0–2) of ``segment``'s cubic at ``t``; None if not available."""


Implementation = Callable[[CaseInputs], Built]


@dataclass
class CaseResult:
    """How one case went: ``status`` is ``"pass"``, ``"fail"`` or ``"n/a"``."""

    id: str
    status: str
    rules: list[str]
    worst: float = 0.0  # the largest |got - expected| over the tolerance, 1 is the limit
    message: str = ""
    compared: int = 0


@dataclass
class Report:
    """Every case's result, and what the pattern of passes says about the implementation."""

    results: list[CaseResult]

    @property
    def passed(self) -> list[str]:
        """The ids of the cases that passed."""
        return [r.id for r in self.results if r.status == "pass"]

    @property
    def failed(self) -> list[str]:
        """The ids of the cases that failed."""
        return [r.id for r in self.results if r.status == "fail"]

    @property
    def not_applicable(self) -> list[str]:
        """The ids of the cases the implementation declared it cannot express."""
        return [r.id for r in self.results if r.status == "n/a"]

    def by_rule(self) -> dict[str, tuple[int, int, int, int]]:
        """Per rule: (own cases passed, own cases, other cases failed, other cases).

        A case is a rule's own when that rule reproduces its outputs (its ``rules``). A tool
        that implements one rule passes all its own cases and fails all the others.
        """
        applicable = [r for r in self.results if r.status != "n/a"]
        table = {}
        for rule in dict.fromkeys(rule for r in self.results for rule in r.rules):
            own = [r for r in applicable if rule in r.rules]
            other = [r for r in applicable if rule not in r.rules]
            table[rule] = (
                sum(r.status == "pass" for r in own),
                len(own),
                sum(r.status == "fail" for r in other),
                len(other),
            )
        return table

    def best_rule(self) -> str | None:
        """The rule whose own cases pass and other cases fail most often (None: no cases)."""
        table = self.by_rule()
        if not any(own for _, own, _, _ in table.values()):
            return None
        return max(table, key=lambda rule: table[rule][0] + table[rule][2])

    def summary(self) -> str:
        """The counts, the fit of each rule, and every failing case with what differed."""
        lines = [
            f"{len(self.passed)} passed, {len(self.failed)} failed, "
            f"{len(self.not_applicable)} not applicable, of {len(self.results)} cases"
        ]
        worst = max((r.worst for r in self.results if r.status == "pass"), default=0.0)
        lines.append(f"largest error of a passing case: {worst:.3g} of the tolerance")
        best = self.best_rule()
        if self.failed and best is not None:
            lines.append("by rule (its own cases passed; the other cases failed):")
            for rule, (passed, own, failed, other) in self.by_rule().items():
                mark = "  <- the best fit" if rule == best else ""
                lines.append(f"  {rule:<17} {passed}/{own} passed; {failed}/{other} failed{mark}")
        failing = [r for r in self.results if r.status == "fail"]
        if best is not None:
            failing.sort(key=lambda r: best not in r.rules)  # the surprising failures first
        for result in failing:
            lines.append(f"FAIL {result.id}: {result.message}")
        return "\n".join(lines)


def _compare(got: Any, expected: list[Any] | None, scale: float, rtol: float, what: str) -> tuple[float, str]:
    if expected is None:
        return 0.0, ""
    want = _array(expected)
    if got is None:
        return 0.0, ""
    got = np.asarray(got, dtype=np.float64).reshape(-1)
    if got.shape != want.shape:
        return np.inf, f"{what}: got {got.size} coordinates, expected {want.size}"
    limit = rtol * scale
    if limit == 0.0:  # a zero scale: only the exact value passes
        ratio = 0.0 if np.array_equal(got, want) else np.inf
    else:
        with np.errstate(invalid="ignore", over="ignore"):
            error = np.abs(got - want)
        ratio = float(np.max(np.where(np.isfinite(error), error / limit, np.inf)))
    if ratio > 1.0:
        return ratio, f"{what}: got {got.tolist()}, expected {want.tolist()} (error {ratio:.3g} × tolerance)"
    return ratio, ""


def run_case(implementation: Implementation, record: dict[str, Any], rtol: dict[str, float]) -> CaseResult:
    """Run one case; see :func:`run`."""
    inputs = CaseInputs.from_record(record)
    result = CaseResult(record["id"], "pass", list(record["rules"]))
    try:
        built = implementation(inputs)
    except NotApplicable as exc:
        result.status, result.message = "n/a", str(exc)
        return result
    except Exception as exc:  # an implementation that refuses a valid case fails it
        result.status, result.message = "fail", f"raised {type(exc).__name__}: {exc}"
        return result
    checks: list[tuple[Any, Any, float, float, str]] = []
    tangents = built.tangents()
    if tangents is not None:
        incoming, outgoing = (np.asarray(x, dtype=np.float64) for x in tangents)
        for key in record["keys"]:
            i, scale = key["index"], _float(key["scale"])
            for side, values in (("incoming", incoming), ("outgoing", outgoing)):
                what = f"{side} tangent of key {i}"
                checks.append((values[i], key[side], scale, rtol["tangent"], what))
    times = inputs.times
    for sample in record["samples"]:
        segment, t = sample["segment"], _float(sample["t"])
        delta = times[segment + 1] - times[segment]
        scale = _float(record["segments"][segment]["scale"])
        for order, name in enumerate(QUANTITIES):
            got = built.evaluate(segment, t, order)
            where = f"{name} of segment {segment} at t={t!r} ({sample['where']})"
            checks.append((got, sample[name], scale / delta**order, rtol[name], where))
    for got, expected, scale, tolerance, what in checks:
        ratio, message = _compare(got, expected, scale, tolerance, what)
        if got is not None and expected is not None:
            result.compared += 1
        result.worst = max(result.worst, ratio)
        if message and result.status == "pass":
            result.status, result.message = "fail", message
    if result.compared == 0:
        result.status, result.message = "n/a", "the implementation compared no quantity"
    return result


def run(implementation: Implementation, document: dict[str, Any] | None = None) -> Report:
    """Run ``implementation`` on every case of the vectors (default: the shipped file).

    Parameters
    ----------
    implementation : callable
        ``implementation(inputs: CaseInputs) -> Built``; raises
        :class:`~tcbviz.conformance.NotApplicable` for a case it cannot express. Any
        other exception fails the case.
    document : dict, optional
        The vectors, as :func:`tcbviz.conformance.load` returns them.

    Returns
    -------
    Report
    """
    document = _vectors.load() if document is None else document
    rtol = {name: _float(pair) for name, pair in document["tolerance"]["rtol"].items()}
    return Report([run_case(implementation, record, rtol) for record in document["cases"]])


class _TCBvizBuilt:
    def __init__(self, spline: Any) -> None:
        self.spline = spline

    def tangents(self) -> tuple[FloatArray, FloatArray]:
        return self.spline.incoming, self.spline.outgoing

    def evaluate(self, segment: int, t: float, order: int) -> FloatArray:
        spline = self.spline
        last = len(spline.times) - 2
        if segment < last and t == spline.times[segment + 1]:  # the left limit at a key
            A, B, C, D = spline.coefficients[:, segment]
            delta = spline.times[segment + 1] - spline.times[segment]
            return [A + B + C + D, (B + 2 * C + 3 * D) / delta, (2 * C + 6 * D) / delta**2][order]
        return spline.derivative(t, order)


def tcbviz_implementation(inputs: CaseInputs) -> Built:
    """tcbviz's own :class:`~tcbviz.TCBSpline`, as the harness runs it."""
    from tcbviz import TCBSpline

    ends: Any = inputs.end_tangents if inputs.ends == "tangents" else inputs.ends
    spline = TCBSpline(
        inputs.points,
        inputs.times,
        tension=inputs.tension,
        continuity=inputs.continuity,
        bias=inputs.bias,
        rule=inputs.rule,
        match_speed=inputs.match_speed,
        ends=ends,
    )
    return _TCBvizBuilt(spline)
