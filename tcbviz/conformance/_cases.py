"""The catalogue of conformance cases: which keys, dials, rule, ends and speed rule each holds.

Each case isolates something a port of TCB gets wrong in practice, and its id says what:
``KEYS/RULE/ENDS/SPEED/DIALS``, e.g. ``wave5/span/reflect/matched/per-key``. The inputs are
chosen so that every value is a float64 read exactly from its decimal string.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field

from tcbviz.core._ends import END_CONDITIONS
from tcbviz.core._tangents import RULES

_WAVE = [[0.0, 0.0], [1.0, 2.0], [3.0, 1.0], [4.0, 4.0], [6.0, 0.0]]


@dataclass(frozen=True)
class KeySet:
    """Key positions and times, and what they test."""

    points: list[list[float]]
    times: list[float]
    about: str
    closed: bool = False


KEY_SETS: dict[str, KeySet] = {
    "wave5": KeySet(_WAVE, [0.0, 1.0, 3.5, 4.0, 7.0], "2-D, uneven steps 1, 2.5, 0.5, 3"),
    "uniform5": KeySet(_WAVE, [0.0, 1.0, 2.0, 3.0, 4.0], "2-D, unit steps: the four rules agree"),
    "two": KeySet([[0.0, 0.0], [2.0, 1.0]], [0.0, 1.5], "n = 2: one segment, both keys are ends"),
    "three": KeySet([[0.0, 0.0], [1.0, 1.0], [3.0, 0.0]], [0.0, 1.0, 4.0], "n = 3, steps 1 and 3"),
    "collinear": KeySet(
        [[0.0, 0.0], [2.0, 2.0], [1.0, 1.0], [3.0, 3.0]],
        [0.0, 1.0, 2.5, 3.0],
        "keys on one line that turns back on itself",
    ),
    "repeated": KeySet(
        [[0.0, 0.0], [1.0, 1.0], [1.0, 1.0], [2.0, 0.0], [3.0, 1.0]],
        [0.0, 1.0, 2.0, 3.5, 4.0],
        "two equal keys: a zero chord",
    ),
    "ratio1000": KeySet(
        [[0.0, 0.0], [1.0, 1.0], [2.0, -1.0], [3.0, 0.5], [4.0, 0.0]],
        [0.0, 1.0, 1001.0, 1002.0, 1003.0],
        "steps 1, 1000, 1, 1: step ratios of 10^3",
    ),
    "ratio-small": KeySet(
        [[0.0, 0.0], [1.0, 1.0], [1.5, -1.0], [3.0, 0.5]],
        [0.0, 1.0, 1.0009765625, 2.0009765625],
        "steps 1, 2^-10, 1: a short step between long ones",
    ),
    "line1d": KeySet([[0.0], [2.0], [1.0], [3.0], [2.5]], [0.0, 1.0, 3.0, 3.5, 5.0], "1-D, uneven"),
    "helix3d": KeySet(
        [[1.0, 0.0, 0.0], [0.0, 1.0, 0.5], [-1.0, 0.0, 1.25], [0.0, -1.0, 1.5], [1.0, 0.0, 2.5]],
        [0.0, 1.0, 2.5, 3.0, 4.5],
        "3-D, uneven",
    ),
    "huge": KeySet(
        [[x * 1e160 for x in row] for row in _WAVE],
        [0.0, 1.0, 3.5, 4.0, 7.0],
        "wave5 scaled by 1e160: squares of the coordinates overflow float64 (beyond about "
        "1.3e154 they do), so a norm taken as sqrt(x*x + y*y) is infinite",
    ),
    "tiny": KeySet(
        [[x * 1e-160 for x in row] for row in _WAVE],
        [0.0, 1.0, 3.5, 4.0, 7.0],
        "wave5 scaled by 1e-160: squares of the coordinates are subnormal (below about "
        "1.5e-154 they are), so a norm taken as sqrt(x*x + y*y) keeps a few bits only",
    ),
    "huge32": KeySet(
        [[x * 1e30 for x in row] for row in _WAVE],
        [0.0, 1.0, 3.5, 4.0, 7.0],
        "wave5 scaled by 1e30: within float32, but squares of the coordinates overflow it "
        "(beyond about 1.8e19 they do), so a float32 norm taken as sqrt(x*x + y*y) is infinite",
    ),
    "tiny32": KeySet(
        [[x * 1e-30 for x in row] for row in _WAVE],
        [0.0, 1.0, 3.5, 4.0, 7.0],
        "wave5 scaled by 1e-30: within float32, but squares of the coordinates underflow it "
        "(below about 1.1e-19 they do), so a float32 norm taken as sqrt(x*x + y*y) is zero",
    ),
    "closed2": KeySet([[0.0, 0.0], [2.0, 1.0]], [0.0, 1.0, 3.0], "a closed curve of two keys", True),
    "closed3": KeySet(
        [[0.0, 0.0], [2.0, 1.0], [1.0, 3.0]], [0.0, 1.0, 3.0, 3.5], "a closed curve of three keys", True
    ),
    "closed5": KeySet(
        _WAVE, [0.0, 1.0, 3.5, 4.0, 7.0, 8.0], "wave5 closed, back to the first key at t = 8", True
    ),
}

#: Per-key dials: (τ, γ, β) cycled over the keys.
_PER_KEY = [(0.5, -0.3, 0.2), (-0.6, 0.4, -0.1), (0.25, 0.75, -0.5), (0.0, -0.8, 0.6), (-0.25, 0.1, 0.9)]
_MIXED_EXTREMES = [(-1.0, 1.0, 0.0), (1.0, 0.0, -1.0), (0.0, -1.0, 1.0), (0.5, 1.0, -1.0), (-1.0, -1.0, 1.0)]
DIALS: dict[str, tuple[str, list[tuple[float, float, float]]]] = {
    "zero": ("τ = γ = β = 0 at every key (Catmull–Rom)", [(0.0, 0.0, 0.0)]),
    "global": ("one τ = 0.2, γ = 0.3, β = -0.4 for every key, as VTK has them", [(0.2, 0.3, -0.4)]),
    "per-key": ("a different τ, γ, β at every key", _PER_KEY),
    "tension+1": ("τ = +1 at every key: zero tangents", [(1.0, 0.0, 0.0)]),
    "tension-1": ("τ = -1 at every key", [(-1.0, 0.0, 0.0)]),
    "continuity+1": ("γ = +1 at every key", [(0.0, 1.0, 0.0)]),
    "continuity-1": ("γ = -1 at every key", [(0.0, -1.0, 0.0)]),
    "bias+1": ("β = +1 at every key: tangents from the previous chord only", [(0.0, 0.0, 1.0)]),
    "bias-1": ("β = -1 at every key: tangents from the next chord only", [(0.0, 0.0, -1.0)]),
    "extremes": ("τ, γ, β at -1, 0 and +1, mixed over the keys", _MIXED_EXTREMES),
}

_GIVEN = ([0.5, -1.0, 0.25], [1.0, 0.25, -0.5])  # end tangents, dX/dt, cut to the dimension


@dataclass(frozen=True)
class Case:
    """One case's inputs; ``tcbviz.conformance._vectors`` adds the expected outputs."""

    keys: str
    rule: str
    ends: str
    match_speed: bool
    dials: str
    points: list[list[float]] = field(repr=False)
    times: list[float] = field(repr=False)
    tension: list[float] = field(repr=False)
    continuity: list[float] = field(repr=False)
    bias: list[float] = field(repr=False)
    end_tangents: tuple[list[float], list[float]] | None = field(repr=False)

    @property
    def id(self) -> str:
        speed = "matched" if self.match_speed else "free"
        return f"{self.keys}/{self.rule}/{self.ends}/{speed}/{self.dials}"


