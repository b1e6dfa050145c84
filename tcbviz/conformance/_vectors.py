"""Conformance vectors: the cases of ``tcbviz.conformance._cases`` with exact expected values.

The file is JSON. Every floating-point number in it is a pair of strings, the shortest
decimal that reads back as the same float64 (Python's ``repr``) and the C99 hex float
(``float.hex``), e.g. ``["0.1", "0x1.999999999999ap-4"]``: ``strtod`` reads either exactly,
JavaScript's ``Number`` the first. The expected outputs are the values of the note's
equations in 200-bit arithmetic (``tcbviz.conformance._exact``) rounded once to float64,
so the file is the same bytes whoever regenerates it.
"""

from __future__ import annotations

import functools
import json
import math
import random
import struct
from collections.abc import Iterable
from importlib import resources
from typing import Any

from tcbviz import __version__
from tcbviz.conformance._cases import DIALS, KEY_SETS, Case, catalogue
from tcbviz.core._tangents import RULES

FORMAT = "tcbviz-conformance-vectors"
VERSION = 2

#: Relative tolerance per quantity: a result passes when, in every coordinate,
#: ``|got - expected| <= rtol * scale`` with the case's scale for that sample or key.
#: 1e-12 is about 4,500 float64 roundings (2**-53 each) of the scale: an evaluation of eq (1)
#: in float64, in any of the usual orders of operations, stays within about 40 (measured over
#: the file for tcbviz and tcb.js, reported by ``tests/conformance/test_conformance.py``), while a
#: different rule, end condition or speed rule moves the values by 1e-6 of the scale or more.
TOLERANCE = {"position": 1e-12, "velocity": 1e-12, "acceleration": 1e-12, "tangent": 1e-12}

#: The float32 profile. An engine in float32 first rounds every input to float32 (a
#: relative error of up to 2**-24 each) and then rounds at every operation, with float32's
#: epsilon 2**-23 in place of float64's 2**-52. Its tolerance per case is the float64 one
#: scaled by that ratio (the same count of roundings of the scale, about 4,500), plus twice
#: the case's own input rounding: how far the exact outputs move when every input is rounded
#: to float32 (computed in 200-bit arithmetic like the expected values; the key and sample
#: times are float32 numbers already). A rule that differs from the case differs by at least
#: 10 times this tolerance (checked below); the docs give the margin of every variant.
FLOAT32_RTOL = TOLERANCE["position"] * 2.0**29  # 1e-12 * eps32 / eps64, about 5.4e-4
_FLOAT32_MAX = (2.0 - 2.0**-23) * 2.0**127  # about 3.4e38
_FLOAT32_SMALLEST_NORMAL = 2.0**-126  # about 1.2e-38
_FLOAT32_MARGIN = 10.0  # a rule that differs must differ by this many float32 tolerances

_RULES_AGREE = 1e-40  # normalised differences below this are exactly equal mathematics
_RULES_APART = 1e-9  # ... and above this clearly different; between the two the case is ambiguous


def encode(x: float) -> list[str]:
    """A float64 as ``[shortest round-trip decimal, C99 hex float]``."""
    x = float(x)
    return [repr(x), x.hex()]


def _vector(values: Iterable[Any] | None) -> list[list[str]] | None:
    from tcbviz.conformance._exact import nearest_float

    return None if values is None else [encode(nearest_float(v)) for v in values]


def _exact(case: Case, rule: str | None = None) -> Any:
    from tcbviz.conformance._exact import ExactSpline

    ends = case.end_tangents if case.ends == "tangents" else case.ends
    return ExactSpline(
        case.points, case.times, case.tension, case.continuity, case.bias,
        rule or case.rule, ends, case.match_speed,
    )  # fmt: skip


def _sample_times(case: Case, segment: int) -> list[tuple[str, float]]:
    t0, t1 = case.times[segment], case.times[segment + 1]
    draw = random.Random(f"{case.id}#{segment}")  # str seeds hash the same on every Python
    inside = sorted(draw.uniform(0.05, 0.95) for _ in range(2))
    # every sample time is a float32 number too (the key times all are), so a tool in float32
    # reads the very times the expected values are for: only its keys and dials are rounded
    return [
        ("start", t0),  # key `segment` from the right
        ("middle", _to_float32(t0 + 0.5 * (t1 - t0))),
        *(("inside", _to_float32(t0 + u * (t1 - t0))) for u in inside),
        ("end", t1),  # key `segment + 1` from the left
    ]


