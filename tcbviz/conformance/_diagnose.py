"""A diagnosis of a harness report: which known variant of TCB reproduces what a tool gave.

tcbviz is the reference, so it can compute the candidates. A variant changes how a case is
read: the rule for uneven key times, speed matching (eqs 12-13) or the end condition fixed
whatever the case asks, or a dial convention (a dial with the opposite sign, continuity
and bias swapped, a dial ignored). Each variant's outputs are tcbviz's for the case so read,
and they are compared with what the tool gave, at the vectors' own tolerance. The simplest
variant that reproduces every applicable case is the diagnosis, in one sentence; where none
does, the nearest is named with how many cases it reproduces, and the key and quantity that
break every variant first.
"""

from __future__ import annotations

import itertools
from collections import Counter
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from tcbviz.conformance import _vectors as _vectors
from tcbviz.core._ends import END_CONDITIONS
from tcbviz.core._tangents import RULES

if TYPE_CHECKING:
    from tcbviz.conformance._harness import CaseInputs, Report

RULE_NAMES = tuple(RULES)
#: The end conditions a tool may use for every open curve whatever it is asked.
PHANTOM_FREE_ENDS = tuple(e for e in END_CONDITIONS if e != "closed")
#: Dial conventions seen in shipped engines, as (name, transform of (τ, γ, β)).
CONVENTIONS = {
    "": lambda t, c, b: (t, c, b),
    "tension with the opposite sign": lambda t, c, b: (-t, c, b),
    "continuity with the opposite sign": lambda t, c, b: (t, -c, b),
    "bias with the opposite sign": lambda t, c, b: (t, c, -b),
    "continuity and bias swapped": lambda t, c, b: (t, b, c),
    "tension ignored": lambda t, c, b: (0 * t, c, b),
    "continuity ignored": lambda t, c, b: (t, 0 * c, b),
    "bias ignored": lambda t, c, b: (t, c, 0 * b),
}


@dataclass(frozen=True)
class Variant:
    """One way of reading a case: None keeps what the case asks."""

    rule: str | None = None
    match_speed: bool | None = None
    ends: str | None = None
    dials: str = ""

    @property
    def changes(self) -> int:
        return sum(x is not None for x in (self.rule, self.match_speed, self.ends)) + bool(self.dials)

    def describe(self) -> str:
        parts = []
        if self.rule is not None:
            parts.append(f"the {self.rule} rule for every case")
        if self.ends is not None:
            parts.append(f"{self.ends} ends for every open curve")
        if self.match_speed is not None:
            parts.append("speed matching always on" if self.match_speed else "no speed matching")
        if self.dials:
            parts.append(self.dials)
        return ", ".join(parts) or "the cases as they are"


def variants() -> list[Variant]:
    """The candidates, simplest first: one change, then a rule with a second change."""
    single = [Variant(rule=r) for r in RULE_NAMES]
    single += [Variant(match_speed=m) for m in (False, True)]
    single += [Variant(ends=e) for e in PHANTOM_FREE_ENDS]
    single += [Variant(dials=d) for d in CONVENTIONS if d]
    double = [Variant(rule=r, dials=d) for r, d in itertools.product(RULE_NAMES, CONVENTIONS) if d]
    double += [
        Variant(rule=r, ends=e) for r, e in itertools.product(RULE_NAMES, ("natural", "duplicate", "reflect"))
    ]
    double += [Variant(rule=r, match_speed=m) for r, m in itertools.product(RULE_NAMES, (False, True))]
    return single + double


@dataclass
class Diagnosis:
    """The variant that reproduces the tool (``fits``), or the nearest one, in one sentence."""

    variant: Variant | None
    reproduced: int
    applicable: int
    fits: bool
    first_break: str = ""  # the check that breaks the variants most often
    missed: list[str] = field(default_factory=list)  # the cases the nearest does not reproduce

    def sentence(self) -> str:
        if self.variant is None:
            return "diagnosis: nothing to diagnose (no applicable case failed)"
        if self.fits:
            return (
                f"diagnosis: {self.variant.describe()} reproduces all {self.applicable} applicable "
                "cases (tcbviz's curves so read, within the vectors' tolerance)"
            )
        shown = ", ".join(self.missed[:3]) + (
            f" and {len(self.missed) - 3} more" if len(self.missed) > 3 else ""
        )
        return (
            f"diagnosis: no known variant reproduces this tool; the nearest, {self.variant.describe()}, "
            f"reproduces {self.reproduced} of {self.applicable} applicable cases (not {shown}); "
            f"what breaks the variants most often: {self.first_break}"
        )