def _case(keys: str, rule: str, ends: str, match_speed: bool, dials: str) -> Case:
    key_set = KEY_SETS[keys]
    n, dim = len(key_set.points), len(key_set.points[0])
    values = DIALS[dials][1]
    per_key = [values[i % len(values)] for i in range(n)]
    given = None
    if ends == "tangents":
        size = max(abs(x) for row in key_set.points for x in row)
        given = tuple([x * size for x in v[:dim]] for v in _GIVEN)
    return Case(
        keys,
        rule,
        ends,
        match_speed,
        dials,
        points=key_set.points,
        times=key_set.times,
        tension=[d[0] for d in per_key],
        continuity=[d[1] for d in per_key],
        bias=[d[2] for d in per_key],
        end_tangents=given,
    )


OPEN_ENDS = (*(e for e in END_CONDITIONS if e != "closed"), "tangents")


def catalogue() -> Iterator[Case]:
    """Every case, in a fixed order."""
    for rule in RULES:
        # the full matrix on one uneven 2-D curve: every end condition, speed rule, dials
        for ends in OPEN_ENDS:
            for match in (False, True):
                for dials in ("per-key", "global"):
                    yield _case("wave5", rule, ends, match, dials)
        for keys in ("closed5", "closed2", "closed3"):
            for match in (False, True):
                for dials in ("per-key", "global"):
                    if keys != "closed5" and dials == "global":
                        continue
                    yield _case(keys, rule, "closed", match, dials)
        # geometry and magnitude, under the two end conditions every tool has in some form
        for keys in (
            "uniform5", "two", "three", "collinear", "repeated", "ratio1000", "ratio-small",
            "line1d", "helix3d", "huge", "tiny",
        ):  # fmt: skip
            for ends in ("natural", "tangents"):
                yield _case(keys, rule, ends, False, "global")
        for keys in ("collinear", "repeated", "helix3d", "huge", "tiny", "huge32", "tiny32"):
            yield _case(keys, rule, "natural", True, "per-key")
        for ends in ("duplicate", "reflect"):
            yield _case("two", rule, ends, False, "global")
        # the dials at the ends of their range, under every end condition (a tool with one
        # fixed end condition meets them there too)
        for dials in (
            "zero", "tension+1", "tension-1", "continuity+1", "continuity-1", "bias+1", "bias-1",
            "extremes",
        ):  # fmt: skip
            for ends in OPEN_ENDS:
                yield _case("wave5", rule, ends, False, dials)
            yield _case("closed5", rule, "closed", False, dials)
        yield _case("wave5", rule, "duplicate", True, "extremes")
