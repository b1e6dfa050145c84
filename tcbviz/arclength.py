r"""Arc length of a TCB spline, and its inverse: how far along the curve, and when.

On segment :math:`i` with Hermite coefficients :math:`A, B, C, D` (eq 1 in powers of the
local parameter :math:`u = (t - t_i)/\Delta_i`), the velocity per unit of :math:`u` is
:math:`P'(u) = B + 2Cu + 3Du^2`, and the length travelled is

.. math::

    L_i(u) = \int_0^u |P'(v)|\,dv = \int_0^u \sqrt{q(v)}\,dv, \qquad
    q(v) = |P'(v)|^2, \text{ a quartic.}

:math:`\sqrt q` is analytic wherever :math:`q > 0`, so Gauss–Legendre quadrature converges
geometrically, at a rate set by how close the complex zeros of :math:`q` come to the
interval. They come close only near a minimum of :math:`q`: a key with :math:`\tau = 1`, a
cusp, a 1-D motion that turns back. So each segment is cut at the minima and maxima of
:math:`q` (the real roots in (0, 1) of the cubic :math:`q' = 2P'\cdot P''`), which leaves
pieces on which the speed is monotone, and a piece whose smallest speed is small next to
its largest is graded geometrically towards that end, halving the width until it is below
the distance to the nearest zero of :math:`q` (:math:`\sqrt{q_0/a}` for a quadratic
minimum :math:`q_0 + a(u-u_0)^2`, :math:`q_0/|q'|` at a sloping end). Every piece then gets a
16-point Gauss–Legendre rule, whose error on such a piece is far below float64 rounding.

Where the speed is exactly zero (:math:`q_0 = 0`), :math:`\sqrt q = |u - u_0|\,\sqrt{r(u)}`
with :math:`r > 0`: smooth on each side of the cut, so the rule is exact to rounding there
too. The pieces are kept in one table ordered along the curve, with the length accumulated
at each piece's start; :meth:`ArcLength.at` adds one Gauss–Legendre sum over the partial
piece, and :meth:`ArcLength.time_at` inverts it by safeguarded Newton iteration (Newton
steps on the monotone length, bisection when a step leaves the bracket).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

#: Nodes and weights of the 16-point Gauss–Legendre rule on [0, 1].
_X, _W = np.polynomial.legendre.leggauss(16)
NODES, WEIGHTS = (_X + 1.0) / 2.0, _W / 2.0
#: A piece may need grading when its smallest squared speed is below this share of its
#: largest (and then does when the nearest zero of q is closer than the piece is wide).
_GRADE_BELOW = 0.25
#: At most this many halvings towards a slow end (2**-60 of a segment is below float64's
#: resolution of u).
_MAX_LEVELS = 60
#: Safeguarded Newton iterations of the inverse, at most (a bisection step at least halves
#: the bracket, so 60 reach float64's resolution of u from any start).
_NEWTON_STEPS = 60
#: Queries per block, so that the (block, 16, d) temporaries stay small.
_CHUNK = 16384


def _critical_points(b: FloatArray, c: FloatArray, d: FloatArray) -> FloatArray:
    """Per segment, the real roots in (0, 1) of q'(u)/2 = P'(u)·P''(u), shape (m, 3), NaN
    where there is none; vectorised (companion matrices for the cubics, closed forms for the
    degenerate lower degrees), then polished by Newton steps on the cubic itself."""
    # P'·P'' = 18D·D u³ + 18C·D u² + (6B·D + 4C·C)u + 2B·C
    a3 = 18.0 * np.einsum("ij,ij->i", d, d)
    a2 = 18.0 * np.einsum("ij,ij->i", c, d)
    a1 = 6.0 * np.einsum("ij,ij->i", b, d) + 4.0 * np.einsum("ij,ij->i", c, c)
    a0 = 2.0 * np.einsum("ij,ij->i", b, c)
    scale = np.maximum.reduce([np.abs(a3), np.abs(a2), np.abs(a1), np.abs(a0)])
    tiny = 1e-13 * scale
    roots = np.full((len(a3), 3), np.nan)
    cubic = np.abs(a3) > tiny
    if cubic.any():
        p2, p1, p0 = (x[cubic] / a3[cubic] for x in (a2, a1, a0))
        companion = np.zeros((int(cubic.sum()), 3, 3))
        companion[:, 0, :] = np.stack([-p2, -p1, -p0], axis=1)
        companion[:, 1, 0] = companion[:, 2, 1] = 1.0
        found = np.linalg.eigvals(companion)
        real = np.abs(found.imag) <= 1e-7 * (1.0 + np.abs(found.real))
        roots[cubic] = np.where(real, found.real, np.nan)
    quadratic = ~cubic & (np.abs(a2) > tiny)
    if quadratic.any():
        qa, qb, qc = a2[quadratic], a1[quadratic], a0[quadratic]
        disc = qb * qb - 4.0 * qa * qc
        with np.errstate(invalid="ignore", divide="ignore"):
            root = np.sqrt(np.where(disc >= 0, disc, np.nan))
            big = -0.5 * (qb + np.copysign(root, qb))  # the stable pair of roots
            roots[quadratic, 0] = big / qa
            roots[quadratic, 1] = np.where(big != 0, qc / big, np.nan)
    linear = ~cubic & ~quadratic & (np.abs(a1) > tiny)
    roots[linear, 0] = -a0[linear] / a1[linear]
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        for _ in range(3):  # polish: each root of a well-separated cubic to the last bits
            u = roots
            f = ((a3[:, None] * u + a2[:, None]) * u + a1[:, None]) * u + a0[:, None]
            df = (3.0 * a3[:, None] * u + 2.0 * a2[:, None]) * u + a1[:, None]
            step = np.where(df != 0, f / df, 0.0)
            roots = np.where(np.abs(step) < 1e-3, u - step, u)
    return np.where((roots > 0.0) & (roots < 1.0), roots, np.nan)


def _speeds(b: FloatArray, c: FloatArray, d: FloatArray, u: FloatArray) -> FloatArray:
    """|P'(u)| for per-row coefficients ``(k, dim)`` and parameters ``(k, nodes)``: one
    coordinate at a time, so that the temporaries are ``(k, nodes)``."""
    square = np.zeros(u.shape)
    for j in range(b.shape[1]):
        v = b[:, j, None] + u * (2.0 * c[:, j, None] + (3.0 * d[:, j, None]) * u)
        square += v * v
    return np.sqrt(square)


class ArcLength:
    """The arc-length table of one spline (built by :class:`~tcbviz.TCBSpline` on first use).

    Parameters
    ----------
    coefficients : ndarray, shape (4, m, d)
        ``A, B, C, D`` of every segment, in powers of the local parameter, as
        :attr:`tcbviz.TCBSpline.coefficients` holds them but divided by ``2**exponent``.
    exponent : int
        The power of two by which lengths are scaled back (the spline's point scaling).
    """

    def __init__(self, coefficients: FloatArray, exponent: int) -> None:
        _, b, c, d = coefficients
        self._b, self._c, self._d = b, c, d
        self._exponent = exponent
        m = b.shape[0]
        # q(u) = |P'(u)|² per segment, highest power first, for the quadrature and the inverse
        self._quartic = np.stack(
            [
                9.0 * np.einsum("ij,ij->i", d, d),
                12.0 * np.einsum("ij,ij->i", c, d),
                4.0 * np.einsum("ij,ij->i", c, c) + 6.0 * np.einsum("ij,ij->i", b, d),
                4.0 * np.einsum("ij,ij->i", b, c),
                np.einsum("ij,ij->i", b, b),
            ]
        )
        # every segment cut at its critical points: edges 0, roots (sorted, NaN last), 1
        edges = np.sort(
            np.concatenate([np.zeros((m, 1)), _critical_points(b, c, d), np.ones((m, 1))], axis=1)
        )
        lo_all, hi_all = edges[:, :-1], edges[:, 1:]
        keep = np.isfinite(hi_all) & (hi_all > lo_all)
        seg_ = np.broadcast_to(np.arange(m)[:, None], keep.shape)[keep]
        lo_, hi_ = lo_all[keep], hi_all[keep]
        seg_, lo_, hi_ = self._graded(seg_, lo_, hi_)
        self.segment, self.start, self.stop = seg_, lo_, hi_
        lengths = self._integrate(seg_, lo_, hi_)
        # position of each piece along the curve: segment index + u (monotone)
        self.key = seg_ + lo_
        self.before = np.concatenate([[0.0], np.cumsum(lengths)])  # unit length at piece starts
        self.segments = m

    # -- construction -------------------------------------------------------------------

    def _graded(self, seg: FloatArray, lo: FloatArray, hi: FloatArray) -> tuple[FloatArray, ...]:
        """Split each piece whose slow end is near a zero of q into a geometric mesh."""
        b, c, d = self._b[seg], self._c[seg], self._d[seg]
        ends = np.stack([lo, hi], axis=1)
        q = _speeds(b, c, d, ends) ** 2
        slow_at_lo = q[:, 0] <= q[:, 1]
        q0 = np.minimum(q[:, 0], q[:, 1])
        q1 = np.maximum(q[:, 0], q[:, 1])
        # an exact zero (below (1e-17)² of the largest: √q0 shifts the length by less than
        # float64 resolves) needs no grading: √q = |u − u0|·|R(u)| is smooth on each side
        maybe = (q0 < _GRADE_BELOW * q1) & (q0 > 1e-34 * q1)
        if not maybe.any():
            return seg, lo, hi
        u0 = np.where(slow_at_lo, lo, hi)
        velocity = b + u0[:, None] * (2.0 * c + 3.0 * d * u0[:, None])
        acceleration = 2.0 * c + 6.0 * d * u0[:, None]
        slope = 2.0 * np.abs(np.einsum("ij,ij->i", velocity, acceleration))  # |q'(u0)|
        curvature = 2.0 * (np.einsum("ij,ij->i", acceleration, acceleration)  # q''(u0)
                           + np.einsum("ij,ij->i", velocity, 6.0 * d))  # fmt: skip
        with np.errstate(divide="ignore", invalid="ignore"):
            quadratic = np.sqrt(q0 / np.maximum(np.abs(curvature) / 2.0, 1e-300))
            linear = np.where(slope > 0, q0 / slope, np.inf)
        distance = np.minimum(quadratic, linear)
        width = hi - lo
        # the 16-point rule is exact to rounding while the zero of q lies half a piece's width
        # away or more: the Bernstein ellipse through it then has ρ ≥ 2.9, and ρ^-32 < 2e-15
        needs = maybe & (distance < width / 2)
        if not needs.any():
            return seg, lo, hi
        with np.errstate(divide="ignore"):
            levels = np.ceil(np.log2(width / np.maximum(distance, 1e-300))) + 1
        levels = np.where(needs, np.clip(levels, 1, _MAX_LEVELS), 0).astype(int)
        # piece k becomes levels[k] + 1 pieces: fractions [2^-(j+1), 2^-j] of its width from
        # its slow end u0, j = 0 .. levels-1, and the innermost [0, 2^-levels]
        graded = np.flatnonzero(needs)
        counts = levels[graded] + 1
        owner = np.repeat(graded, counts)
        j = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
        far = np.ldexp(1.0, -j)
        near = np.where(j == levels[owner], 0.0, np.ldexp(1.0, -(j + 1)))
        toward = np.where(slow_at_lo[owner], 1.0, -1.0)
        ends = u0[owner, None] + toward[:, None] * width[owner, None] * np.stack([near, far], axis=1)
        sub_lo, sub_hi = (
            np.clip(ends.min(axis=1), lo[owner], hi[owner]),
            np.clip(ends.max(axis=1), lo[owner], hi[owner]),
        )
        keep = sub_hi > sub_lo
        seg_ = np.concatenate([seg[~needs], seg[owner][keep]])
        lo_ = np.concatenate([lo[~needs], sub_lo[keep]])
        hi_ = np.concatenate([hi[~needs], sub_hi[keep]])
        order = np.lexsort((lo_, seg_))
        return seg_[order], lo_[order], hi_[order]

    def _integrate(self, seg: FloatArray, lo: FloatArray, hi: FloatArray) -> FloatArray:
        """Gauss–Legendre length of each piece ``[lo, hi]`` of segment ``seg`` (unit scale),
        from the exact speed |P'(u)|."""
        width = hi - lo
        u = lo[:, None] + width[:, None] * NODES
        return width * (_speeds(self._b[seg], self._c[seg], self._d[seg], u) @ WEIGHTS)

    def _integrate_fast(self, seg: FloatArray, lo: FloatArray, hi: FloatArray) -> FloatArray:
        """The same from each segment's quartic q(u) = |P'(u)|² (Horner): about twice as fast.

        Expanding |P'|² rounds q to a few ulps of its largest term, which near a zero of the
        speed can cost ~1e-13 of the length: good for the inverse's iterations, which end
        with a step on the exact speed, not for the lengths themselves.
        """
        width = hi - lo
        return width * (self._quartic_speed(seg, lo[:, None] + width[:, None] * NODES) @ WEIGHTS)

    def _quartic_speed(self, seg: FloatArray, u: FloatArray) -> FloatArray:
        q4, q3, q2, q1, q0 = self._quartic[:, seg]
        if u.ndim == 2:
            q4, q3, q2, q1, q0 = (x[:, None] for x in (q4, q3, q2, q1, q0))
        return np.sqrt(np.maximum((((q4 * u + q3) * u + q2) * u + q1) * u + q0, 0.0))

    # -- queries --------------------------------------------------------------------------

    @property
    def total(self) -> float:
        """The whole length."""
        return float(np.ldexp(self.before[-1], self._exponent))

    def at(self, segment: FloatArray, u: FloatArray) -> FloatArray:
        """Length from the start to parameter ``u`` of ``segment`` (flat arrays)."""
        out = np.empty(len(u))
        for a in range(0, len(u), _CHUNK):  # bounded temporaries: (chunk, 16, d) floats
            sl = slice(a, a + _CHUNK)
            piece = np.searchsorted(self.key, segment[sl] + u[sl], side="right") - 1
            piece = np.clip(piece, 0, len(self.key) - 1)
            partial = self._integrate(self.segment[piece], self.start[piece], u[sl])
            # at a piece's end (the last time) the table itself, so that length == arc_length(end)
            out[sl] = np.where(
                u[sl] >= self.stop[piece], self.before[piece + 1], self.before[piece] + partial
            )
        return np.ldexp(out, self._exponent)

    def time_at(self, s: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Segment and parameter ``u`` at which the length from the start is ``s`` (flat)."""
        target = np.ldexp(s, -self._exponent)
        piece = np.clip(np.searchsorted(self.before, target, side="right") - 1, 0, len(self.key) - 1)
        u = np.empty(len(target))
        for a in range(0, len(target), _CHUNK):
            sl = slice(a, a + _CHUNK)
            u[sl] = self._invert(piece[sl], target[sl])
        return self.segment[piece], u

    def _invert(self, piece: FloatArray, target: FloatArray) -> FloatArray:
        """Safeguarded Newton on the monotone length of each piece; only the unfinished go on."""
        seg, lo, hi = self.segment[piece], self.start[piece], self.stop[piece]
        rest = target - self.before[piece]
        whole = self.before[piece + 1] - self.before[piece]
        with np.errstate(divide="ignore", invalid="ignore"):
            share = np.clip(np.where(whole > 0, rest / whole, 0.0), 0.0, 1.0)
        u = lo + (hi - lo) * share  # the speed is monotone on a piece: a close first guess
        low, high = lo.copy(), hi.copy()
        active = np.flatnonzero(hi > lo)
        self.iterations = 0  # of the last block: reported by the benchmark
        for _ in range(_NEWTON_STEPS):
            if not active.size:
                break
            self.iterations += 1
            k = active
            f = self._integrate_fast(seg[k], lo[k], u[k]) - rest[k]
            low[k] = np.where(f <= 0, u[k], low[k])
            high[k] = np.where(f >= 0, u[k], high[k])
            speed = self._quartic_speed(seg[k], u[k])
            with np.errstate(divide="ignore", invalid="ignore"):
                step = u[k] - f / speed
            inside = (step > low[k]) & (step < high[k]) & np.isfinite(step)
            new = np.where(inside, step, 0.5 * (low[k] + high[k]))
            # done when the step is at the rounding level of u on this piece (f itself is only
            # known to a few ulps of the piece's length, so a |u|-relative test can stall)
            # or when f is at the noise of target - before[piece], a few ulps of the target
            resolved = 2.0**-50 * np.maximum(np.abs(new), hi[k] - lo[k])
            noise = 2.0**-50 * np.maximum(np.abs(target[k]), whole[k])
            quiet = np.abs(f) <= noise
            done = (np.abs(new - u[k]) <= resolved) | (high[k] - low[k] <= resolved) | quiet
            new = np.where(quiet, u[k], new)
            u[k] = new
            active = k[~done]
        # one Newton step on the exact speed, within the bracket: the lengths themselves come
        # from it (arc_length), so the inverse agrees with them to rounding
        # (a correction of a few ulps of the length: where f is already at the noise level, or
        # the speed so small that -f/speed would leap, u stays)
        f = self._integrate(seg, lo, u) - rest
        speed = _speeds(self._b[seg], self._c[seg], self._d[seg], u[:, None])[:, 0]
        with np.errstate(divide="ignore", invalid="ignore"):
            step = u - f / speed
        noise = 2.0**-50 * np.maximum(np.abs(target), whole)
        small = np.abs(step - u) <= 1e-6 * (hi - lo)
        keep = np.isfinite(step) & (step >= low) & (step <= high) & small & (np.abs(f) > noise)
        return np.where(keep, step, u)
