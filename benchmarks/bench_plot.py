"""Time and memory of ``tcbviz plot`` on large key files, through the real command line.

Writes a CSV of N random 2-D keys at uneven times, runs ``python -m tcbviz plot`` on it in
a child process, and prints the wall time and the child's peak memory (max RSS). The
target: 10⁶ keys in under 10 s and under 2 GB (the first version took 176 s and 2.9 GB for
10⁵ keys, drawing one matplotlib line per tangent handle).

Run: ``.venv/bin/python benchmarks/bench_plot.py [--keys 1000 100000 1000000]``
"""

from __future__ import annotations

import argparse
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--keys", type=int, nargs="+", default=[1_000, 100_000, 1_000_000])
    args = parser.parse_args(argv)
    rng = np.random.default_rng(1984)
    print(f"{'keys':>10}{'seconds':>10}{'peak MB':>10}   (target for 10⁶: < 10 s, < 2,000 MB)")
    with tempfile.TemporaryDirectory() as folder:
        for n in args.keys:
            keys = Path(folder) / f"keys-{n}.csv"
            times = np.cumsum(rng.uniform(0.5, 1.5, n))
            points = np.cumsum(rng.normal(size=(n, 2)), axis=0)
            table = np.column_stack([times, points])
            keys.write_text("t,x,y\n" + "\n".join(f"{t:.6f},{x:.6f},{y:.6f}" for t, x, y in table))
            before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
            start = time.perf_counter()
            subprocess.run(
                [sys.executable, "-m", "tcbviz", "plot", str(keys), "--out", str(Path(folder) / "out.png")],
                check=True,
                stdout=subprocess.DEVNULL,
            )
            elapsed = time.perf_counter() - start
            peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
            shown = f"{peak / 1024:10.0f}" if peak > before else f"{'<=' + format(before / 1024, '.0f'):>10}"
            print(f"{n:>10,}{elapsed:10.2f}{shown}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
