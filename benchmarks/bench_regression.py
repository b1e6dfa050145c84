"""Time tcbviz's figure regression checks against pytest-mpl on the same figures, in one run.

pytest-mpl (image hash/RMS only) checks the 2-D registry figures from baselines it generated
itself; tcbviz checks the same figures with its data, graphics and image layers. Each suite
runs as its own pytest process, best of ``--repeat`` wall-clock times; then tcbviz checks
all figures, 3-D included, which pytest-mpl cannot.

Run: ``.venv/bin/python benchmarks/bench_regression.py [--repeat 3]``
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from tcbviz.figures import REGISTRY

ROOT = Path(__file__).resolve().parents[1]
TWO_D = [name for name, spec in REGISTRY.items() if spec.kind == "2d"]

MPL_TESTS = """
import pytest
from tcbviz.rendering import _mpl as render
from tcbviz.figures import REGISTRY

NAMES = {names!r}


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.mpl_image_compare(savefig_kwargs={{"dpi": 150}}, tolerance=2)
def test_figure(name):
    spec = REGISTRY[name]
    with render.style():
        return spec.builder(**spec.params)
"""


def timed(command: list[str], cwd: Path, repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        done = subprocess.run(command, cwd=cwd, capture_output=True, text=True)
        best = min(best, time.perf_counter() - start)
        if done.returncode != 0:
            raise SystemExit(f"{' '.join(command)} failed:\n{done.stdout[-3000:]}{done.stderr[-2000:]}")
    return best


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args(argv)
    pytest = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider"]
    with tempfile.TemporaryDirectory() as folder:
        work = Path(folder)
        (work / "pytest.ini").write_text("[pytest]\n")
        (work / "test_mpl.py").write_text(MPL_TESTS.format(names=TWO_D))
        subprocess.run(
            [*pytest, "--mpl-generate-path=baseline", "test_mpl.py"],
            cwd=work,
            check=True,
            capture_output=True,
        )
        mpl = timed([*pytest, "--mpl", "--mpl-baseline-path=baseline", "test_mpl.py"], work, args.repeat)
        noop = timed([*pytest, "--co", "test_mpl.py"], work, args.repeat)
    selection = " or ".join(f"[{name}]" for name in TWO_D)
    ours_2d = timed([*pytest, "-m", "figures", "-k", selection], ROOT, args.repeat)
    ours_all = timed([*pytest, "-m", "figures"], ROOT, args.repeat)
    print(
        f"{len(TWO_D)} 2-D figures, best of {args.repeat}, wall clock incl. pytest start-up "
        f"({noop:.2f} s to start and collect):"
    )
    print(f"  pytest-mpl --mpl (RMS)                  {mpl:6.2f} s")
    print(
        f"  tcbviz  -m figures (data+graphics+image) {ours_2d:6.2f} s   "
        f"ratio tcbviz/pytest-mpl = {ours_2d / mpl:.2f}"
    )
    print(f"  tcbviz  -m figures, all {len(REGISTRY)} figures (3-D too)  {ours_all:6.2f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