def _outputs(spline: Any, case: Case) -> tuple[list[Any], list[Any]]:
    """Exact tangents and samples (not yet rounded) of ``spline`` on ``case``'s times."""
    samples = []
    for segment in range(spline.segments):
        for where, t in _sample_times(case, segment):
            samples.append((segment, where, t, spline.evaluate(segment, t)))
    keys = list(zip(spline.incoming, spline.outgoing))
    return keys, samples


def _difference(case: Case, reference: Any, other: Any) -> float:
    """The largest difference between two exact splines' outputs, over the case's scales."""
    import mpmath

    from tcbviz.conformance._exact import PRECISION

    with mpmath.workprec(PRECISION):
        return _largest_difference(case, reference, other)


def _largest_difference(case: Case, reference: Any, other: Any) -> float:
    import mpmath

    keys_a, samples_a = _outputs(reference, case)
    keys_b, samples_b = _outputs(other, case)
    worst = mpmath.mpf(0)
    for i, ((ia, oa), (ib, ob)) in enumerate(zip(keys_a, keys_b)):
        scale = reference.key_scale(i)
        for u, v in ((ia, ib), (oa, ob)):
            if u is not None:
                worst = max(worst, *(abs(x - y) / scale for x, y in zip(u, v)))
    measures = [_segment_measure(case, reference, segment) for segment in range(reference.segments)]
    for (segment, _, _, a), (_, _, _, b) in zip(samples_a, samples_b):
        powers, scale = measures[segment]
        for power, u, v in zip(powers, a, b):
            worst = max(worst, *(abs(x - y) * power / scale for x, y in zip(u, v)))
    return float(worst)


def _segment_measure(case: Case, reference: Any, segment: int) -> tuple[list[Any], Any]:
    """``[1, Δ, Δ²]`` (what makes a value, its derivative and its second derivative alike in
    size) and the scale of ``segment``, in the working precision."""
    import mpmath

    delta = mpmath.mpf(case.times[segment + 1]) - case.times[segment]
    return [delta**order for order in range(3)], reference.segment_scale(segment)


def _to_float32(x: float) -> float:
    """``x`` rounded to the nearest float32 (ties to even), as a float64."""
    return struct.unpack("<f", struct.pack("<f", x))[0]


def _outside_float32(case: Case) -> str:
    """Why ``case`` cannot be read in float32 (empty when it can)."""
    values = [abs(x) for row in case.points for x in row if x != 0.0]
    if case.end_tangents is not None:
        values += [abs(x) for v in case.end_tangents for x in v if x != 0.0]
    if max(values, default=0.0) > _FLOAT32_MAX:
        return "its coordinates exceed float32's largest number, about 3.4e38"
    if min(values, default=1.0) < _FLOAT32_SMALLEST_NORMAL:
        return "its coordinates are below float32's smallest normal number, about 1.2e-38"
    return ""


def _float32_case(case: Case) -> Case:
    """``case`` with every input rounded to float32, as an engine in float32 reads it."""
    from dataclasses import replace

    def rounded(values: list[float]) -> list[float]:
        return [_to_float32(x) for x in values]

    return replace(
        case,
        points=[rounded(row) for row in case.points],
        times=rounded(case.times),
        tension=rounded(case.tension),
        continuity=rounded(case.continuity),
        bias=rounded(case.bias),
        end_tangents=None if case.end_tangents is None else tuple(rounded(v) for v in case.end_tangents),
    )


def _input_rounding(case: Case, reference: Any) -> float:
    """How far the exact outputs move, over the case's scales, when every input and every
    sample time is rounded to float32."""
    import mpmath

    from tcbviz.conformance._exact import PRECISION

    rounded = _exact(_float32_case(case))
    with mpmath.workprec(PRECISION):
        worst = mpmath.mpf(0)
        for i, pair in enumerate(zip(reference.incoming, reference.outgoing)):
            scale = reference.key_scale(i)
            for u, v in zip(pair, (rounded.incoming[i], rounded.outgoing[i])):
                if u is not None:
                    worst = max(worst, *(abs(x - y) / scale for x, y in zip(u, v)))
        for segment in range(reference.segments):
            powers, scale = _segment_measure(case, reference, segment)
            for _, t in _sample_times(case, segment):
                exact, moved = reference.evaluate(segment, t), rounded.evaluate(segment, _to_float32(t))
                for power, u, v in zip(powers, exact, moved):
                    worst = max(worst, *(abs(x - y) * power / scale for x, y in zip(u, v)))
        return float(worst)


def _round_up(x: float, digits: int = 2) -> float:
    """``x`` rounded up to ``digits`` significant decimal digits (a tolerance that reads well)."""
    exponent = math.floor(math.log10(x)) - digits + 1
    return math.ceil(x / 10.0**exponent) * 10.0**exponent


