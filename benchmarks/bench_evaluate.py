"""Time tcbviz against its peers in one run and print the ratios.

Builds a 2-D spline with 1,000 keys at non-uniform times and evaluates it at 10⁶ sorted
times with: tcbviz.TCBSpline; scipy's PPoly on the same segments; and the ``splines``
package's KochanekBartels (same curve: the barry-goldman rule with natural ends).

Run: ``.venv/bin/python benchmarks/bench_evaluate.py [--points N] [--repeat R]``
"""

from __future__ import annotations

import argparse
import os
import platform
import time
from collections.abc import Callable

import numpy as np
import scipy
import splines
from scipy.interpolate import PPoly

import tcbviz
from tcbviz import TCBSpline
from tcbviz.core._hermite import power_coefficients


def best_of(function: Callable[[], object], repeat: int) -> float:
    """The fastest of ``repeat`` wall-clock timings, in seconds."""
    timings = []
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        timings.append(time.perf_counter() - start)
    return min(timings)


def best_of_interleaved(
    first: Callable[[], object], second: Callable[[], object], repeat: int
) -> tuple[float, float]:
    """The fastest of ``repeat`` timings of each, taken in alternation and in alternating order
    (ABBA), so that a change in the machine's load, and whatever the previous call left in the
    caches and the allocator, reach both alike."""
    a, b = [], []
    for k in range(repeat):
        pairs = ((first, a), (second, b)) if k % 2 == 0 else ((second, b), (first, a))
        for function, timings in pairs:
            start = time.perf_counter()
            function()
            timings.append(time.perf_counter() - start)
    return min(a), min(b)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--keys", type=int, default=1000)
    parser.add_argument("--points", type=int, default=1_000_000)
    parser.add_argument("--repeat", type=int, default=15)
    parser.add_argument(
        "--splines-points",
        type=int,
        default=None,
        help="evaluate splines at fewer points and scale (default: all)",
    )
    args = parser.parse_args(argv)

    rng = np.random.default_rng(2003)
    keys = rng.normal(size=(args.keys, 2))
    times = np.concatenate([[0.0], np.cumsum(rng.uniform(0.5, 1.5, args.keys - 1))])
    tau, gamma, beta = (rng.uniform(-0.5, 0.5, args.keys) for _ in range(3))
    t = np.linspace(times[0], times[-1], args.points)

    ours = TCBSpline(keys, times, tension=tau, continuity=gamma, bias=beta, rule="barry-goldman")
    coefficients = power_coefficients(ours.coefficients, np.diff(times))
    ppoly = PPoly(coefficients, times, extrapolate=False)
    tcb = list(zip(tau[1:-1], gamma[1:-1], beta[1:-1]))
    peer = splines.KochanekBartels(keys, list(times), tcb=tcb, endconditions="natural")

    n_splines = args.splines_points or args.points
    t_splines = t[:: max(1, args.points // n_splines)][:n_splines]
    check = slice(None, None, max(1, args.points // 1000))
    agree_ppoly = np.abs(ours(t[check]) - ppoly(t[check])).max()
    agree_splines = np.abs(ours(t_splines[:1000]) - peer.evaluate(t_splines[:1000])).max()

    build = {
        "tcbviz": best_of(
            lambda: TCBSpline(keys, times, tension=tau, continuity=gamma, bias=beta, rule="barry-goldman"),
            args.repeat,
        ),
        "scipy PPoly": best_of(lambda: PPoly(coefficients, times, extrapolate=False), args.repeat),
        "splines": best_of(
            lambda: splines.KochanekBartels(keys, list(times), tcb=tcb, endconditions="natural"),
            max(1, args.repeat // 2),
        ),
    }
    ours_time, ppoly_time = best_of_interleaved(lambda: ours(t), lambda: ppoly(t), args.repeat)
    evaluate = {
        "tcbviz": ours_time,
        "scipy PPoly": ppoly_time,
        "splines": best_of(lambda: peer.evaluate(t_splines), 1) * args.points / len(t_splines),
    }

    print(
        f"tcbviz {tcbviz.__version__}, numpy {np.__version__}, scipy {scipy.__version__}, "
        f"splines {splines.__version__ if hasattr(splines, '__version__') else '?'}, "
        f"Python {platform.python_version()}, {os.cpu_count()} cores"
    )
    print(
        f"{args.keys} keys in 2-D, {args.points:,} evaluation times (sorted); best of "
        f"{args.repeat}; splines timed on {len(t_splines):,} points and scaled"
    )
    print(f"agreement: |tcbviz - PPoly| = {agree_ppoly:.1e}, |tcbviz - splines| = {agree_splines:.1e}")
    print()
    print(f"{'':14}{'build':>12}{'evaluate':>12}{'per point':>12}")
    for name in build:
        print(
            f"{name:14}{build[name] * 1e3:10.2f}ms{evaluate[name] * 1e3:10.1f}ms"
            f"{evaluate[name] / args.points * 1e9:10.1f}ns"
        )
    print()
    ratio_ppoly = evaluate["tcbviz"] / evaluate["scipy PPoly"]
    speedup = evaluate["splines"] / evaluate["tcbviz"]
    print(f"evaluate: tcbviz / scipy PPoly = {ratio_ppoly:.3f}  (target <= 1.05: the range check of t)")
    print(f"evaluate: splines / tcbviz     = {speedup:.0f}x  (target >= 300x)")
    print(
        f"build:    tcbviz / scipy PPoly = {build['tcbviz'] / build['scipy PPoly']:.2f} "
        f"(tcbviz also computes the tangents); splines / tcbviz = "
        f"{build['splines'] / build['tcbviz']:.0f}x"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
