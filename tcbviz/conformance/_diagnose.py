"""A diagnosis of a harness report: which known variant of TCB reproduces what a tool gave.

tcbviz is the reference, so it can compute the candidates. A variant changes how a case is
read: the rule for uneven key times (tcbviz's four, or a shipped reading of
:mod:`._shipped`), speed matching (eqs 12-13) or the end condition fixed whatever the case
asks, or a dial convention (a dial with the opposite sign, continuity and bias swapped, a
dial ignored). Each variant's outputs are tcbviz's for the case so read,
and they are compared with what the tool gave, at the vectors' own tolerance. The simplest
variant that reproduces every applicable case is the diagnosis, in one sentence; where none
does, the nearest is named with how many cases it reproduces and where it breaks. When even
the nearest misses most failing cases, a variant that reproduces every check away from the
end keys names the tool, with an end condition of its own. A tool judged in float64 that no
variant reproduces is judged again at each case's float32 tolerance: a tool that computes
in float32 is then named so.
"""

from __future__ import annotations

import itertools
from collections import Counter
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from tcbviz.conformance import _shipped as _shipped
from tcbviz.conformance import _vectors as _vectors
from tcbviz.core._ends import END_CONDITIONS
from tcbviz.core._tangents import RULES

if TYPE_CHECKING:
    from tcbviz.conformance._harness import CaseInputs, Report

RULE_NAMES = tuple(RULES)
#: tcbviz's rules and the shipped readings that are none of them (:mod:`._shipped`).
READING_NAMES = (*RULE_NAMES, *_shipped.READINGS)
#: The end conditions a tool may use for every open curve whatever it is asked.
PHANTOM_FREE_ENDS = (*(e for e in END_CONDITIONS if e != "closed"), *_shipped.EXTRA_ENDS)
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
    precision: str = ""  # "float32" when only float32's tolerance reproduces the tool

    @property
    def changes(self) -> int:
        return sum(x is not None for x in (self.rule, self.match_speed, self.ends)) + bool(self.dials)

    def describe(self) -> str:
        parts = []
        if self.rule in _shipped.READINGS:
            parts.append(f"{_shipped.READINGS[self.rule]} for every case")
        elif self.rule is not None:
            parts.append(f"the {self.rule} rule for every case")
        if self.ends in _shipped.EXTRA_ENDS:
            parts.append(f"{_shipped.EXTRA_ENDS[self.ends]} for every open curve")
        elif self.ends is not None:
            parts.append(f"{self.ends} ends for every open curve")
        if self.match_speed is not None:
            parts.append("speed matching always on" if self.match_speed else "no speed matching")
        if self.dials:
            parts.append(self.dials)
        said = ", ".join(parts) or "the cases as they are"
        if self.precision:
            said += f", computed in {self.precision} (judge it with precision={self.precision!r})"
        return said


def variants() -> list[Variant]:
    """The candidates, simplest first: one change, then a rule with a second change."""
    single = [Variant(rule=r) for r in READING_NAMES]
    single += [Variant(match_speed=m) for m in (False, True)]
    single += [Variant(ends=e) for e in PHANTOM_FREE_ENDS]
    single += [Variant(dials=d) for d in CONVENTIONS if d]
    double = [Variant(rule=r, dials=d) for r, d in itertools.product(READING_NAMES, CONVENTIONS) if d]
    double += [Variant(rule=r, ends=e) for r, e in itertools.product(READING_NAMES, PHANTOM_FREE_ENDS)]
    double += [Variant(rule=r, match_speed=m) for r, m in itertools.product(READING_NAMES, (False, True))]
    return single + double


