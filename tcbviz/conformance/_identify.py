r"""Which TCB made this curve? The rule, the end condition and the dials that reproduce it.

A TCB curve is a cubic Hermite curve whose one-sided tangents at each key follow from the
neighbouring chords by eqs (6)–(11). Given those tangents (a key table), or dense samples of
the curve from which one cubic per segment is fitted, :func:`identify` solves, under each
of the four rules for uneven times and with and without eqs (12)–(13), for the τ, γ, β of
every key that reproduce the key's incoming and outgoing tangents, and reports how well
they do.

Per key the tangents are linear in the chord weights of eqs (6)–(7),
:math:`T^O = a\,u^O + b\,v^O` and :math:`T^I = c\,u^I + d\,v^I`, where the vectors
:math:`u, v` are the rule's multiples of the two chords. In 2-D and 3-D this gives four or
six equations for the three dials, so a rule that did not make the curve leaves a residual;
in 1-D it gives two, so the dials are a one-parameter family unless an assumption is named
(one dial fixed, or the same dials at every key, as VTK has them). The weights give the
dials back in closed form:

.. math::

    a + b + c + d = 4(1-τ),\qquad a + c = 2(1-τ)(1+β),\qquad a + d = 2(1-τ)(1+γ),

and a bounded least-squares step (scipy) polishes them on the full, nonlinear model (the
weights also obey :math:`ab = cd`, and eqs (12)–(13) rescale the tangents), with its exact
Jacobian (:mod:`._tangent_model`).

The verdict is honest about noise: each key's residual is compared with the noise floor of
the input (float32 or float64 rounding of the values, or the fitted cubics' own
uncertainty), a rule "fits" only within that floor, and rules whose residuals are within
noise of each other are reported as indistinguishable, not ranked.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from tcbviz.conformance._observed import IdentifyError, ObservedKeys
from tcbviz.conformance._tangent_model import (
    HYPOTHESES,
    basis,
    chords_around,
    dials_from_weights,
    jacobian_of,
    linear_model,
    predict_tangents,
)
from tcbviz.conformance._verdict import not_cubic, verdict_of
from tcbviz.core._ends import natural_end, natural_start
from tcbviz.core._tangents import RULES, lengths

FloatArray = NDArray[np.float64]
DIAL_NAMES = ("tension", "continuity", "bias")
#: What ``assume`` may name: a dial fixed at a value, or the same dials at every key.
ASSUMPTIONS = ("tension=VALUE", "continuity=VALUE", "bias=VALUE", "global")
_NOISE_FACTOR = 64.0  # how many input roundings a key's residual may hold and still "fit"


@dataclass
class Candidate:
    """One hypothesis (rule, speed matching) with the dials that fit best and how well."""

    rule: str
    match_speed: bool
    dials: FloatArray  # (k, 3): τ, γ, β of each interior key (or each key, when closed)
    residual: FloatArray  # (k,): each key's largest tangent error over its scale
    floor: FloatArray  # (k,): each key's noise floor on the same scale
    fits: bool = False
    note: str = ""

    @property
    def worst(self) -> float:
        """The largest residual over the noise floor: at most 1 when the rule fits."""
        return float(np.max(self.residual / self.floor))


@dataclass
class Identification:
    """The verdict of :func:`identify`, with every candidate and the end condition."""

    keys: ObservedKeys
    candidates: list[Candidate]
    indices: FloatArray  # the keys whose dials were solved for
    assume: dict[str, Any]
    ends: list[tuple[str, float, str]] = field(default_factory=list)  # (condition, residual, note)
    verdict: str = ""
    #: Fitting candidates that give these keys the very same tangents with the same dials: one
    #: curve under two names (with continuity 0 at every key, a C¹ rule and its match_speed).
    alike: list[list[Candidate]] = field(default_factory=list)

    @property
    def fitting(self) -> list[Candidate]:
        """The rules that fit; only when none does, the shipped readings that fit."""
        rules = [c for c in self.candidates if c.fits and c.rule in RULES]
        return rules or [c for c in self.candidates if c.fits]

    @property
    def one_curve(self) -> bool:
        """Whether several hypotheses fit and all of them are the same curve here."""
        fitting = self.fitting
        return len(fitting) > 1 and len(self.alike) == 1 and len(self.alike[0]) == len(fitting)

    def to_json(self) -> dict[str, Any]:
        """Everything, as plain JSON values (``tcbviz identify --json``)."""
        return {
            "verdict": self.verdict,
            "source": self.keys.source,
            "assume": self.assume,
            "keys": [int(i) for i in self.indices],
            "candidates": [
                {
                    "rule": c.rule,
                    "match_speed": c.match_speed,
                    "fits": c.fits,
                    "residual": float(np.max(c.residual)),
                    "noise_floor": float(np.min(c.floor)),
                    "dials": {name: [float(v) for v in c.dials[:, k]] for k, name in enumerate(DIAL_NAMES)},
                    "note": c.note,
                }
                for c in self.candidates
            ],
            "ends": [{"condition": e, "residual": r, "note": note} for e, r, note in self.ends],
        }

    def report(self) -> str:
        """The verdict, a line per candidate, the dials of the fitting rules, the ends."""
        lines = [self.verdict, "", f"{'rule':<17} {'match_speed':<12} {'residual':>10}  fits"]
        for c in sorted(self.candidates, key=lambda c: c.worst):
            # a residual within the noise floor is noise: its digits would differ by machine
            shown = f"< {float(np.max(c.floor)):.0e}" if c.fits else f"{float(np.max(c.residual)):.3g}"
            lines.append(
                f"{c.rule:<17} {c.match_speed!s:<12} {shown:>10}  "
                f"{'yes' if c.fits else 'no'}{'  ' + c.note if c.note else ''}"
            )
        for c in self.fitting:
            lines += ["", f"dials under {c.rule} (match_speed={c.match_speed}):"]
            lines.append(f"{'key':>5} {'t':>12} {'tension':>12} {'continuity':>12} {'bias':>12}")
            for index, row in zip(self.indices, c.dials):
                t = self.keys.times[int(index)]
                lines.append(
                    f"{int(index):>5} {t:>12.6g} "
                    + " ".join(f"{round(float(v), 9) + 0.0:>12.9f}" for v in row)
                )
        if self.ends:
            lines += ["", "ends:"]
            floor = float(np.max(self.candidates[0].floor))
            for name, r, note in self.ends:
                shown = "within the noise floor" if r <= floor else f"residual {r:.3g}"
                lines.append(f"  {name}: {shown}{'  (' + note + ')' if note else ''}")
        return "\n".join(lines)


def _parse_assume(assume: Sequence[str] | Mapping[str, Any] | None) -> dict[str, Any]:
    """The assumptions as ``{"global": True}`` and ``{dial: value}``, each checked: ``global``
    takes no value, a dial needs one (a decimal number in [-1, 1], the key files' grammar),
    and one dial given twice with two values is a contradiction, refused."""
    if assume is None:
        return {}
    if isinstance(assume, Mapping):
        pairs = [(str(k), v) for k, v in assume.items()]
    else:
        pairs = []
        for text in assume:
            name, sign, value = str(text).partition("=")
            pairs.append((name.strip(), value.strip() if sign else None))
    out: dict[str, Any] = {}
    for name, value in pairs:
        if name == "global":
            if value not in (None, True):
                raise IdentifyError(
                    f"assume: global takes no value (one set of dials for every key); got global={value}"
                )
            out["global"] = True
            continue
        if name not in DIAL_NAMES:
            raise IdentifyError(f"assume: unknown assumption {name!r}; use {', '.join(ASSUMPTIONS)}")
        number = _assumed_number(name, value)
        if name in out and out[name] != number:
            raise IdentifyError(
                f"assume: {name} is given twice, as {out[name]!r} and {number!r}; give one value"
            )
        out[name] = number
    return out


def _assumed_number(name: str, value: Any) -> float:
    """A dial's assumed value: a number in [-1, 1] (a string in the key files' grammar)."""
    import re

    from tcbviz.keyfile import NUMBER

    if (isinstance(value, str) and re.fullmatch(NUMBER, value) is not None) or (
        isinstance(value, (int, float)) and not isinstance(value, bool)
    ):
        number = float(value)
    else:
        raise IdentifyError(f"assume: {name} needs a value, as {name}=0; got {value!r}")
    if not -1.0 <= number <= 1.0:
        raise IdentifyError(f"assume: {name} must lie in [-1, 1]; got {number!r}")
    return number


#: A fit this close (over each key's scale) is rounding: the other starts are not tried.
_GOOD_START = 1e-10


def _fit(
    keys: ObservedKeys,
    rule: str,
    matched: bool,
    assume: dict[str, Any],
    around: tuple[FloatArray, ...],
    scale: FloatArray,
) -> tuple[FloatArray, FloatArray]:
    """Best dials (k, 3) and per-key residuals (over ``scale``) for one hypothesis."""
    from scipy.optimize import least_squares

    index = around[4]
    given_in, given_out = keys.incoming[index], keys.outgoing[index]
    m = len(index)
    # 1. the linear estimate: T^O = a u + b v and T^I = c u' + d v' in least squares
    u_out, v_out, u_in, v_in = basis(rule, around)
    start = np.zeros((m, 3))
    for k in range(m):
        ab = np.linalg.lstsq(np.stack([u_out[k], v_out[k]], axis=1), given_out[k], rcond=None)[0]
        cd = np.linalg.lstsq(np.stack([u_in[k], v_in[k]], axis=1), given_in[k], rcond=None)[0]
        start[k] = dials_from_weights(ab[0], ab[1], cd[0], cd[1])
    fixed = {DIAL_NAMES.index(n): v for n, v in assume.items() if n in DIAL_NAMES}
    free = [j for j in range(3) if j not in fixed]
    for j, value in fixed.items():
        start[:, j] = value
    shared = bool(assume.get("global"))
    if shared:
        start = np.repeat(np.median(start, axis=0, keepdims=True), m, axis=0)

    def unpack(theta: FloatArray) -> FloatArray:
        dials = start.copy()
        values = theta.reshape(1 if shared else m, len(free))
        dials[:, free] = values
        return dials

    if rule == "blended":  # its chord factors depend on |γ|: the rule itself, differenced

        def model(dials: FloatArray) -> tuple[FloatArray, FloatArray]:
            tin, tout = predict_tangents(rule, matched, dials, around)
            return tin / scale[:, None], tout / scale[:, None]

        derivative = None
    else:
        model, derivative = linear_model((u_out, v_out, u_in, v_in), matched, scale)
    target = np.concatenate([given_in, given_out], axis=1) / scale[:, None]

    def errors(theta: FloatArray) -> FloatArray:
        return (np.concatenate(model(unpack(theta)), axis=1) - target).ravel()

    theta0 = (start[:1] if shared else start)[:, free].ravel()
    theta = theta0
    if free:
        starts = [theta0]
        if shared or keys.values.shape[1] == 1:
            # one tangent per side and coordinate leaves the linear estimate underdetermined, and
            # it can land in a corner (tau = 1) where every tangent is zero and the gradient with
            # it: start from the middle too (which found every one of 160 random 1-D tables)
            starts.append(np.zeros_like(theta0))

        def worst(x: FloatArray) -> float:
            return float(np.abs(errors(x)).max())

        jacobian = jacobian_of(errors, derivative, unpack, m, free, shared)
        theta = np.clip(theta0, -1.0, 1.0)
        least = worst(theta)  # each candidate's error is computed once
        for start_theta in starts:
            inside = np.clip(start_theta, -1 + 1e-12, 1 - 1e-12)  # the solver keeps strictly inside
            solved = least_squares(
                errors, inside, jac=jacobian, bounds=(-1.0, 1.0), xtol=1e-15, ftol=1e-15, gtol=1e-15
            )
            # so a dial on the boundary (tau = 1, gamma = -1: the note's Figures 4-6) is reached
            # only by the linear estimate itself, or by a solution with its near-boundary dials snapped
            for candidate in (solved.x, np.where(np.abs(solved.x) > 1 - 1e-6, np.sign(solved.x), solved.x)):
                error = worst(candidate)
                if error < least:
                    theta, least = candidate, error
            if least < _GOOD_START:
                break  # a start that fits to rounding needs no other
    dials = unpack(theta)
    tin, tout = predict_tangents(rule, matched, dials, around)
    residual = np.maximum(np.abs(tin - given_in).max(axis=1), np.abs(tout - given_out).max(axis=1)) / scale
    return dials, residual


def _alike(
    fitting: list[Candidate], around: tuple[FloatArray, ...], floor: FloatArray, scale: FloatArray
) -> list[list[Candidate]]:
    """Groups of two or more fitting candidates that are one curve here: each one's dials give,
    under the other's rule and speed matching, the same tangents to the noise floor."""

    def same(a: Candidate, b: Candidate) -> bool:
        for dials in (a.dials, b.dials):
            ain, aout = predict_tangents(a.rule, a.match_speed, dials, around)
            bin_, bout = predict_tangents(b.rule, b.match_speed, dials, around)
            gap = np.maximum(np.abs(ain - bin_).max(axis=1), np.abs(aout - bout).max(axis=1)) / scale
            if np.any(gap > floor):
                return False
        return True

    groups: list[list[Candidate]] = []
    for candidate in fitting:
        home = next((g for g in groups if same(g[0], candidate)), None)
        if home is None:
            groups.append([candidate])
        else:
            home.append(candidate)
    return [g for g in groups if len(g) > 1]


