r"""Arc length of a TCB spline, and its inverse: how far along the curve, and when.

On segment :math:`i` with Hermite coefficients :math:`A, B, C, D` (eq 1 in powers of the
local parameter :math:`u = (t - t_i)/\Delta_i`), the velocity per unit of :math:`u` is
:math:`P'(u) = B + 2Cu + 3Du^2`, and the length travelled is

.. math::

    L_i(u) = \int_0^u |P'(v)|\,dv = \int_0^u \sqrt{q(v)}\,dv, \qquad
    q(v) = |P'(v)|^2, \text{ a quartic.}

:math:`\sqrt q` is analytic except at the zeros of :math:`q`, its branch points, so
Gauss–Legendre quadrature converges geometrically, at a rate set by how close those zeros
come to the interval: on a piece that lies at least half its width from every zero, the
Bernstein ellipse through the nearest zero has :math:`\rho \ge 1 + \sqrt 2 \approx 2.41`
(the worst place is straight above the piece's middle), so a 16-point rule errs by at most
about :math:`\rho^{-32} \approx 6\cdot 10^{-13}` of the piece's length, and measured by
at most :math:`5\cdot 10^{-15}` (a pair of zeros at :math:`0.5 \pm 0.501i`). Zeros come close near a key
with :math:`\tau = 1`, a cusp, a 1-D motion that turns back, a sharp continuity corner; and,
less visibly, as complex pairs :math:`x \pm iy` beside a stretch of low speed.

So each segment is cut using all four roots of its quartic (batched companion matrices):
for a root at distance :math:`\delta < 1/2` from its nearest point :math:`g` of [0, 1], at
:math:`g` and at :math:`g \pm \delta 3^k`, :math:`k = 0, 1, \dots`; each piece is then at least
half its width from that root. An exact double real root (:math:`\delta = 0`: the speed is
zero there) needs only the cut, since :math:`\sqrt q = |u - x|\,\sqrt{r(u)}` is smooth on each
side. (A first version cut only at the speed's real minima and missed a complex pair beside
a zero-speed key; the browser port's independent quadrature found it.)

The pieces are kept in one table ordered along the curve, with the length accumulated at
each piece's start; ``ArcLength.at`` adds one Gauss–Legendre sum over the partial piece,
and ``ArcLength.time_at`` inverts it by safeguarded Newton iteration (Newton steps on the
monotone length, bisection when a step leaves the bracket), ending with one step on the
exact speed.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

#: Nodes and weights of the 16-point Gauss–Legendre rule on [0, 1].
_X, _W = np.polynomial.legendre.leggauss(16)
NODES, WEIGHTS = (_X + 1.0) / 2.0, _W / 2.0
#: Safeguarded Newton iterations of the inverse, at most (a bisection step at least halves
#: the bracket, so 60 reach float64's resolution of u from any start).
_NEWTON_STEPS = 60
#: Queries per block, so that the (block, 16, d) temporaries stay small.
_CHUNK = 16384


def _quartic_roots(quartic: FloatArray) -> NDArray[np.complex128]:
    """The complex roots of each segment's q(u) = q4 u⁴ + ... + q0, shape (m, 4), NaN where the
    degree is lower: companion matrices, all segments at once, with the degenerate degrees
    (no cubic term in the speed, a straight segment) handled by the same eigenvalue route."""
    q = quartic.T  # (m, 5), highest power first
    m = q.shape[0]
    scale = np.abs(q).max(axis=1)
    roots = np.full((m, 4), np.nan + 0j)
    for degree in (4, 3, 2):
        lead = q[:, 4 - degree]
        higher = np.abs(q[:, : 4 - degree]).max(axis=1) if degree < 4 else np.zeros(m)
        rows = (np.abs(lead) > 1e-13 * scale) & (higher <= 1e-13 * scale)
        if not rows.any():
            continue
        monic = q[rows, 4 - degree + 1 :] / lead[rows, None]  # (k, degree)
        companion = np.zeros((int(rows.sum()), degree, degree))
        companion[:, 0, :] = -monic
        companion[:, np.arange(1, degree), np.arange(degree - 1)] = 1.0
        roots[rows, :degree] = np.linalg.eigvals(companion)
    return roots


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
        seg_, lo_, hi_ = self._pieces(m)
        self.segment, self.start, self.stop = seg_, lo_, hi_
        lengths = self._integrate(seg_, lo_, hi_)
        # position of each piece along the curve: segment index + u (monotone)
        self.key = seg_ + lo_
        self.before = np.concatenate([[0.0], np.cumsum(lengths)])  # unit length at piece starts

    # -- construction -------------------------------------------------------------------

    def _pieces(self, m: int) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Cut every segment so that each piece lies at least its own width from every zero
        of q, where √q has its branch points.

        The zeros of the quartic q come in conjugate pairs x ± iy (or as double real roots,
        y = 0, where the speed is exactly zero). For each with distance δ = |(x, y) − g| < 1/2
        from its nearest point g = clip(x, 0, 1), the segment is cut at g and at g ± δ·3^k,
        k = 0, 1, ... up to the segment's ends; then every piece is at least half its width
        from that zero (the Bernstein ellipse through it has ρ ≥ 1 + √2 ≈ 2.41). An exact
        double root (δ = 0) is cut at only: there √q = |u − x|·√r(u) is smooth on each side.
        """
        roots = _quartic_roots(self._quartic)  # (m, 4) complex, NaN where there is none
        x = np.clip(roots.real, 0.0, 1.0)
        delta = np.abs(roots - x)
        near = np.isfinite(delta) & (delta < 0.5)
        owners, marks = [np.arange(m), np.arange(m)], [np.zeros(m), np.ones(m)]
        segs, centres, scales = np.nonzero(near)[0], x[near], delta[near]
        owners.append(segs)
        marks.append(centres)
        graded = scales > 0
        segs, centres, scales = segs[graded], centres[graded], scales[graded]
        if len(scales):
            # δ·3^k from δ up to 1: the piece [g + δ3^k, g + δ3^(k+1)] is 2δ3^k wide and at
            # least δ3^k, half its width, from the root, so ρ ≥ 1 + √2 (at most
            # 38 levels: δ below 3^-38 ≈ 2^-60 is below u's resolution)
            scales = np.maximum(scales, 3.0**-38)
            levels = np.ceil(np.log(1.0 / scales) / np.log(3.0)).astype(int) + 1
            owner = np.repeat(np.arange(len(scales)), levels)
            k = np.arange(levels.sum()) - np.repeat(np.cumsum(levels) - levels, levels)
            step = scales[owner] * 3.0**k
            for sign in (-1.0, 1.0):
                points = centres[owner] + sign * step
                inside = (points > 0.0) & (points < 1.0)
                owners.append(segs[owner][inside])
                marks.append(points[inside])
        seg_all, mark_all = np.concatenate(owners), np.concatenate(marks)
        order = np.lexsort((mark_all, seg_all))
        seg_all, mark_all = seg_all[order], mark_all[order]
        same = (seg_all[1:] == seg_all[:-1]) & (mark_all[1:] > mark_all[:-1])
        return seg_all[:-1][same], mark_all[:-1][same], mark_all[1:][same]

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
        for _ in range(_NEWTON_STEPS):
            if not active.size:
                break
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