def _read(inputs: CaseInputs, variant: Variant) -> Any:
    """tcbviz's spline for ``inputs`` read as ``variant`` says (None: the variant cannot apply)."""
    from tcbviz import TCBSpline

    ends = inputs.ends
    if variant.ends is not None and ends not in ("closed", "tangents"):
        ends = variant.ends
    tension, continuity, bias = CONVENTIONS[variant.dials](inputs.tension, inputs.continuity, inputs.bias)
    try:
        return TCBSpline(
            inputs.points,
            inputs.times,
            tension=tension,
            continuity=continuity,
            bias=bias,
            rule=variant.rule or inputs.rule,
            match_speed=inputs.match_speed if variant.match_speed is None else variant.match_speed,
            ends=inputs.end_tangents if ends == "tangents" else ends,
        )
    except ValueError:
        return None


def _reproduces(spline: Any, checks: list[tuple]) -> str:
    """Empty when ``spline`` gives what the tool gave at every check; else where it first does not."""
    from tcbviz.conformance._harness import _compare_values, _TCBvizBuilt

    if spline is None:
        return "the build"
    built = _TCBvizBuilt(spline)
    for kind, index, order, t, got, scale, tolerance, place in checks:
        mine = (
            (spline.incoming, spline.outgoing)[order][index]
            if kind == "tangent"
            else built.evaluate(index, t, order)
        )
        ratio, _ = _compare_values(
            got, np.asarray(mine, dtype=np.float64).reshape(-1), scale, tolerance, place
        )
        if ratio > 1.0:
            return place
    return ""


def _missed(results: list[Any], inputs: dict[str, Any], variant: Variant, most: float = np.inf) -> list:
    """(case id, first check it breaks) of each case that ``variant`` does not reproduce; the
    count stops past ``most`` (a variant that misses more cannot be the one looked for)."""
    missed = []
    for result in results:
        where = _reproduces(_read(inputs[result.id], variant), result.observed)
        if where:
            missed.append((result.id, where))
            if len(missed) > most:
                break
    return missed


def diagnose(report: Report, document: dict[str, Any] | None = None) -> Diagnosis:
    """The simplest variant that reproduces every applicable case of ``report``, or the nearest.

    First pass: each variant until its first failing case that it does not reproduce (most
    are refuted at once, where the tool and the reference differ); one that reproduces them
    all is checked on the passing cases too. Second pass, when none fits: the variant that
    misses the fewest failing cases (each count stops once it passes the best so far).
    """
    from tcbviz.conformance._harness import CaseInputs

    document = _vectors.load() if document is None else document
    records = {record["id"]: record for record in document["cases"]}
    failing = [r for r in report.results if r.status == "fail" and r.observed]
    passing = [r for r in report.results if r.status == "pass" and r.observed]
    applicable = len(failing) + len(passing)
    if not failing:
        return Diagnosis(None, applicable, applicable, False)
    inputs = {r.id: CaseInputs.from_record(records[r.id]) for r in failing + passing}
    for variant in variants():
        if not _missed(failing, inputs, variant, most=0) and not _missed(passing, inputs, variant, most=0):
            return Diagnosis(variant, applicable, applicable, True)
    nearest, fewest = None, np.inf
    breaks: Counter[str] = Counter()
    for variant in variants():
        missed = _missed(failing, inputs, variant, most=fewest)
        breaks.update(where for _, where in missed)
        if len(missed) < fewest:
            nearest, fewest = variant, len(missed)
    missed_ids = [cid for cid, _ in _missed(failing + passing, inputs, nearest)]
    first = breaks.most_common(1)[0][0] if breaks else "no check"
    return Diagnosis(replace(nearest), applicable - len(missed_ids), applicable, False, first, missed_ids)
