"""Head to head: one third-party project's figure suite under pytest-mpl + pytest-pyvista and
under tcbviz, on the pinned stack and on a drifted one (matplotlib 3.9.4, pyvista 0.45.3,
VTK 9.4.2), with eleven real changes.

The project (benchmarks/head_to_head/figures.py, not TCB) has twelve matplotlib figures and
three pyvista scenes; ``MUTATION`` applies one real change (a data shift of 1e-3, a colour,
a line width of 1.5 against 1.6, a title's spelling, a one-pixel move, a marker size, image
values by 0.5 %, an annotation's position, a mesh scaled by 1.001, a mesh colour, a camera
turned by 0.2°). Baselines are made on the pinned stack by each tool's own command
(``--mpl-generate-path``, ``--reset_image_cache``, ``--tcbviz-accept``); then every
mutation, and none, is run on both stacks. A change is *caught* when a figure it changes
fails; a *false alarm* is a failing figure that no change touched.

Each tool runs in its own virtual environment made here (.venv-bench and
.venv-bench-drift, from .ci/constraints.txt), so that pytest-pyvista never enters the
project's own test environment. Takes 5-10 minutes; prints a Markdown table.

Run: ``.venv/bin/python benchmarks/bench_head_to_head.py``
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PROJECT = Path(__file__).resolve().parent / "head_to_head"
PEERS = ["pytest-mpl==0.19.0", "pytest-pyvista==0.3.3"]
DRIFT = {"matplotlib": "3.9.4", "pyvista": "0.45.3", "vtk": "9.4.2"}

sys.path.insert(0, str(PROJECT))
from figures import MATPLOTLIB, MUTATIONS, PYVISTA  # noqa: E402

NAMES = [f.__name__ for f in MATPLOTLIB + PYVISTA]


def _venv(path: Path, pins: dict[str, str]) -> Path:
    python = path / "bin" / "python"
    if python.exists():
        return python
    print(f"bench: creating {path.name} ...", file=sys.stderr)
    subprocess.run([sys.executable, "-m", "venv", str(path)], check=True)
    constraints = path / "constraints.txt"
    lines = (ROOT / ".ci" / "constraints.txt").read_text().splitlines()
    constraints.write_text(
        "\n".join(
            f"{line.split('==')[0]}=={pins[line.split('==')[0]]}" if line.split("==")[0] in pins else line
            for line in lines
        )
    )
    subprocess.run(
        [str(python), "-m", "pip", "install", "-q", "-c", str(constraints), "-e", f"{ROOT}[test]", *PEERS],
        check=True,
    )
    return python


def _run(python: Path, folder: Path, suite: str, *args: str, mutation: str = "") -> tuple[set[str], float]:
    """Run one suite; return the figures whose tests failed, and the wall time."""
    report = folder / "report.xml"
    env = {**os.environ, "MUTATION": mutation, "PYVISTA_OFF_SCREEN": "true"}
    start = time.perf_counter()
    subprocess.run(
        [str(python), "-m", "pytest", "-q", suite, f"--junitxml={report}", *args],
        cwd=folder,
        env=env,
        capture_output=True,
        text=True,
    )
    elapsed = time.perf_counter() - start
    failed = set()
    for case in ET.parse(report).getroot().iter("testcase"):
        if case.find("failure") is not None or case.find("error") is not None:
            name = case.get("name", "")
            failed.add(name.split("[", 1)[1].rstrip("]") if "[" in name else name)
    return failed, elapsed


SUITES = {
    "pytest-mpl + pytest-pyvista": (
        "test_with_pytest_mpl.py",
        ["--mpl", "--image_cache_dir=pyvista-cache", "-p", "no:tcbviz"],
        [
            "--mpl-generate-path=mpl-baseline",
            "--reset_image_cache",
            "--image_cache_dir=pyvista-cache",
            "-p",
            "no:tcbviz",
        ],
    ),
    "tcbviz": (
        "test_with_tcbviz.py",
        ["-p", "no:pyvista"],
        ["--tcbviz-accept", "-p", "no:pyvista"],
    ),
}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.parse_args(argv)
    pinned = _venv(ROOT / ".venv-bench", {})
    drifted = _venv(ROOT / ".venv-bench-drift", DRIFT)
    rows = []
    with tempfile.TemporaryDirectory() as temp:
        folder = Path(temp) / "project"
        shutil.copytree(PROJECT, folder)
        (folder / "pytest.ini").write_text("[pytest]\ntcbviz_baselines = tcbviz-baselines\n")
        for tool, (suite, check, generate) in SUITES.items():
            _run(pinned, folder, suite, *generate)
            caught = {"pinned": 0, "drifted": 0}
            alarms = {"pinned": 0, "drifted": 0}
            missed: list[str] = []
            seconds = 0.0
            for stack, python in (("pinned", pinned), ("drifted", drifted)):
                for mutation in ["", *MUTATIONS]:
                    failed, elapsed = _run(python, folder, suite, *check, mutation=mutation)
                    seconds += elapsed
                    changed = set(MUTATIONS.get(mutation, []))
                    alarms[stack] += len(failed - changed)
                    if mutation and failed & changed:
                        caught[stack] += 1
                    elif mutation:
                        missed.append(f"{mutation} ({stack})")
            rows.append((tool, caught, alarms, seconds, missed))
    total = len(MUTATIONS)
    print(
        "| tool | real changes caught, pinned | drifted | false alarms, pinned | drifted | "
        f"time (s), {2 * (total + 1)} runs |"
    )
    print("|---|---|---|---|---|---|")
    for tool, caught, alarms, seconds, _ in rows:
        print(
            f"| {tool} | {caught['pinned']}/{total} | {caught['drifted']}/{total} | {alarms['pinned']} | "
            f"{alarms['drifted']} | {seconds:.0f} |"
        )
    for tool, _, _, _, missed in rows:
        print(f"\n{tool} missed: {', '.join(missed) or 'nothing'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
