"""Arc length and its inverse: tcbviz against its peers, side by side, with their errors.

One 3-D curve of ``--keys`` keys (barry-goldman rule, natural ends, random τγβ, uneven
times), the curve the ``splines`` package's KochanekBartels draws too. Two jobs:

1. the cumulative length table at the keys;
2. ``--queries`` inverse queries: the time at which the arc length is s.

Peers, each timed on as much of the job as it finishes in reasonable time and scaled:

- ``splines.UnitSpeedAdapter`` (scipy ``quad`` per segment, ``bisect`` per query);
- ``scipy.integrate.quad`` per segment on the exact speed, and ``brentq`` on it per query;
- Romberg integration and bisection, written here the way Geometric Tools'
  ``ParametricCurve`` does it (``GetLength``: Romberg of order 8 per segment;
  ``GetTime``: bisection on the length, at most 1024 steps).

Each line gives the seconds, the ratio to tcbviz and the largest relative error of the
segment lengths against a 50-digit mpmath quadrature on the first ``--check`` segments.

Run: ``.venv/bin/python benchmarks/bench_arclength.py [--keys 10000] [--queries 1000000]``
"""

from __future__ import annotations

import argparse
import math
import time

import mpmath
import numpy as np
import splines
from scipy import integrate, optimize

from tcbviz import TCBSpline

mpmath.mp.dps = 50


def speed_function(spline: TCBSpline):
    """|dX/dt| at one time, from the segment's Hermite coefficients (a scalar Python call)."""
    _, b, c, d = spline.coefficients
    times = spline.times

    def speed(t: float, i: int) -> float:
        delta = times[i + 1] - times[i]
        u = (t - times[i]) / delta
        v = (b[i] + u * (2.0 * c[i] + 3.0 * d[i] * u)) / delta
        return math.sqrt(float(v @ v))

    return speed


def romberg(f, a: float, b: float, order: int = 8) -> float:
    """Romberg integration as Geometric Tools' RombergIntegral (order 8 by default)."""
    rom = [[0.0] * order for _ in range(2)]
    h = b - a
    rom[0][0] = 0.5 * h * (f(a) + f(b))
    p0 = 1
    for i0 in range(2, order + 1):
        total = sum(f(a + h * (i1 - 0.5)) for i1 in range(1, p0 + 1))
        rom[1][0] = 0.5 * (rom[0][0] + h * total)
        p2 = 4
        for i2 in range(1, i0):
            rom[1][i2] = (p2 * rom[1][i2 - 1] - rom[0][i2 - 1]) / (p2 - 1)
            p2 *= 4
        rom[0][:i0] = rom[1][:i0]
        p0 *= 2
        h *= 0.5
    return rom[0][order - 1]


def mp_segment(spline: TCBSpline, i: int):
    _, b, c, d = spline.coefficients
    unit = float(max(np.abs(b[i]).max(), np.abs(c[i]).max(), np.abs(d[i]).max()))
    B, C, D = ([mpmath.mpf(float(x)) / unit for x in v[i]] for v in (b, c, d))

    def speed(u):
        return mpmath.sqrt(sum((B[k] + 2 * C[k] * u + 3 * D[k] * u * u) ** 2 for k in range(3)))

    coefficients = [
        2 * sum(x * y for x, y in zip(B, C)),
        6 * sum(x * y for x, y in zip(B, D)) + 4 * sum(x * x for x in C),
        18 * sum(x * y for x, y in zip(C, D)),
        18 * sum(x * x for x in D),
    ]
    cuts = [
        mpmath.re(r)
        for r in mpmath.polyroots(coefficients, maxsteps=200, extraprec=200, asc=True)
        if abs(mpmath.im(r)) < mpmath.mpf(10) ** -30 and 0 < mpmath.re(r) < 1
    ]
    return unit * mpmath.quad(speed, [0, *sorted(cuts), 1])