@dataclass
class Diagnosis:
    """The variant that reproduces the tool (``fits``), or the nearest one, in one sentence."""

    variant: Variant | None
    reproduced: int
    applicable: int
    fits: bool
    first_break: str = ""  # the check that breaks the nearest most often
    missed: list[str] = field(default_factory=list)  # the cases the nearest does not reproduce
    ends_only: bool = False  # the nearest breaks only at the end keys' tangents
    interior: bool = False  # the variant reproduces every check away from the end keys
    breaks_all: str = ""  # the check at which the candidates, all counted, first break most often

    def sentence(self) -> str:
        if self.variant is None:
            return "diagnosis: nothing to diagnose (no applicable case failed)"
        if self.fits:
            return (
                f"diagnosis: {self.variant.describe()} reproduces all {self.applicable} applicable "
                "cases (tcbviz's curves so read, within the vectors' tolerance)"
            )
        if self.interior:
            return (
                f"diagnosis: {self.variant.describe()} reproduces every key but the end keys in all "
                f"{self.applicable} applicable cases; at the ends (key 0's outgoing, the last key's "
                "incoming tangent) the tool has an end condition of its own, none of natural, "
                "duplicate, reflect, doubled duplicate"
            )
        shown = ", ".join(self.missed[:3]) + (
            f" and {len(self.missed) - 3} more" if len(self.missed) > 3 else ""
        )
        where = (
            "it differs only at the end keys' tangents (key 0's outgoing, the last key's incoming): "
            "the tool's end condition is none of natural, duplicate, reflect, doubled duplicate"
            if self.ends_only
            else f"what breaks it most often: {self.first_break}"
        )
        if self.breaks_all and self.breaks_all != self.first_break:
            where += f"; the check that first breaks the most candidates: {self.breaks_all}"
        return (
            f"diagnosis: no known variant reproduces this tool; the nearest, {self.variant.describe()}, "
            f"reproduces {self.reproduced} of {self.applicable} applicable cases (not {shown}); {where}"
        )


class _TangentsFirst:
    """A TCB reading's tangents, and its spline built only once a sample is checked: most
    variants are refuted at a tangent, and the tangents cost half of building the spline."""

    def __init__(self, incoming: Any, outgoing: Any, build: Any) -> None:
        self.incoming, self.outgoing, self._build = incoming, outgoing, build
        self._spline: list[Any] = []

    def spline(self) -> Any:
        """The spline (built once), or None where its segments overflow float64."""
        if not self._spline:
            try:
                self._spline.append(self._build())
            except ValueError:
                self._spline.append(None)
        return self._spline[0]


def _reading_of(inputs: CaseInputs, variant: Variant) -> tuple:
    """What ``variant`` makes of ``inputs``: the ends, rule, speed matching and τ, γ, β read."""
    ends = inputs.ends
    if variant.ends is not None and ends not in ("closed", "tangents"):
        ends = variant.ends
    tension, continuity, bias = CONVENTIONS[variant.dials](inputs.tension, inputs.continuity, inputs.bias)
    rule = variant.rule or inputs.rule
    matched = inputs.match_speed if variant.match_speed is None else variant.match_speed
    return ends, rule, matched, tension, continuity, bias


class _Cases(dict):
    """The cases' inputs by id, each case read once per distinct reading and each reading
    judged once per set of checks.

    Many variants read a case alike (a dial convention where that dial is 0 at every key, an
    end condition of a closed curve, the rule the case already asks): they share one reading,
    a pure function of what the variant makes of the case (:func:`_reading_of`), and one
    verdict on the same checks.
    """

    def __init__(self, inputs: dict[str, CaseInputs]) -> None:
        super().__init__(inputs)
        self._readings: dict[tuple, Any] = {}
        self._verdicts: dict[tuple, tuple[list, str]] = {}

    def _key(self, case_id: str, variant: Variant) -> tuple:
        ends, rule, matched, *dials = _reading_of(self[case_id], variant)
        # +0.0: a dial of -0.0 (0 with the opposite sign) reads as 0 does, to the bit
        dial_bits = tuple((np.asarray(d, dtype=np.float64) + 0.0).tobytes() for d in dials)
        return (case_id, ends, rule, matched, *dial_bits)

    def read(self, case_id: str, variant: Variant) -> Any:
        """:func:`_read` of the case, shared by the variants that read it alike."""
        return self._read_as(self._key(case_id, variant), case_id, variant)

    def _read_as(self, key: tuple, case_id: str, variant: Variant) -> Any:
        if key not in self._readings:
            self._readings[key] = _read(self[case_id], variant)
        return self._readings[key]

    def first_break(self, result: Any, variant: Variant) -> str:
        """:func:`_reproduces` of the case so read on ``result.observed`` (its checks)."""
        reading = self._key(result.id, variant)
        kept = self._verdicts.get((*reading, id(result.observed)))
        if kept is None or kept[0] is not result.observed:  # held: an id is reused once freed
            found = _reproduces(self._read_as(reading, result.id, variant), result.observed)
            kept = self._verdicts[(*reading, id(result.observed))] = (result.observed, found)
        return kept[1]


