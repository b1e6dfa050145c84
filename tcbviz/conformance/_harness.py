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

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from tcbviz.conformance import _vectors as _vectors

FloatArray = NDArray[np.float64]
QUANTITIES = ("position", "velocity", "acceleration")
#: The precision profiles: the float64 tolerance of the file, or each case's float32 one.
PRECISIONS = ("float64", "float32")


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


@dataclass(frozen=True)
class Supports:
    """What a tool can express; the vectors' other cases are "not applicable" to it.

    Each field left as None means "everything": ``Supports(rules=("span",), ends=("natural",
    "tangents"), per_key_dials=False, match_speed=False)`` declares VTK's spline.
    """

    rules: tuple[str, ...] | None = None
    ends: tuple[str, ...] | None = None  # "natural", "duplicate", "reflect", "closed", "tangents"
    per_key_dials: bool = True
    match_speed: bool = True

    def __post_init__(self) -> None:
        from tcbviz.core._ends import END_CONDITIONS
        from tcbviz.core._tangents import RULES

        known = {"rules": tuple(RULES), "ends": (*END_CONDITIONS, "tangents")}
        for name, allowed in known.items():
            given = getattr(self, name)
            if given is None:
                continue
            if isinstance(given, str) or not len(given):
                raise ValueError(f"Supports {name} must be a non-empty tuple of names, got {given!r}")
            for index, value in enumerate(given):
                if value not in allowed:
                    raise ValueError(
                        f"Supports {name}[{index}] is {value!r}, not one of {', '.join(allowed)}"
                    )

    def refuses(self, inputs: CaseInputs) -> str:
        """Why the tool cannot express ``inputs`` (empty when it can)."""
        if self.rules is not None and inputs.rule not in self.rules:
            return f"the {inputs.rule} rule is not among the declared rules ({', '.join(self.rules)})"
        if self.ends is not None and inputs.ends not in self.ends:
            return f"{inputs.ends!r} ends are not among the declared ends ({', '.join(self.ends)})"
        if not self.per_key_dials and not inputs.global_dials:
            return "per-key dials are not declared"
        if not self.match_speed and inputs.match_speed:
            return "speed matching (eqs 12-13) is not declared"
        return ""


@dataclass(frozen=True)
class Failure:
    """One quantity of a case outside the tolerance: what, where, and by how much."""

    quantity: str  # "incoming tangent", "outgoing tangent", "position", "velocity", "acceleration"
    place: str  # "key 3" or "segment 2"
    ratio: float  # the error over the tolerance
    message: str


@dataclass
class CaseResult:
    """How one case went: ``status`` is ``"pass"``, ``"fail"`` or ``"n/a"``; ``failures``
    holds every quantity that failed, ``message`` the first of them (or why n/a)."""

    id: str
    status: str
    rules: list[str]
    worst: float = 0.0  # the largest |got - expected| over the tolerance, 1 is the limit
    message: str = ""
    compared: int = 0
    failures: list[Failure] = field(default_factory=list)
    ends: str = ""
    #: What the tool gave at each check, for :meth:`Report.diagnosis` (empty when not run).
    observed: list[tuple] = field(default_factory=list, repr=False)