def worst_error(lengths, exact) -> float:
    return max(float(abs(mpmath.mpf(float(x)) - e) / e) for x, e in zip(lengths, exact))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--keys", type=int, default=10_000)
    parser.add_argument("--queries", type=int, default=1_000_000)
    parser.add_argument("--check", type=int, default=20, help="segments checked against mpmath")
    args = parser.parse_args(argv)

    rng = np.random.default_rng(17)
    n = args.keys
    points = rng.normal(size=(n, 3)) * 10
    times = np.concatenate([[0.0], np.cumsum(rng.uniform(0.2, 2.0, n - 1))])
    tau, gamma, beta = (rng.uniform(-0.5, 0.5, n) for _ in range(3))
    spline = TCBSpline(points, times, tension=tau, continuity=gamma, bias=beta, rule="barry-goldman")
    exact = [mp_segment(spline, i) for i in range(args.check)]
    speed = speed_function(spline)

    # -- 1. the length table ------------------------------------------------------------
    rows = []
    start = time.perf_counter()
    fresh = TCBSpline(points, times, tension=tau, continuity=gamma, bias=beta, rule="barry-goldman")
    table = fresh.arc_length(times)
    ours = time.perf_counter() - start
    rows.append(("tcbviz (spline and table)", ours, 1.0, worst_error(np.diff(table)[: args.check], exact)))

    m = min(n - 1, 1000)  # the peers on the first m segments, scaled
    start = time.perf_counter()
    quad = [integrate.quad(speed, times[i], times[i + 1], args=(i,), epsabs=0, epsrel=1e-13, limit=200)[0]
            for i in range(m)]  # fmt: skip
    elapsed = (time.perf_counter() - start) * (n - 1) / m
    rows.append(("scipy quad per segment", elapsed, elapsed / ours, worst_error(quad[: args.check], exact)))

    start = time.perf_counter()
    rom = [romberg(lambda t, i=i: speed(t, i), times[i], times[i + 1]) for i in range(m)]
    elapsed = (time.perf_counter() - start) * (n - 1) / m
    rows.append(("Romberg order 8 (as GTE)", elapsed, elapsed / ours, worst_error(rom[: args.check], exact)))

    m_splines = min(n - 1, 300)
    small = splines.KochanekBartels(
        points[: m_splines + 1],
        list(times[: m_splines + 1]),
        tcb=list(zip(tau[1:m_splines], gamma[1:m_splines], beta[1:m_splines])),
        endconditions="natural",
    )
    start = time.perf_counter()
    adapter = splines.UnitSpeedAdapter(small)
    elapsed = (time.perf_counter() - start) * (n - 1) / m_splines
    peer_lengths = np.diff(adapter.grid)
    # the splines curve has its own natural ends: compare the interior segments only
    interior = [(peer_lengths[i], exact[i]) for i in range(1, min(args.check, m_splines - 1))]
    rows.append(
        (
            "splines UnitSpeedAdapter",
            elapsed,
            elapsed / ours,
            worst_error(*zip(*interior)) if interior else float("nan"),
        )
    )

    print(f"{n} keys in 3-D (barry-goldman, natural ends), segment lengths checked on {args.check} segments")
    print("\n1. cumulative length table")
    print(f"  {'':28}{'seconds':>10}{'x tcbviz':>10}{'max rel. error':>16}")
    for name, seconds, ratio, error in rows:
        print(f"  {name:28}{seconds:10.3f}{ratio:10.1f}{error:16.1e}")

    # -- 2. inverse queries -----------------------------------------------------------------
    total = spline.length
    s = rng.uniform(0, total, args.queries)
    start = time.perf_counter()
    t_ours = spline.time_at_length(s)
    ours = time.perf_counter() - start
    ours_error = float(np.abs(spline.arc_length(t_ours) - s).max() / total)
    inverse = [("tcbviz time_at_length", ours, 1.0, ours_error)]

    cumulative = np.concatenate([[0.0], np.cumsum(quad)])
    k = 300
    sample = rng.uniform(0, cumulative[-1], k)
    start = time.perf_counter()
    found = []
    for target in sample:
        i = int(np.searchsorted(cumulative, target, side="right") - 1)
        rest = target - cumulative[i]

        def residual(t, i=i, rest=rest):
            return integrate.quad(speed, times[i], t, args=(i,), epsabs=0, epsrel=1e-13)[0] - rest

        found.append((i, optimize.brentq(residual, times[i], times[i + 1], xtol=1e-15, rtol=1e-15)))
    elapsed = (time.perf_counter() - start) * args.queries / k
    error = max(abs(float(spline.arc_length(t)) - target) for (_, t), target in zip(found, sample)) / total
    inverse.append(("scipy quad + brentq", elapsed, elapsed / ours, error))

    romberg_cum = np.concatenate([[0.0], np.cumsum(rom)])
    k = 100
    sample = rng.uniform(0, romberg_cum[-1], k)
    start = time.perf_counter()
    found_r = []
    for target in sample:  # GTE GetTime: bisection on the Romberg length, at most 1024 steps
        i = int(np.searchsorted(romberg_cum, target, side="right") - 1)
        lo, hi, rest = times[i], times[i + 1], target - romberg_cum[i]
        for _ in range(1024):
            mid = 0.5 * (lo + hi)
            value = romberg(lambda t, i=i: speed(t, i), times[i], mid) - rest
            if abs(value) <= 1e-12 * total or hi - lo <= 1e-15 * abs(hi):
                break
            lo, hi = (mid, hi) if value < 0 else (lo, mid)
        found_r.append(mid)
    elapsed = (time.perf_counter() - start) * args.queries / k
    error = max(abs(float(spline.arc_length(t)) - target) for t, target in zip(found_r, sample)) / total
    inverse.append(("Romberg + bisection (as GTE)", elapsed, elapsed / ours, error))

    k = 30
    sample = rng.uniform(0, adapter.grid[-1], k)
    start = time.perf_counter()
    for target in sample:
        adapter._s2t(float(target))
    elapsed = (time.perf_counter() - start) * args.queries / k
    inverse.append(("splines UnitSpeedAdapter", elapsed, elapsed / ours, float("nan")))

    print(f"\n2. {args.queries:,} inverse queries (peers timed on a sample and scaled)")
    print(f"  {'':28}{'seconds':>10}{'x tcbviz':>10}{'max |s(t)-s|/L':>16}")
    for name, seconds, ratio, error in inverse:
        print(f"  {name:28}{seconds:10.3f}{ratio:10.1f}{error:16.1e}")
    print("\n(the splines UnitSpeedAdapter inverse is scipy's bisect on its own quad: its error is")
    print(" that of its own curve and is not comparable here; its lengths are in part 1)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