def _float32_profile(case: Case, reference: Any) -> tuple[dict[str, Any], float]:
    """The case's float32 profile (its tolerance and the input rounding behind it, or why it has
    none), and that tolerance (0 when none)."""
    outside = _outside_float32(case)
    if outside:
        return {"not_applicable": outside}, 0.0
    moved = _input_rounding(case, reference)
    moved = float(f"{_round_up(moved):.2g}") if moved else 0.0  # as recorded: rtol follows from it
    rtol = float(f"{_round_up(FLOAT32_RTOL + 2 * moved):.2g}")
    return {"rtol": encode(rtol), "input_rounding": encode(moved)}, rtol


def _agreeing_rules(case: Case, reference: Any, float32_rtol: float = 0.0) -> list[str]:
    agree = []
    for rule in RULES:
        if rule == case.rule:
            agree.append(rule)
            continue
        gap = _difference(case, reference, _exact(case, rule))
        if _RULES_AGREE < gap < max(_RULES_APART, _FLOAT32_MARGIN * float32_rtol):
            raise ValueError(f"case {case.id}: the {rule} rule differs by only {gap:.3g} of the scale")
        if gap <= _RULES_AGREE:
            agree.append(rule)
    return agree


_ENDS = {
    "natural": "the end tangents make the second derivative zero at the first and last key",
    "duplicate": "a phantom key repeating the end point, one end step away, sets the end tangent",
    "reflect": "a phantom key mirroring the next point in (2 P0 - P1), one end step away, sets "
    "the end tangent",
    "tangents": "the end tangents are given, in dX/dt per unit of time",
    "closed": "the last segment runs from the last key back to the first, over times[n] - times[n-1]",
}
_ENDS_MISMATCH = {
    "natural": "your natural end sets the second derivative to zero on the wrong side, or uses "
    "another end rule",
    "duplicate": "your tool reflects (2 P0 - P1) where this duplicates the end point, or the "
    "phantom step is not the end step",
    "reflect": "your tool duplicates the end point where this reflects it, or the phantom step is "
    "not the end step",
    "tangents": "your tool takes end tangents per segment (VTK's slopes are dX/ds = Δ·dX/dt), not "
    "per unit of time",
    "closed": "the closing segment's duration or the wrap-around neighbours differ",
}


def _mismatch(case: Case, rules: list[str]) -> str:
    parts = []
    if len(rules) == len(RULES):
        parts.append(
            "every rule for uneven times agrees here, so a mismatch is not the rule: look at "
            "the dials' chord weights (eqs 6-7), the ends or eq (1)"
        )
    else:
        others = ", ".join(r for r in RULES if r not in rules)
        parts.append(
            f"if this fails and the same keys pass under {others}, your tool uses that rule for uneven times"
        )
    if case.match_speed:
        parts.append("if only the matched cases fail, check eqs 12-13 (each tangent scaled by "
                     "2|other| / (|in| + |out|))")  # fmt: skip
    parts.append(_ENDS_MISMATCH[case.ends])
    extra = {
        "huge": "a failure here only means overflow: squared coordinates of 1e160 leave float64 "
        "(use a scaled norm, or scale the keys by a power of two)",
        "tiny": "a failure here only means underflow: squared coordinates of 1e-160 are subnormal "
        "(use a scaled norm, or scale the keys by a power of two)",
        "huge32": "in float64 nothing is special here; in float32 a failure means overflow: "
        "squared coordinates of 1e30 leave float32 (use a scaled norm)",
        "tiny32": "in float64 nothing is special here; in float32 a failure means underflow: "
        "squared coordinates of 1e-30 are zero in float32 (use a scaled norm)",
        "repeated": "a zero chord: a division by its length, or by a zero tangent length",
        "two": "a curve of one segment: both keys are ends",
        "closed2": "a loop of two keys: each key is the other's previous and next neighbour",
    }.get(case.keys)
    if extra:
        parts.append(extra)
    return "; ".join(parts) + "."


