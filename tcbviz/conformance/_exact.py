r"""The note's equations in 200-bit arithmetic: the source of the conformance vectors' numbers.

This is a second implementation of the evaluator, written straight from the equations
rather than for speed, with :mod:`mpmath` numbers instead of float64. Every input of a case
is a float64, so it is an exact binary rational; every operation below but the square root
of eqs (12)–(13) is then exact to far beyond float64 (200 bits), and the expected outputs are
the true values of the mathematics rounded once to the nearest float64. They do not depend
on the CPU, on numpy or on the order of any float operation, and regenerating the vectors
on any machine gives the same bytes.

The conventions are those of :class:`tcbviz.TCBSpline` (see ``tcbviz.core._tangents`` and
``tcbviz.core._ends``); tests hold the two implementations to each other through the vectors.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import mpmath
from mpmath.libmp import to_float

#: Working precision in bits.
PRECISION = 200

Vector = list  # of mpmath.mpf, one per coordinate


def nearest_float(x: mpmath.mpf) -> float:
    """The float64 nearest to ``x`` (ties to even), not mpmath's default truncation.

    Rounded once, from ``x``'s own bits: never through an mpf of the current precision.
    """
    value = x._mpf_ if isinstance(x, mpmath.mpf) else mpmath.mpf(x)._mpf_  # ints: exact
    return to_float(value, rnd="n")


def _add(u: Vector, v: Vector) -> Vector:
    return [a + b for a, b in zip(u, v)]


def _sub(u: Vector, v: Vector) -> Vector:
    return [a - b for a, b in zip(u, v)]


def _scale(s: mpmath.mpf, v: Vector) -> Vector:
    return [s * a for a in v]


def _norm(v: Vector) -> mpmath.mpf:
    return mpmath.sqrt(sum(a * a for a in v))


@dataclass
class ExactSpline:
    """A TCB spline evaluated exactly (to :data:`PRECISION` bits), from float64 inputs.

    Parameters mirror :class:`tcbviz.TCBSpline`; ``ends`` is a name or a pair of tangents.
    """

    points: Sequence[Sequence[float]]
    times: Sequence[float]
    tension: Sequence[float]
    continuity: Sequence[float]
    bias: Sequence[float]
    rule: str
    ends: str | tuple[Sequence[float], Sequence[float]]
    match_speed: bool

    def __post_init__(self) -> None:
        with mpmath.workprec(PRECISION):
            self._build()

    # -- the tangents ---------------------------------------------------------------------
    def _build(self) -> None:
        mpf = mpmath.mpf
        P = [[mpf(x) for x in row] for row in self.points]
        t = [mpf(x) for x in self.times]
        n = len(P)
        closed = self.ends == "closed"
        given = None if isinstance(self.ends, str) else [[mpf(x) for x in v] for v in self.ends]
        incoming, outgoing = [], []
        for i in range(n):
            prev_point, prev_step, next_point, next_step = self._neighbours(P, t, i, closed)
            chord_prev, chord_next = _sub(P[i], prev_point), _sub(next_point, P[i])
            tin, tout = self._rule(i, chord_prev, chord_next, prev_step, next_step)
            incoming.append(tin)
            outgoing.append(tout)
        if self.match_speed:  # eqs (12)-(13)
            for i in range(n):
                li, lo = _norm(incoming[i]), _norm(outgoing[i])
                if li + lo > 0:
                    incoming[i], outgoing[i] = (
                        _scale(2 * lo / (li + lo), incoming[i]),
                        _scale(2 * li / (li + lo), outgoing[i]),
                    )
        if self.ends == "natural":  # second derivative zero at both ends (ends.natural_*)
            if n == 2:
                line = _scale(1 / (t[1] - t[0]), _sub(P[1], P[0]))
                outgoing[0], incoming[1] = line, list(line)
            else:
                outgoing[0] = _scale(
                    mpf(1) / 2, _sub(_scale(3 / (t[1] - t[0]), _sub(P[1], P[0])), incoming[1])
                )
                incoming[-1] = _scale(
                    mpf(1) / 2,
                    _sub(_scale(3 / (t[-1] - t[-2]), _sub(P[-1], P[-2])), outgoing[-2]),
                )
        elif given is not None:
            outgoing[0], incoming[-1] = given
        if not closed:  # the unused sides of the end keys: no value, by definition
            incoming[0] = outgoing[-1] = None
        self._P, self._t, self.incoming, self.outgoing = P, t, incoming, outgoing
        self._cubics: dict[int, tuple] = {}
        self._values: dict[tuple[int, float], tuple[Vector, Vector, Vector]] = {}
        self._scales: dict[int, mpmath.mpf] = {}

    def _neighbours(self, P, t, i, closed):
        """The previous and next point and step of key ``i`` (ends.neighbours)."""
        n = len(P)
        if closed:  # times has n + 1 entries: t[n] is the return to P[0]
            prev_point = P[(i - 1) % n]
            prev_step = t[i] - t[i - 1] if i > 0 else t[n] - t[n - 1]
            return prev_point, prev_step, P[(i + 1) % n], t[i + 1] - t[i]
        if i == 0:
            step = t[1] - t[0]
            phantom = P[0] if self.ends == "duplicate" else _sub(_scale(2, P[0]), P[1])
            return phantom, step, P[1], step
        if i == n - 1:
            step = t[-1] - t[-2]
            phantom = P[-1] if self.ends == "duplicate" else _sub(_scale(2, P[-1]), P[-2])
            return P[-2], step, phantom, step
        return P[i - 1], t[i] - t[i - 1], P[i + 1], t[i + 1] - t[i]

    def _rule(self, i, chord_prev, chord_next, dp, dn):
        """Eqs (6)-(11): the incoming and outgoing tangent of key ``i`` under ``rule``."""
        mpf = mpmath.mpf
        tau, gam, bet = (mpf(x[i]) for x in (self.tension, self.continuity, self.bias))
        a = (1 - tau) * (1 + gam) * (1 + bet)
        b = (1 - tau) * (1 - gam) * (1 - bet)
        c = (1 - tau) * (1 - gam) * (1 + bet)
        d = (1 - tau) * (1 + gam) * (1 - bet)
        vp, vn = _scale(1 / dp, chord_prev), _scale(1 / dn, chord_next)
        if self.rule == "eberly":  # eqs (10)-(11)
            half = mpf(1) / 2
            return (
                _scale(half, _add(_scale(c, vp), _scale(d, vn))),
                _scale(half, _add(_scale(a, vp), _scale(b, vn))),
            )
        span = dp + dn
        if self.rule == "kochanek-bartels":  # eqs (8)-(9), per-segment reading
            return (
                _scale(dn / (dp * span), _add(_scale(c, chord_prev), _scale(d, chord_next))),
                _scale(dp / (dn * span), _add(_scale(a, chord_prev), _scale(b, chord_next))),
            )
        if self.rule == "span":
            return (
                _scale(1 / span, _add(_scale(c, chord_prev), _scale(d, chord_next))),
                _scale(1 / span, _add(_scale(a, chord_prev), _scale(b, chord_next))),
            )
        if self.rule == "barry-goldman":
            return (
                _scale(1 / span, _add(_scale(c * dn, vp), _scale(d * dp, vn))),
                _scale(1 / span, _add(_scale(a * dn, vp), _scale(b * dp, vn))),
            )
        raise ValueError(f"rule must be a known rule; got {self.rule!r}")

    # -- eq (1) ---------------------------------------------------------------------------
    @property
    def segments(self) -> int:
        """The number of segments (``n - 1``, or ``n`` when closed)."""
        return len(self._t) - 1

    def evaluate(self, segment: int, time: float) -> tuple[Vector, Vector, Vector]:
        """Position, velocity and acceleration of ``segment``'s cubic, eq (1), at ``time``.

        ``time`` may be either end of the segment: at ``t[i+1]`` this is the limit from the
        left, the one-sided value a half-open evaluator never returns. The vectors' generator
        asks for the same values several times (to round them, and to compare the rules and
        the float32 inputs with them): each is computed once, and the same lists are returned
        again (treat them as read-only).
        """
        if (segment, time) not in self._values:
            with mpmath.workprec(PRECISION):
                p0, t0, delta, B, C, D = self._cubic(segment)
                s = (mpmath.mpf(time) - t0) / delta
                position = [p + s * (b + s * (c + s * e)) for p, b, c, e in zip(p0, B, C, D)]
                velocity = [(b + s * (2 * c + 3 * s * e)) / delta for b, c, e in zip(B, C, D)]
                acceleration = [(2 * c + 6 * s * e) / delta**2 for c, e in zip(C, D)]
            self._values[segment, time] = position, velocity, acceleration
        return self._values[segment, time]

    def _cubic(self, segment: int) -> tuple:
        """Eq (1)'s coefficients on ``segment`` in the local parameter ``s``: its start point
        and time, its step, and B, C, D of ``P0 + s B + s² C + s³ D``. Computed once per
        segment (a case is evaluated at many times on each), by the same operations at the
        same precision whenever they are computed, so keeping them changes no bit."""
        if segment not in self._cubics:
            n = len(self._P)
            p0, p1 = self._P[segment], self._P[(segment + 1) % n]
            t0, t1 = self._t[segment], self._t[segment + 1]
            delta = t1 - t0
            tout, tin = self.outgoing[segment], self.incoming[(segment + 1) % n]
            chord = _sub(p1, p0)
            B = _scale(delta, tout)
            C = _sub(_scale(3, chord), _scale(delta, _add(_scale(2, tout), tin)))
            D = _add(_scale(-2, chord), _scale(delta, _add(tout, tin)))
            self._cubics[segment] = (p0, t0, delta, B, C, D)
        return self._cubics[segment]

    def segment_scale(self, segment: int) -> mpmath.mpf:
        """The magnitude against which float64 evaluation error is measured (see the docs).

        ``max(|P_i|, |P_{i+1}|, Δ|T^O_i|, Δ|T^I_{i+1}|)`` (largest component): every term of
        eq (1) on the segment is at most a few times this.
        """
        if segment not in self._scales:
            with mpmath.workprec(PRECISION):
                self._scales[segment] = self._segment_scale(segment)
        return self._scales[segment]

    def _segment_scale(self, segment: int) -> mpmath.mpf:
        n = len(self._P)
        delta = self._t[segment + 1] - self._t[segment]
        parts = [
            *self._P[segment],
            *self._P[(segment + 1) % n],
            *(delta * x for x in self.outgoing[segment]),
            *(delta * x for x in self.incoming[(segment + 1) % n]),
        ]
        return max(abs(x) for x in parts)

    def key_scale(self, i: int) -> mpmath.mpf:
        """The magnitude of what key ``i``'s tangents are made of: chords over their steps."""
        with mpmath.workprec(PRECISION):
            closed = self.ends == "closed"
            prev_point, dp, next_point, dn = self._neighbours(self._P, self._t, i, closed)
            size = max(abs(x) for x in (*prev_point, *self._P[i], *next_point))
            parts = [size / min(dp, dn)]
            for tangent in (self.incoming[i], self.outgoing[i]):
                if tangent is not None:
                    parts.extend(abs(x) for x in tangent)
            return max(parts)