def _read(inputs: CaseInputs, variant: Variant) -> Any:
    """tcbviz's curve for ``inputs`` read as ``variant`` says: a spline, a
    :class:`_TangentsFirst`, or None where the variant cannot apply."""
    from tcbviz.core._spline import tangents_first

    ends, rule, matched, tension, continuity, bias = _reading_of(inputs, variant)
    if rule in _shipped.READINGS or ends in _shipped.EXTRA_ENDS:
        try:
            return _shipped.read(inputs, rule, ends, (tension, continuity, bias), matched)
        except ValueError:
            return None
    try:
        return _TangentsFirst(
            *tangents_first(
                inputs.points,
                inputs.times,
                tension=tension,
                continuity=continuity,
                bias=bias,
                rule=rule,
                match_speed=matched,
                ends=inputs.end_tangents if ends == "tangents" else ends,
            )
        )
    except ValueError:
        return None


#: The difference of a reading that cannot be built (the variant does not apply, or overflows).
_BUILD = ("build", -1, 0, None, None, 0.0, 0.0, "the build")


def _differences(reading: Any, checks: list[tuple], every: bool = False) -> list[tuple]:
    """The checks at which ``reading`` (:func:`_read`) does not give what the tool gave: the
    first only, or ``every`` one. Tangents are checked before the spline is built, so a
    reading whose segments overflow float64 breaks at its first tangent that differs, if
    any, else at the build."""
    from tcbviz.conformance._harness import _compare_values, _TCBvizBuilt

    if reading is None:
        return [_BUILD]
    built = None
    found = []
    for check in checks:
        kind, index, order, t, got, scale, tolerance, place = check
        if kind == "tangent":
            mine = (reading.incoming, reading.outgoing)[order][index]
        else:
            if built is None:
                spline = reading.spline() if isinstance(reading, _TangentsFirst) else reading
                if spline is None:
                    return [*found, _BUILD]
                built = _TCBvizBuilt(spline)
            mine = built.evaluate(index, t, order)
        ratio, _ = _compare_values(
            got, np.asarray(mine, dtype=np.float64).reshape(-1), scale, tolerance, place
        )
        if ratio > 1.0:
            found.append(check)
            if not every:
                break
    return found


def _reproduces(reading: Any, checks: list[tuple]) -> str:
    """Empty when ``reading`` gives what the tool gave at every check; else where it first does not."""
    found = _differences(reading, checks)
    return found[0][-1] if found else ""


def _at_end_keys_only(results: list[Any], inputs: _Cases, variant: Variant) -> bool:
    """Whether ``variant`` breaks each case it misses at an open curve's end-key tangents,
    and its interior keys' tangents all agree (the segments next to the ends follow)."""
    tangents_seen = False
    for result in results:
        case = inputs[result.id]
        checks = [c for c in result.observed if c[0] == "tangent"]
        differ = _differences(inputs.read(result.id, variant), checks, every=True)
        last = len(case.points) - 1
        if not differ:
            continue
        tangents_seen = True
        if case.ends == "closed" or any(
            (kind, index, order) not in (("tangent", 0, 1), ("tangent", last, 0))
            for kind, index, order, *_ in differ
        ):
            return False
    return tangents_seen