def _case_record(case: Case) -> dict[str, Any]:
    from tcbviz.conformance._exact import nearest_float

    spline = _exact(case)
    float32, float32_rtol = _float32_profile(case, spline)
    rules = _agreeing_rules(case, spline, float32_rtol)
    keys, samples = _outputs(spline, case)
    return {
        "id": case.id,
        "about": f"{KEY_SETS[case.keys].about}; {DIALS[case.dials][0]}; {_ENDS[case.ends]}"
        + ("; eqs 12-13 match the tangent lengths" if case.match_speed else ""),
        "mismatch": _mismatch(case, rules),
        "rule": case.rule,
        "rules": rules,
        "ends": case.ends,
        "match_speed": case.match_speed,
        "dim": len(case.points[0]),
        "points": [[encode(x) for x in row] for row in case.points],
        "times": [encode(x) for x in case.times],
        "tension": [encode(x) for x in case.tension],
        "continuity": [encode(x) for x in case.continuity],
        "bias": [encode(x) for x in case.bias],
        "end_tangents": None
        if case.end_tangents is None
        else [[encode(x) for x in v] for v in case.end_tangents],
        "keys": [
            {
                "index": i,
                "incoming": _vector(tin),
                "outgoing": _vector(tout),
                "scale": encode(nearest_float(spline.key_scale(i))),
            }
            for i, (tin, tout) in enumerate(keys)
        ],
        "segments": [
            {"index": s, "scale": encode(nearest_float(spline.segment_scale(s)))}
            for s in range(spline.segments)
        ],
        "float32": float32,
        "samples": [
            {
                "segment": segment,
                "where": where,
                "t": encode(t),
                "position": _vector(position),
                "velocity": _vector(velocity),
                "acceleration": _vector(acceleration),
            }
            for segment, where, t, (position, velocity, acceleration) in samples
        ],
    }


def generate() -> dict[str, Any]:
    """Every case with its exact expected outputs, as the JSON document (needs mpmath)."""
    cases = [_case_record(case) for case in catalogue()]
    return {
        "format": FORMAT,
        "version": VERSION,
        "generated_by": f"tcbviz {__version__.split('+')[0]}",
        "about": "Conformance vectors for Kochanek-Bartels (TCB) splines: inputs and the exact "
        "expected outputs (the note's equations in 200-bit arithmetic, rounded once to float64). "
        "See https://tcbviz.readthedocs.io/ 'Check your implementation'.",
        "numbers": "every float is [shortest round-trip decimal, C99 hex float] of one float64",
        "conventions": {
            "tangents": "incoming and outgoing tangent of every key in dX/dt; null for the unused "
            "side of an open curve's end keys (incoming of key 0, outgoing of key n-1)",
            "segments": "segment i is eq (1)'s cubic from key i to key i+1 (key 0 when closed), "
            "over [times[i], times[i+1]]; closed curves have n + 1 times",
            "samples": "position, velocity dX/dt and acceleration of the named segment's cubic at "
            "time t; 'end' samples are the limit from the left at the next key",
        },
        "tolerance": {
            "rule": "pass when |got - expected| <= rtol * scale in every coordinate; the scale of "
            "a sample of order k (0 position, 1 velocity, 2 acceleration) is the segment's scale "
            "divided by its duration to the power k; of a tangent, the key's scale",
            "rtol": {name: encode(value) for name, value in TOLERANCE.items()},
            "float32": "a tool that computes in float32 passes a case when |got - expected| <= "
            "rtol * scale with the case's own float32.rtol for every quantity: the float64 rtol "
            f"times 2**29 (float32's epsilon over float64's, {FLOAT32_RTOL:.3g}) plus twice the "
            "case's input_rounding (how far the exact outputs move when every input and sample "
            "time is rounded to float32); cases with float32.not_applicable cannot be read in float32",
        },
        "cases": cases,
    }


def dumps(document: dict[str, Any]) -> bytes:
    """The document as the bytes of the file: the header indented, then one case per line.

    One line per case keeps the file small (3.8 MB) and a change of one case one line of diff.
    """
    head = {k: v for k, v in document.items() if k != "cases"}
    text = json.dumps(head, indent=1, ensure_ascii=False)[:-2]
    compact = (",", ":")
    lines = ",\n".join(json.dumps(case, ensure_ascii=False, separators=compact) for case in document["cases"])
    return f'{text},\n "cases": [\n{lines}\n ]\n}}\n'.encode()


def shipped_bytes() -> bytes:
    """The vectors that ship in the package, as bytes."""
    return resources.files("tcbviz.conformance").joinpath("data/vectors.json").read_bytes()


def load() -> dict[str, Any]:
    """The vectors that ship in the package, parsed afresh: a document of the caller's own."""
    return json.loads(shipped_bytes())


@functools.cache
def shipped() -> dict[str, Any]:
    """The shipped vectors, parsed once per process (0.25 s for 3.8 MB) and shared: what the
    harness, the replay and the diagnosis read when given no document, and never change."""
    return load()


def schema() -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of the vectors file."""
    text = resources.files("tcbviz.conformance").joinpath("data/vectors.schema.json").read_text()
    return json.loads(text)