def _end_conditions(
    keys: ObservedKeys, floor: float, scale0: float, scale1: float
) -> list[tuple[str, float, str]]:
    """What the first and last tangents say about the end condition (open curves)."""
    P, t = keys.values, keys.times
    start_t, end_t = keys.outgoing[0], keys.incoming[-1]
    natural = max(
        float(np.abs(natural_start(P[0], P[1], t[1] - t[0], keys.incoming[1]) - start_t).max()) / scale0,
        float(np.abs(natural_end(P[-2], P[-1], t[-1] - t[-2], keys.outgoing[-2]) - end_t).max()) / scale1,
    )
    found = [("natural", natural, "second derivative zero at both ends" if natural <= floor else "")]
    # duplicate and reflect give an end tangent along the first (last) chord: a multiple of it
    along = []
    for tangent, chord, scale in ((start_t, P[1] - P[0], scale0), (end_t, P[-1] - P[-2], scale1)):
        unit = chord / max(float(lengths(chord[None])[0, 0]), 1e-300)
        along.append(float(np.abs(tangent - (tangent @ unit) * unit).max()) / scale)
    parallel = max(along)
    found.append(
        (
            "duplicate or reflect",
            parallel,
            "end tangents along the end chords, as both phantom-key conditions give for some "
            "dials at the end keys; one tangent cannot fix three dials"
            if parallel <= floor
            else "",
        )
    )
    found.append(("tangents", 0.0, "given end tangents reproduce any ends: the values are the tangents"))
    return found