def _missed(results: list[Any], inputs: _Cases, variant: Variant, most: float = np.inf) -> list:
    """(case id, first check it breaks) of each case that ``variant`` does not reproduce; the
    count stops past ``most`` (a variant that misses more cannot be the one looked for)."""
    missed = []
    for result in results:
        where = inputs.first_break(result, variant)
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

    document = _vectors.shipped() if document is None else document
    records = {record["id"]: record for record in document["cases"]}
    failing = [r for r in report.results if r.status == "fail" and r.observed]
    passing = [r for r in report.results if r.status == "pass" and r.observed]
    applicable = len(failing) + len(passing)
    if not failing:
        return Diagnosis(None, applicable, applicable, False)
    inputs = _Cases({r.id: CaseInputs.from_record(records[r.id]) for r in failing + passing})
    found = _fitting(failing, passing, inputs)
    if found is not None:
        return Diagnosis(found, applicable, applicable, True)
    # a tool in float32 judged at float64's tolerance: the same results at float32's
    wide = _judged_in_float32(failing + passing, records) if report.precision == "float64" else []
    if wide:
        found = _fitting(wide, [], inputs, [Variant(), *variants()])
        if found is not None:
            return Diagnosis(replace(found, precision="float32"), len(wide), len(wide), True)
    nearest = _nearest(failing, passing, inputs)
    if len(nearest.missed) <= len(failing) / 2:  # it explains most of what failed: say so
        return nearest
    found, count = _interior_fit([failing + passing, wide], inputs)
    if found is not None:  # every variant misses most cases, one only at the end keys
        return Diagnosis(found, count, count, False, interior=True)
    return nearest


def _nearest(failing: list[Any], passing: list[Any], inputs: _Cases) -> Diagnosis:
    """The variant that misses the fewest failing cases, what it misses and where it breaks."""
    applicable = len(failing) + len(passing)
    nearest, fewest = Variant(), np.inf
    every: Counter[str] = Counter()  # where each variant first breaks each case it misses
    for variant in variants():
        missed = _missed(failing, inputs, variant, most=fewest)
        every.update(where for _, where in missed)
        if len(missed) < fewest:
            nearest, fewest = variant, len(missed)
    missed = _missed(failing + passing, inputs, nearest)
    breaks = Counter(where for _, where in missed)
    first = breaks.most_common(1)[0][0] if breaks else "no check"
    missed_ids = [cid for cid, _ in missed]
    missed_results = [r for r in failing + passing if r.id in set(missed_ids)]
    ends_only = _at_end_keys_only(missed_results, inputs, nearest)
    reproduced, breaks_all = applicable - len(missed), every.most_common(1)[0][0] if every else ""
    return Diagnosis(nearest, reproduced, applicable, False, first, missed_ids, ends_only, False, breaks_all)


def _fitting(
    failing: list[Any], passing: list[Any], inputs: _Cases, candidates: list[Variant] | None = None
) -> Variant | None:
    """The simplest variant that reproduces every case (the failing ones first), or None."""
    for variant in variants() if candidates is None else candidates:
        if not _missed(failing, inputs, variant, most=0) and not _missed(passing, inputs, variant, most=0):
            return variant
    return None


def _interior(result: Any, case: Any) -> Any:
    """``result`` with only the checks away from an open curve's end keys (None: no such check):
    the tangents of keys 1 to n-2 and the samples of the segments between them."""
    if case.ends == "closed":
        return result
    last = len(case.points) - 1
    inner = {"tangent": range(1, last), "sample": range(1, last - 1)}  # keys; segments
    kept = [check for check in result.observed if check[1] in inner[check[0]]]
    return replace(result, observed=kept) if kept else None


def _interior_fit(judged: list[list[Any]], inputs: _Cases) -> tuple:
    """The simplest variant (no change of ends) that reproduces every check away from the end
    keys, in the results as judged (the report's) or, second, at float32's tolerance; with the
    number of cases it was judged on. (None, 0) when there is none."""
    candidates = [Variant(), *(v for v in variants() if v.ends is None)]
    for tolerance, group in zip(("", "float32"), judged):
        inner = [r for r in (_interior(r, inputs[r.id]) for r in group) if r is not None]
        found = _fitting(inner, [], inputs, candidates) if inner else None
        if found is not None:
            return replace(found, precision=tolerance), len(inner)
    return None, 0


def _judged_in_float32(results: list[Any], records: dict[str, Any]) -> list[Any]:
    """``results`` with every check's tolerance its case's float32 one (cases float32 cannot
    hold left out)."""
    from tcbviz.conformance._harness import float32_rtol

    judged = []
    for result in results:
        rtol, _ = float32_rtol(records[result.id])
        if rtol is not None:
            judged.append(replace(result, observed=[(*c[:6], rtol, c[7]) for c in result.observed]))
    return judged