@dataclass
class Report:
    """Every case's result, and what the pattern of passes says about the implementation."""

    results: list[CaseResult]
    #: The precision profile the cases were judged by (:data:`PRECISIONS`).
    precision: str = "float64"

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

    def _scores(self) -> dict[str, int]:
        """Per rule, its own cases passed plus the other cases failed."""
        return {rule: row[0] + row[2] for rule, row in self.by_rule().items()}

    def best_rule(self) -> str | None:
        """The rule whose own cases pass and other cases fail most often; None when no case of
        any rule passes (nothing fits) or when two rules score the same (a tie names neither)."""
        table = self.by_rule()
        if not any(passed for passed, _, _, _ in table.values()):
            return None
        scores = self._scores()
        best = max(scores, key=lambda rule: scores[rule])
        if sum(score == scores[best] for score in scores.values()) > 1:
            return None
        return best

    def failures_by(self) -> dict[str, dict[str, int]]:
        """Every failure, counted by what it means: the quantity, the key or segment, the
        case's end condition and its rule (a tool with one fault shows it as one big count)."""
        groups: dict[str, dict[str, int]] = {"quantity": {}, "place": {}, "ends": {}, "rule": {}}
        for result in self.results:
            for failure in result.failures:
                for group, value in (("quantity", failure.quantity), ("place", failure.place)):
                    groups[group][value] = groups[group].get(value, 0) + 1
            if result.status == "fail":
                groups["ends"][result.ends] = groups["ends"].get(result.ends, 0) + 1
                for rule in result.rules:
                    groups["rule"][rule] = groups["rule"].get(rule, 0) + 1
        return {name: dict(sorted(counts.items(), key=lambda kv: -kv[1])) for name, counts in groups.items()}

    def summary(self) -> str:
        """The counts, the fit of each rule, the failures grouped by what they mean, and every
        failing case with what differed first and how many quantities did."""
        lines = [
            f"{len(self.passed)} passed, {len(self.failed)} failed, "
            f"{len(self.not_applicable)} not applicable, of {len(self.results)} cases"
            + (f" (the {self.precision} profile)" if self.precision != "float64" else "")
        ]
        worst = max((r.worst for r in self.results if r.status == "pass"), default=0.0)
        lines.append(f"largest error of a passing case: {worst:.3g} of the tolerance")
        best = self.best_rule()
        if self.failed:
            lines.insert(0, self.diagnosis())
            lines.append("by rule (its own cases passed; the other cases failed):")
            for rule, (passed, own, failed, other) in self.by_rule().items():
                mark = "  <- the best fit" if rule == best else ""
                lines.append(f"  {rule:<17} {passed}/{own} passed; {failed}/{other} failed{mark}")
            if best is None:
                lines.append(self._no_best())
            lines.append("failures by what they are (count of failing quantities, or of cases):")
            for group, counts in self.failures_by().items():
                if not counts:
                    continue
                shown = ", ".join(f"{name} {count}" for name, count in list(counts.items())[:6])
                more = f", and {len(counts) - 6} more" if len(counts) > 6 else ""
                lines.append(f"  by {group}: {shown}{more}")
        failing = [r for r in self.results if r.status == "fail"]
        if best is not None:
            failing.sort(key=lambda r: best not in r.rules)  # the surprising failures first
        for result in failing:
            others = len(result.failures) - 1
            lines.append(
                f"FAIL {result.id}: {result.message}" + (f" (and {others} more)" if others > 0 else "")
            )
        return "\n".join(lines)

    def diagnosis(self) -> str:
        """One sentence: the known variant of TCB that reproduces what the tool gave
        (:func:`tcbviz.conformance._diagnose.diagnose`), or the nearest and where all break."""
        from tcbviz.conformance._diagnose import diagnose

        return diagnose(self).sentence()

    def _no_best(self) -> str:
        if not self.passed:
            return "no rule fits: not one case of any rule passed, so none is named"
        scores = self._scores()
        top = max(scores.values())
        tied = [rule for rule, score in scores.items() if score == top]
        return f"no rule is named: {' and '.join(tied)} fit these results equally well"


def _compare(got: Any, expected: list[Any] | None, scale: float, rtol: float, what: str) -> tuple[float, str]:
    if expected is None:
        return 0.0, ""
    return _compare_values(got, _array(expected), scale, rtol, what)


def _compare_values(got: Any, want: FloatArray, scale: float, rtol: float, what: str) -> tuple[float, str]:
    """The error of ``got`` against ``want`` over the tolerance, and a message beyond 1."""
    if got is None:
        return 0.0, ""
    got = np.asarray(got, dtype=np.float64).reshape(-1)
    if got.shape != want.shape:
        return np.inf, f"{what}: got {got.size} coordinates, expected {want.size}"
    limit = rtol * scale
    if limit == 0.0:  # a zero scale: only the exact value passes
        ratio = 0.0 if np.array_equal(got, want) else np.inf
    elif 0.0 < limit < math.inf:
        # A key's or a sample's few coordinates, in Python floats: the same IEEE subtraction
        # and division as numpy's, a non-finite error counting as infinitely many tolerances,
        # at a fifth of the cost of the array operations (the diagnosis makes ~10^5 of these).
        ratio = max(
            error / limit if (error := abs(a - b)) < math.inf else math.inf
            for a, b in zip(got.tolist(), want.tolist())
        )
    else:  # a tolerance that is not a positive finite number: without numpy's warnings
        with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
            error = np.abs(got - want)
            ratio = float(np.max(np.where(np.isfinite(error), error / limit, np.inf)))
    if ratio > 1.0:
        return ratio, f"{what}: got {got.tolist()}, expected {want.tolist()} (error {ratio:.3g} × tolerance)"
    return ratio, ""


def float32_rtol(record: dict[str, Any]) -> tuple[float | None, str]:
    """A case's float32 tolerance, or None and why float32 cannot hold the case."""
    profile = record.get("float32")
    if profile is None:
        raise ValueError(
            f"case {record['id']} has no float32 profile: the vectors file is older than version 2"
        )
    if "rtol" not in profile:
        return None, f"not in float32: {profile['not_applicable']}"
    return _float(profile["rtol"]), ""