def _phantom_ends(
    keys: ObservedKeys, fit: Candidate, floor: float, end_scale: list[float]
) -> list[tuple[str, float, str]]:
    """With the dials known (one set for every key), duplicate and reflect predict the end tangents."""
    from types import SimpleNamespace

    from tcbviz.conformance._shipped import read

    n = len(keys.values)
    dials = tuple(np.full(n, float(v)) for v in fit.dials[0])
    found = []
    for ends, name in (("duplicate", "duplicate"), ("reflect", "reflect"), ("doubled", "doubled duplicate")):
        curve = read(
            SimpleNamespace(points=keys.values, times=keys.times), fit.rule, ends, dials, fit.match_speed
        )
        residual = max(
            float(np.abs(curve.outgoing[0] - keys.outgoing[0]).max()) / end_scale[0],
            float(np.abs(curve.incoming[-1] - keys.incoming[-1]).max()) / end_scale[1],
        )
        note = "the phantom end keys, with the dials of every other key" if residual <= floor else ""
        if ends == "doubled" and note:
            note = "twice the duplicate end's tangents, as LightWave's envelope.c gives the first key"
        found.append((name, residual, note))
    return found


def identify(
    keys: ObservedKeys,
    *,
    assume: Sequence[str] | Mapping[str, Any] | None = None,
) -> Identification:
    """Which of the four rules, with or without eqs (12)–(13), and which dials fit the keys.

    Parameters
    ----------
    keys : ObservedKeys
        From a key table (:meth:`tcbviz.conformance.ObservedKeys.of`) or from samples
        (:func:`tcbviz.conformance.keys_from_samples`).
    assume : sequence of str or mapping, optional
        ``"continuity=0"`` (any dial at a value) or ``"global"`` (the same dials at every key).
        1-D keys need one: their two tangents per key cannot fix three dials.

    Returns
    -------
    Identification
        ``verdict`` is one sentence: the rule that fits, that several fit and the keys cannot
        tell them apart, or that no rule does (not a TCB curve under any of the four rules).

    Raises
    ------
    IdentifyError
        If the keys are 1-D and no assumption fixes the dials.
    """
    assumptions = _parse_assume(assume)
    dim = keys.values.shape[1]
    n_fixed = sum(name in DIAL_NAMES for name in assumptions)
    if dim == 1 and not assumptions.get("global") and n_fixed == 0:
        raise IdentifyError(
            "1-D keys give two tangents per key for three dials, so every rule fits with a "
            "one-parameter family of dials; name an assumption: --assume continuity=0 (or "
            "tension=..., bias=...) or --assume global (one τ, γ, β for every key, as VTK has)"
        )
    around = chords_around(keys)
    index = around[4]
    P = keys.values
    velocity = np.concatenate(
        [np.abs(around[0] / around[2][:, None]), np.abs(around[1] / around[3][:, None])], axis=1
    ).max(axis=1)
    tangents = np.maximum(np.abs(keys.incoming[index]).max(axis=1), np.abs(keys.outgoing[index]).max(axis=1))
    scale = np.maximum(np.maximum(velocity, tangents), 1e-300)
    # the noise floor: the values' rounding carried into chords over steps, or the fits' own
    size = float(np.abs(P).max())
    step = np.minimum(around[2], around[3])
    rounding = keys.precision * (size / step + tangents)
    floor = _NOISE_FACTOR * rounding
    if keys.tangent_noise is not None:
        floor = np.maximum(floor, 8.0 * keys.tangent_noise[index])
    floor = np.maximum(floor / scale, 1e-13)
    candidates = []
    for rule in HYPOTHESES:
        for matched in (False, True):
            dials, residual = _fit(keys, rule, matched, assumptions, around, scale)
            candidate = Candidate(rule, matched, dials, residual, floor)
            candidate.fits = bool(np.all(residual <= floor)) and not not_cubic(keys)
            candidates.append(candidate)
    result = Identification(keys, candidates, index, assumptions)
    result.alike = _alike(result.fitting, around, floor, scale)
    if not keys.closed:
        end_scale = [
            max(float(np.abs((P[1] - P[0]) / (keys.times[1] - keys.times[0])).max()), 1e-300),
            max(float(np.abs((P[-1] - P[-2]) / (keys.times[-1] - keys.times[-2])).max()), 1e-300),
        ]
        result.ends = _end_conditions(keys, float(np.max(floor)), *end_scale)
        if assumptions.get("global") and (len(result.fitting) == 1 or result.one_curve):
            # one curve (under one name or several): its dials predict the phantom ends' tangents
            result.ends[1:2] = _phantom_ends(keys, result.fitting[0], float(np.max(floor)), end_scale)
    result.verdict = verdict_of(result)
    return result
