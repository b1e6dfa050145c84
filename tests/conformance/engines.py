"""Models of real engines' TCB splines, for the conformance harness and ``identify``.

Each model is written in our own words from a reading of the engine's source (the file is
named in its docstring and in the docs' "Check your implementation" table); none is the
engine's code. Each computes in the engine's own precision (``dtype``: float32 for the four
game and SDK engines), so the same model is also its engine's float64 build. Each is a
harness implementation (``CaseInputs -> Built``) and says which cases its engine cannot
express (given end tangents, speed matching, and loops where it has none).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from tcbviz.conformance import NotApplicable, Supports


class _Segments:
    """Eq (1) from per-segment tangents (per unit of the segment's own 0…1 parameter), the
    storage of every engine here, evaluated in ``dtype``."""

    def __init__(self, points, times, out_seg, in_seg, dtype, derivatives=True, tangents=True):
        self.P, self.t, self.out_seg, self.in_seg, self.dtype = points, times, out_seg, in_seg, dtype
        self.derivatives, self.exposed = derivatives, tangents

    def tangents(self):
        if not self.exposed:
            return None
        n = len(self.P)
        steps = np.diff(self.t)
        outgoing = np.zeros_like(self.P)
        incoming = np.zeros_like(self.P)
        for i in range(n):
            if i < len(steps):
                outgoing[i] = self.out_seg[i] / steps[i]
            if i > 0:
                incoming[i] = self.in_seg[i] / steps[i - 1]
        if len(steps) == n:  # closed: key 0's incoming is on the closing segment
            incoming[0] = self.in_seg[0] / steps[-1]
        return incoming, outgoing

    def evaluate(self, segment, t, order):
        if order and not self.derivatives:
            return None
        f, n = self.dtype, len(self.P)
        j = (segment + 1) % n
        t0, delta = self.t[segment], self.t[segment + 1] - self.t[segment]
        s = (f(t) - t0) / delta
        p0, p1, m0, m1 = self.P[segment], self.P[j], self.out_seg[segment], self.in_seg[j]
        one, two, three, six = f(1), f(2), f(3), f(6)
        if order == 0:
            h = ((two * s - three) * s * s + one, (three - two * s) * s * s,
                 ((s - two) * s + one) * s, (s - one) * s * s)  # fmt: skip
            return h[0] * p0 + h[1] * p1 + h[2] * m0 + h[3] * m1
        if order == 1:
            h = six * s * (s - one), six * s * (one - s), (three * s - f(4)) * s + one, (three * s - two) * s
            return (h[0] * p0 + h[1] * p1 + h[2] * m0 + h[3] * m1) / delta
        h = f(12) * s - six, six - f(12) * s, six * s - f(4), six * s - two
        return (h[0] * p0 + h[1] * p1 + h[2] * m0 + h[3] * m1) / (delta * delta)


def _read(inputs, dtype):
    """The case's numbers as the engine reads them, in its precision."""
    cast = [np.asarray(x, dtype=dtype) for x in (inputs.points, inputs.times)]
    dials = [np.asarray(x, dtype=dtype) for x in (inputs.tension, inputs.continuity, inputs.bias)]
    return (*cast, *dials)


def _no_given_tangents_or_matching(inputs, name):
    if inputs.ends == "tangents":
        raise NotApplicable(f"{name} takes no end tangents")
    if inputs.match_speed:
        raise NotApplicable(f"{name} has no speed matching (eqs 12-13)")


def _phantoms(P, t, closed, f):
    """Points and times with one neighbour added before and after (index i -> i + 1):
    the loop's wrap-around when closed, else the mirrored key one end step away
    (Doom 3's ``ValueForIndex`` and ``TimeForIndex`` beyond the ends)."""
    if closed:  # t has n + 1 entries: t[n] is the return to P[0]
        period = t[-1] - t[0]
        points = np.vstack([P[-1:], P, P[:2]])
        times = np.concatenate([[t[-2] - period], t, [t[1] + period]]).astype(f)
        return points, times
    points = np.vstack([f(2) * P[:1] - P[1:2], P, f(2) * P[-1:] - P[-2:-1]])
    times = np.concatenate([[t[0] - (t[1] - t[0])], t, [t[-1] + (t[-1] - t[-2])]]).astype(f)
    return points, times


# ---- id Software, Doom 3: neo/idlib/math/Curve.h, idCurve_KochanekBartelsSpline -------------

DOOM3_SUPPORTS = Supports(ends=("natural", "duplicate", "reflect", "closed"), match_speed=False)


def doom3(inputs: Any, dtype: Any = np.float32) -> _Segments:
    """``TangentsForIndex``: the outgoing tangent of key i on its segment is
    ``adj * (½(1-τ)(1+γ)(1+β) c₋ + ½(1-τ)(1-γ)(1-β) c₊)`` with
    ``adj = 2 Δᵢ / (t[i+1] - t[i-1])``, and the incoming one of key i+1 the same with that
    key's (1-γ)(1+β) and (1+γ)(1-β) and ``adj = 2 Δᵢ / (t[i+2] - t[i])``: the span rule.
    Beyond the ends (``BT_FREE``) the value is mirrored, ``P0 - (P1 - P0)``, one first step
    back; ``BT_CLOSED`` wraps. Everything in float."""
    _no_given_tangents_or_matching(inputs, "idCurve_KochanekBartelsSpline")
    f = dtype
    P, t, tau, gam, bet = _read(inputs, f)
    closed = inputs.ends == "closed"
    Q, T = _phantoms(P, t, closed, f)
    n, half, one, two = len(P), f(0.5), f(1), f(2)
    out_seg, in_seg = np.zeros_like(P), np.zeros_like(P)
    for i in range(n):  # key i is Q[i + 1]
        prev, here, nxt = Q[i], Q[i + 1], Q[i + 2]
        step_out, step_in = T[i + 2] - T[i + 1], T[i + 1] - T[i]
        slack = one - tau[i]
        adj = two * step_out / (T[i + 2] - T[i])
        s0 = half * adj * slack * (one + gam[i]) * (one + bet[i])
        s1 = half * adj * slack * (one - gam[i]) * (one - bet[i])
        out_seg[i] = s1 * (nxt - here) + s0 * (here - prev)
        adj = two * step_in / (T[i + 2] - T[i])
        s0 = half * adj * slack * (one - gam[i]) * (one + bet[i])
        s1 = half * adj * slack * (one + gam[i]) * (one - bet[i])
        in_seg[i] = s1 * (nxt - here) + s0 * (here - prev)
    return _Segments(P, t, out_seg, in_seg, f)


# ---- LightWave SDK, envelope.c (Ernie Wright; libs/picomodel/lwo/envelope.c) ---------------

LIGHTWAVE_SUPPORTS = Supports(ends=("natural", "duplicate", "reflect"), match_speed=False)


def lightwave(inputs: Any, dtype: Any = np.float32) -> _Segments:
    """``outgoing()`` and ``incoming()``, one envelope (channel) per coordinate: with a
    neighbour, ``Δᵢ / (t[i+1] - t[i-1])`` times the chords weighted by (1-τ)(1±γ)(1±β): the
    span rule. At the first key, with no previous one, the outgoing tangent is the next
    chord times (1-τ)(1-γ)(1-β) alone, and the last key's incoming the previous chord times
    (1-τ)(1-γ)(1+β): twice what a duplicated end point gives. ``evalEnvelope`` gives values
    only; envelopes do not loop (repeat is a behaviour outside the keys)."""
    _no_given_tangents_or_matching(inputs, "envelope.c")
    if inputs.ends == "closed":
        raise NotApplicable("LightWave envelopes do not close; repeat is a behaviour past the last key")
    f = dtype
    P, t, tau, gam, bet = _read(inputs, f)
    n, one = len(P), f(1)
    out_seg, in_seg = np.zeros_like(P), np.zeros_like(P)
    for i in range(n):
        slack = one - tau[i]
        if i < n - 1:
            a = slack * (one + gam[i]) * (one + bet[i])
            b = slack * (one - gam[i]) * (one - bet[i])
            d = P[i + 1] - P[i]
            if i > 0:
                share = (t[i + 1] - t[i]) / (t[i + 1] - t[i - 1])
                out_seg[i] = share * (a * (P[i] - P[i - 1]) + b * d)
            else:
                out_seg[i] = b * d
        if i > 0:
            a = slack * (one - gam[i]) * (one + bet[i])
            b = slack * (one + gam[i]) * (one - bet[i])
            d = P[i] - P[i - 1]
            if i < n - 1:
                share = (t[i] - t[i - 1]) / (t[i + 1] - t[i - 1])
                in_seg[i] = share * (b * (P[i + 1] - P[i]) + a * d)
            else:
                in_seg[i] = a * d
    return _Segments(P, t, out_seg, in_seg, f, derivatives=False)


# ---- lib3ds 2.0, lib3ds_track.c: pos_key_setup ------------------------------------------------

LIB3DS_SUPPORTS = Supports(ends=("natural", "duplicate", "reflect", "closed"), match_speed=False)


def lib3ds(inputs: Any, dtype: Any = np.float32) -> _Segments:
    """``pos_key_setup``: ``fp = Δ₋ / dt`` and ``fn = Δ₊ / dt`` with ``dt`` half the span,
    each then moved toward 1 by ``c = |γ|`` (``fp + c - c fp``); the incoming tangent ``ds``
    is ``½(1-τ)(1-γ)(1+β) fp`` times the previous chord plus ``½(1-τ)(1+γ)(1-β) fp`` times
    the next one, the outgoing ``dd`` the same with (1+γ)(1+β), (1-γ)(1-β) and ``fn``. An end
    key copies its one chord to the missing side, with ``fp = fn = 1``; a smooth track
    (``LIB3DS_SMOOTH``, its last key repeating the first) wraps. Frames are integers in
    lib3ds; the model takes the case's times as they are (an adapter scales them to frames)."""
    _no_given_tangents_or_matching(inputs, "lib3ds")
    f = dtype
    P, t, tau, gam, bet = _read(inputs, f)
    closed = inputs.ends == "closed"
    n, half, one, two = len(P), f(0.5), f(1), f(2)
    Q, T = _phantoms(P, t, closed, f)
    out_seg, in_seg = np.zeros_like(P), np.zeros_like(P)
    for i in range(n):
        has_prev, has_next = closed or i > 0, closed or i < n - 1
        fp = fn = one
        if has_prev and has_next:
            dt = half * (T[i + 2] - T[i])
            fp, fn = (T[i + 1] - T[i]) / dt, (T[i + 2] - T[i + 1]) / dt
            c = np.abs(gam[i])
            fp, fn = fp + c - c * fp, fn + c - c * fn
        cm, tm = one - gam[i], half * (one - tau[i])
        cp, bm = two - cm, one - bet[i]
        bp = two - bm
        delm = Q[i + 1] - Q[i] if has_prev else Q[i + 2] - Q[i + 1]
        delp = Q[i + 2] - Q[i + 1] if has_next else delm
        in_seg[i] = tm * cm * bp * fp * delm + tm * cp * bm * fp * delp
        out_seg[i] = tm * cp * bp * fn * delm + tm * cm * bm * fn * delp
    return _Segments(P, t, out_seg, in_seg, f, derivatives=False)


# ---- Westwood, WWMath (C&C Generals, released 2025): tcbspline.cpp, TCBSpline3DClass ---------

WESTWOOD_SUPPORTS = Supports(ends=("natural", "duplicate", "reflect"), match_speed=False)


def westwood(inputs: Any, dtype: Any = np.float32) -> _Segments:
    """``Update_Tangents``: an inner key's incoming tangent weights the next chord by
    ``½(1-τ)(1-γ)(1-β)`` and the previous one by ``½(1-τ)(1+γ)(1+β)``, its outgoing the next
    by ``½(1-τ)(1+γ)(1-β)`` and the previous by ``½(1-τ)(1-γ)(1+β)`` (eqs 6-7 with γ of the
    opposite sign), each times ``2Δ/(t[i+1] - t[i-1])`` of its side (the span rule). An end
    tangent is the end chord times ``¼(1-τ)((1+γ)(1-β) + (1-γ)(1+β))`` with key 0's dials at
    both ends, scaled by twice its step over the first plus the last step. The looping
    variant (its last key repeating the first) is not modelled. Positions only."""
    _no_given_tangents_or_matching(inputs, "TCBSpline3DClass")
    if inputs.ends == "closed":
        raise NotApplicable("TCBSpline3DClass loops only through a repeated first key")
    f = dtype
    P, t, tau, gam, bet = _read(inputs, f)
    n, half, quarter, one, two = len(P), f(0.5), f(0.25), f(1), f(2)
    out_seg, in_seg = np.zeros_like(P), np.zeros_like(P)
    slack0 = one - tau[0]
    end_weight = quarter * slack0 * ((one + gam[0]) * (one - bet[0]) + (one - gam[0]) * (one + bet[0]))
    first, last = t[1] - t[0], t[-1] - t[-2]
    out_seg[0] = end_weight * (P[1] - P[0]) * (two * first / (first + last))
    in_seg[-1] = end_weight * (P[-1] - P[-2]) * (two * last / (first + last))
    for i in range(1, n - 1):
        slack = one - tau[i]
        k0 = half * slack * (one - gam[i]) * (one - bet[i])
        k1 = half * slack * (one + gam[i]) * (one + bet[i])
        k2 = half * slack * (one + gam[i]) * (one - bet[i])
        k3 = half * slack * (one - gam[i]) * (one + bet[i])
        dp_in, dp_out = P[i] - P[i - 1], P[i + 1] - P[i]
        total = t[i + 1] - t[i - 1]
        in_seg[i] = (k0 * dp_out + k1 * dp_in) * (two * (t[i] - t[i - 1]) / total)
        out_seg[i] = (k2 * dp_out + k3 * dp_in) * (two * (t[i + 1] - t[i]) / total)
    return _Segments(P, t, out_seg, in_seg, f, derivatives=False)


# ---- Qt, QEasingCurve::addTCBSegment (src/corelib/tools/qeasingcurve.cpp, tcbToBezier) -------

QT_SUPPORTS = Supports(ends=("natural", "duplicate", "reflect"), match_speed=False)


def qt_tcb(inputs: Any) -> _Segments:
    """``tcbToBezier``: each segment's Bezier handles are eqs (6)-(7) with uniform steps,
    ``d_0 = ½(1-τ)((1+β)(1+γ) c₋ + (1-β)(1-γ) c₊)`` leaving a key and
    ``d_1 = ½(1-τ)((1+β)(1-γ) c₋ + (1-β)(1+γ) c₊)`` arriving, in the segment's own 0…1
    parameter; the first point takes β = -1 and the last β = +1 ("the outer tangent is not
    defined"), so their missing chord drops out. In qreal (double). Qt draws this path in the
    (progress, value) plane; the model gives it at each segment's parameter
    ``s = (t - tᵢ)/Δᵢ``, which is what ``toCubicSpline()`` holds."""
    _no_given_tangents_or_matching(inputs, "QEasingCurve")
    if inputs.ends == "closed":
        raise NotApplicable("a QEasingCurve runs from (0, 0) to (1, 1); it does not close")
    P, t = inputs.points, inputs.times
    tau, gam, bet = inputs.tension, inputs.continuity, inputs.bias.copy()
    bet[0], bet[-1] = -1.0, 1.0
    chords = np.diff(P, axis=0)
    zero = np.zeros_like(P[:1])
    prev = np.vstack([zero, chords])  # the first point's missing chord; its weight is (1+β) = 0
    nxt = np.vstack([chords, zero])  # the last point's; its weight is (1-β) = 0
    slack = (1 - tau)[:, None]
    g, b = gam[:, None], bet[:, None]
    out_seg = 0.5 * slack * ((1 + b) * (1 + g) * prev + (1 - b) * (1 - g) * nxt)
    in_seg = 0.5 * slack * ((1 + b) * (1 - g) * prev + (1 - b) * (1 + g) * nxt)
    return _Segments(P, t, out_seg, in_seg, np.float64)


# ---- controls: three.js CatmullRomCurve3, scipy's natural cubic spline ----------------------

THREEJS_SUPPORTS = Supports(
    ends=("natural", "duplicate", "reflect", "closed"), per_key_dials=False, match_speed=False
)


def threejs_catmullrom(inputs: Any) -> _Segments:
    """``CatmullRomCurve3`` with ``curveType 'catmullrom'`` and tension 0.5 (its default):
    each segment's tangents are half the chord around each key,
    ``tension * (x2 - x0)``, in the curve's own parameter, uniform over the points; open
    curves mirror the end points (``p0 = 2 P0 - P1``), closed ones wrap. It has no key times:
    sampled at the keys' times, each segment is stretched over its own duration. One tension
    for the curve, ``(1 - τ)/2``, and no continuity or bias: only γ = β = 0 and one τ apply.
    Positions only (``getTangent`` is a finite difference)."""
    _no_given_tangents_or_matching(inputs, "CatmullRomCurve3")
    tau = inputs.tension
    if np.any(inputs.continuity != 0) or np.any(inputs.bias != 0) or np.any(tau != tau[0]):
        raise NotApplicable("CatmullRomCurve3 has one tension and no continuity or bias")
    f = np.float64
    P, t = inputs.points, inputs.times
    Q, _ = _phantoms(P, t, inputs.ends == "closed", f)
    tangent = (1 - tau[0]) / 2 * (Q[2:] - Q[:-2])
    return _Segments(P, t, tangent, tangent, f, derivatives=False, tangents=False)


SCIPY_SUPPORTS = Supports(ends=("natural",), match_speed=False, per_key_dials=False)


def scipy_natural_cubic(inputs: Any) -> Any:
    """``scipy.interpolate.CubicSpline(times, points, bc_type='natural')``: a C2 cubic
    through the keys, no TCB at all (its tangents are one per key, the dials are ignored)."""
    from scipy.interpolate import CubicSpline

    if inputs.match_speed:
        raise NotApplicable("CubicSpline has no speed matching")
    spline = CubicSpline(inputs.times, inputs.points, bc_type="natural")

    class Built:
        def tangents(self):
            slopes = spline(inputs.times, 1)
            return slopes, slopes

        def evaluate(self, segment, t, order):
            if segment < len(inputs.times) - 2 and t == inputs.times[segment + 1]:
                t = float(np.nextafter(t, -np.inf))
            return spline(t, order)

    return Built()