def case_tolerance(
    record: dict[str, Any], rtol: dict[str, float], precision: str
) -> tuple[dict[str, float], str]:
    """The relative tolerance per quantity of one case under ``precision``, or why the case
    cannot be judged in it (float32: coordinates outside its range)."""
    if precision == "float64":
        return rtol, ""
    value, outside = float32_rtol(record)
    return (rtol, outside) if value is None else (dict.fromkeys(rtol, value), "")


def run_case(
    implementation: Implementation,
    record: dict[str, Any],
    rtol: dict[str, float],
    supports: Supports | None = None,
    precision: str = "float64",
) -> CaseResult:
    """Run one case; see :func:`run`."""
    inputs = CaseInputs.from_record(record)
    result = CaseResult(record["id"], "pass", list(record["rules"]), ends=record["ends"])
    rtol, refused = case_tolerance(record, rtol, precision)
    refused = refused or (supports.refuses(inputs) if supports is not None else "")
    if refused:
        result.status, result.message = "n/a", refused
        return result
    try:
        built = implementation(inputs)
    except NotApplicable as exc:
        result.status, result.message = "n/a", str(exc)
        return result
    except Exception as exc:  # an implementation that refuses a valid case fails it
        result.status, result.message = "fail", f"raised {type(exc).__name__}: {exc}"
        result.failures.append(Failure("the build", "every key", np.inf, result.message))
        return result
    for got, expected, scale, tolerance, what, quantity, place, where in _checks(built, inputs, record, rtol):
        if got is not None and expected is not None:  # what the vectors judge, and only that
            result.observed.append((*where, np.array(got, dtype=np.float64), scale, tolerance, what))
        ratio, message = _compare(got, expected, scale, tolerance, what)
        if got is not None and expected is not None:
            result.compared += 1
        result.worst = max(result.worst, ratio)
        if message:
            result.failures.append(Failure(quantity, place, ratio, message))
            if result.status == "pass":
                result.status, result.message = "fail", message
    if result.compared == 0:
        result.status, result.message = "n/a", "the implementation compared no quantity"
    return result


def _checks(built: Built, inputs: CaseInputs, record: dict[str, Any], rtol: dict[str, float]) -> list[tuple]:
    """Every comparison of a case: (got, expected, scale, tolerance, what, quantity, place,
    where), ``where`` saying how to compute the same quantity again (:mod:`._diagnose`)."""
    checks: list[tuple] = []
    tangents = built.tangents()
    if tangents is not None:
        incoming, outgoing = (np.asarray(x, dtype=np.float64) for x in tangents)
        for key in record["keys"]:
            i, scale = key["index"], _float(key["scale"])
            for side, values in (("incoming", incoming), ("outgoing", outgoing)):
                what, place, where = (
                    f"{side} tangent of key {i}",
                    f"key {i}",
                    ("tangent", i, side == "outgoing", None),
                )
                checks.append(
                    (values[i], key[side], scale, rtol["tangent"], what, f"{side} tangent", place, where)
                )
    times = inputs.times
    for sample in record["samples"]:
        segment, t = sample["segment"], _float(sample["t"])
        delta = times[segment + 1] - times[segment]
        scale = _float(record["segments"][segment]["scale"])
        for order, name in enumerate(QUANTITIES):
            got = built.evaluate(segment, t, order)
            what = f"{name} of segment {segment} at t={t!r} ({sample['where']})"
            place, where = f"segment {segment}", ("sample", segment, order, t)
            checks.append((got, sample[name], scale / delta**order, rtol[name], what, name, place, where))
    return checks


def run(
    implementation: Implementation,
    document: dict[str, Any] | None = None,
    *,
    supports: Supports | None = None,
    precision: str = "float64",
) -> Report:
    """Run ``implementation`` on every case of the vectors (default: the shipped file).

    Parameters
    ----------
    implementation : callable
        ``implementation(inputs: CaseInputs) -> Built``; raises
        :class:`~tcbviz.conformance.NotApplicable` for a case it cannot express. Any
        other exception fails the case.
    document : dict, optional
        The vectors, as :func:`tcbviz.conformance.load` returns them.
    supports : Supports, optional
        What the tool can express: the other cases are "not applicable" without being run.
    precision : {"float64", "float32"}, optional
        The tool's arithmetic. ``"float32"`` judges each case by its own float32 tolerance
        (the float64 one scaled by float32's epsilon, plus the case's input rounding: see
        the docs' "Check your implementation"); cases outside float32's range are not
        applicable. The inputs are still given as float64: the tool rounds them as it reads.

    Returns
    -------
    Report
    """
    if precision not in PRECISIONS:
        raise ValueError(f"precision must be one of {', '.join(PRECISIONS)}; got {precision!r}")
    document = _vectors.shipped() if document is None else document
    rtol = {name: _float(pair) for name, pair in document["tolerance"]["rtol"].items()}
    results = [run_case(implementation, record, rtol, supports, precision) for record in document["cases"]]
    return Report(results, precision)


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
