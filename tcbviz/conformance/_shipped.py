"""Readings of TCB that shipped engines use and that are not among tcbviz's four rules.

The diagnosis (:mod:`tcbviz.conformance._diagnose`) tries these beside the rules. Each is
written here from the equations, as this module's docstrings say them, after reading the
engine's source (cited in the docs' "Check your implementation" table); none is any
engine's code.

- ``stretched``: eqs (6)–(7) as for uniform times, per segment, then stretched over the
  segment's own duration: :math:`T^O_i = \\tfrac12(a c_- + b c_+)/\\Delta_i`,
  :math:`T^I_i = \\tfrac12(c c_- + d c_+)/\\Delta_{i-1}`. A uniform spline whose key times
  were attached afterwards: three.js ``CatmullRomCurve3`` (``'catmullrom'``) sampled at the
  keys' times, Qt's ``QEasingCurve`` TCB segments.
- ``blended``: the span rule with each span factor :math:`2\\Delta/(\\Delta_{i-1}+\\Delta_i)`
  moved toward 1 by :math:`|\\gamma|` (:math:`f \\to |\\gamma| + (1-|\\gamma|) f`): lib3ds 2.0.
- ``doubled`` ends: the duplicate phantom's end tangents, twice over: an end tangent of
  :math:`b\\,c_+/\\Delta_0` under the span rule, LightWave's first key (``envelope.c``).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from tcbviz.core._ends import natural_end, natural_start, neighbours
from tcbviz.core._tangents import match_speed, tcb_weights

#: The readings the diagnosis may name as a rule, with how it says them.
READINGS = {
    "stretched": "a uniform spline stretched over the key times (eqs 6-7 per segment)",
    "blended": "span factors blended toward 1 by |continuity| (lib3ds)",
}
#: End conditions beyond tcbviz's own, with how the diagnosis says them.
EXTRA_ENDS = {"doubled": "duplicate ends with the end tangents doubled (LightWave's first key)"}


def stretched(nb: Any, w: Any) -> tuple:
    """The stretched reading as a tangent rule: eqs (6)-(7) per segment over its duration."""
    incoming = 0.5 * (w.c * nb.chord_prev + w.d * nb.chord_next) / nb.delta_prev[:, None]
    outgoing = 0.5 * (w.a * nb.chord_prev + w.b * nb.chord_next) / nb.delta_next[:, None]
    return incoming, outgoing


def blended(nb: Any, w: Any, continuity: Any) -> tuple:
    """lib3ds's reading: the span factors ``2Δ/(Δ₋ + Δ₊)`` moved toward 1 by ``|γ|``."""
    span = (nb.delta_prev + nb.delta_next)[:, None]
    strength = np.abs(continuity)[:, None]
    into = strength + (1 - strength) * 2 * nb.delta_prev[:, None] / span
    out_of = strength + (1 - strength) * 2 * nb.delta_next[:, None] / span
    incoming = 0.5 * into * (w.c * nb.chord_prev + w.d * nb.chord_next) / nb.delta_prev[:, None]
    outgoing = 0.5 * out_of * (w.a * nb.chord_prev + w.b * nb.chord_next) / nb.delta_next[:, None]
    return incoming, outgoing


def reading_tangents(reading: str, points: Any, times: Any, dials: tuple, ends: str) -> tuple:
    """Incoming and outgoing tangents (dX/dt) of ``reading`` under phantom or closed ends."""
    nb = neighbours(points, times, ends)
    w = tcb_weights(*dials)
    if reading == "stretched":
        return stretched(nb, w)
    if reading == "blended":
        return blended(nb, w, np.asarray(dials[1], dtype=np.float64))
    raise ValueError(f"reading must be one of {', '.join(READINGS)}; got {reading!r}")


def _ends_of_a_reading(inputs: Any, ends: str, incoming: Any, outgoing: Any) -> None:
    """Natural ends (second derivative zero) or given end tangents, in place."""
    P, t = np.asarray(inputs.points, dtype=np.float64), np.asarray(inputs.times, dtype=np.float64)
    if ends == "natural" and len(P) == 2:
        outgoing[0] = incoming[1] = (P[1] - P[0]) / (t[1] - t[0])
    elif ends == "natural":
        outgoing[0] = natural_start(P[0], P[1], t[1] - t[0], incoming[1])
        incoming[-1] = natural_end(P[-2], P[-1], t[-1] - t[-2], outgoing[-2])
    elif ends == "tangents":
        outgoing[0], incoming[-1] = inputs.end_tangents


def read(inputs: Any, rule: str, ends: str, dials: tuple, matched: bool) -> Any:
    """The curve of a case read with a shipped ``rule`` (a reading or one of tcbviz's rules)
    and ``ends`` (tcbviz's, or ``"doubled"``), as a :class:`~tcbviz.HermiteSpline`."""
    from tcbviz import HermiteSpline, TCBSpline

    closed = ends == "closed"
    phantom = "duplicate" if ends == "doubled" else ends
    if rule in READINGS:  # natural and given ends replace the (reflect) placeholders below
        incoming, outgoing = reading_tangents(rule, inputs.points, inputs.times, dials, phantom)
        if matched:
            incoming, outgoing = match_speed(incoming, outgoing)
        _ends_of_a_reading(inputs, ends, incoming, outgoing)
    else:
        base = TCBSpline(
            inputs.points, inputs.times, tension=dials[0], continuity=dials[1], bias=dials[2],
            rule=rule, match_speed=matched, ends=phantom,
        )  # fmt: skip
        incoming, outgoing = np.array(base.incoming), np.array(base.outgoing)
    if ends == "doubled":
        outgoing[0] *= 2
        incoming[-1] *= 2
    return HermiteSpline(inputs.points, inputs.times, incoming=incoming, outgoing=outgoing, closed=closed)
