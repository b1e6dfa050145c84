"""Exporting a large TCB curve to glTF, and three.js loading and playing the file.

Builds a 3-D TCBSpline of N keys at uneven times and measures, in one run:
- ``export(spline, "glb")`` in this process: best wall time of 3, and the peak of memory it
  allocates (tracemalloc); the target for 10⁵ keys is < 1 s and < 200 MB;
- the same through the command line (``tcbviz export``, a child process): wall time and the
  child's peak RSS, CSV reading included;
- three.js r187 (``.ci/node/play.mjs``: GLTFLoader.parse and AnimationMixer.setTime at 1,000
  times) on the written file: its load and play times, beside ours.

Run: ``.venv/bin/python benchmarks/bench_export.py [--keys 1000 100000]`` (after .ci/setup).
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

import numpy as np

from tcbviz import TCBSpline
from tcbviz.export import export

NODE_DIR = Path(__file__).resolve().parent.parent / ".ci" / "node"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--keys", type=int, nargs="+", default=[1_000, 100_000])
    args = parser.parse_args(argv)
    rng = np.random.default_rng(2026)
    print(
        f"{'keys':>9}{'export s':>10}{'alloc MB':>10}{'CLI s':>8}{'CLI MB':>8}{'.glb MB':>9}"
        f"{'three load s':>14}{'three play ms':>15}   (target for 10⁵: export < 1 s, < 200 MB)"
    )
    with tempfile.TemporaryDirectory() as folder:
        for n in args.keys:
            times = np.cumsum(rng.uniform(0.5, 1.5, n))
            points = np.cumsum(rng.normal(size=(n, 3)), axis=0)
            spline = TCBSpline(points, times, rule="span", tension=0.2, bias=-0.1)
            best = np.inf
            for _ in range(3):
                start = time.perf_counter()
                blob = export(spline, "glb")
                best = min(best, time.perf_counter() - start)
            tracemalloc.start()
            export(spline, "glb")
            _, peak = tracemalloc.get_traced_memory()
            tracemalloc.stop()
            path = Path(folder) / f"curve-{n}.glb"
            path.write_bytes(blob)
            keys = Path(folder) / f"keys-{n}.csv"
            keys.write_text(
                "t,x,y,z\n"
                + "\n".join(",".join(map(repr, row)) for row in np.column_stack([times, points]).tolist())
            )
            before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
            start = time.perf_counter()
            subprocess.run(
                [
                    sys.executable,
                    "-m",
                    "tcbviz",
                    "export",
                    str(keys),
                    "--out",
                    str(Path(folder) / "cli.glb"),
                    "--rule",
                    "span",
                ],
                check=True,
                stdout=subprocess.DEVNULL,
            )
            cli = time.perf_counter() - start
            rss = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
            sample = Path(folder) / "times.json"
            sample.write_text(json.dumps(np.linspace(times[0], times[-1], 1000).astype(np.float32).tolist()))
            three = subprocess.run(
                ["node", str(NODE_DIR / "play.mjs"), str(path), str(sample)],
                capture_output=True,
                text=True,
                check=True,
            )
            played = json.loads(three.stdout)
            cli_mb = f"{rss / 1024:8.0f}" if rss > before else f"{'<=' + format(before / 1024, '.0f'):>8}"
            print(
                f"{n:>9,}{best:10.3f}{peak / 2**20:10.1f}{cli:8.2f}{cli_mb}{len(blob) / 2**20:9.2f}"
                f"{played['load_ms'] / 1000:14.3f}{played['play_ms']:15.1f}"
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
