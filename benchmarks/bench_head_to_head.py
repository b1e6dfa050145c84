"""Head to head: pytest-mpl + pytest-pyvista against tcbviz, on three stacks, in one run.

Two parts. ``synthetic``: one small third-party project's figure suite
(benchmarks/head_to_head/figures.py, not TCB: twelve matplotlib figures and three pyvista
scenes) with eleven real changes (a data shift of 1e-3, a colour, a line width of 1.5
against 1.6, a title's spelling, a one-pixel move, a marker size, image values by 0.5 %, an
annotation's position, a mesh scaled by 1.001, a mesh colour, a camera turned by 0.2°).
``real``: three public projects' own suites, their test files unchanged
(benchmarks/real_projects.py: windrose and mpl-scatter-density with pytest-mpl,
pyvista-manifold with pytest-pyvista), with changes planted in their code.

Baselines are made on the pinned stack by each tool's own command (``--mpl-generate-path``,
``--reset_image_cache``, ``--tcbviz-accept``); then every change, and none, is run on the
pinned stack (matplotlib 3.11.2, pyvista 0.49.3, VTK 9.7.2) and two others: matplotlib
3.9.4 with pyvista 0.45.3 and VTK 9.4.2, and matplotlib 3.10.9 with pyvista 0.48.4 and VTK
9.5.2, each matplotlib with the FreeType its wheel carries. A change is *caught* when a
figure it changes fails; a *false alarm* is a failing figure that no change touched.

Each stack is a virtual environment made here (.venv-bench, .venv-bench-drift,
.venv-bench-310, from .ci/constraints.txt with the peers and the projects' requirements),
so that pytest-pyvista never enters the project's own test environment. The real projects
are cloned from GitHub at their pinned commits unless ``--source NAME=PATH`` gives a clone.
Takes 15-25 minutes; prints Markdown tables.

Run: ``.venv/bin/python benchmarks/bench_head_to_head.py [--only synthetic|real]``
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PROJECT = Path(__file__).resolve().parent / "head_to_head"
PEERS = ["pytest-mpl==0.19.0", "pytest-pyvista==0.3.3"]
DRIFT = {"matplotlib": "3.9.4", "pyvista": "0.45.3", "vtk": "9.4.2"}
#: The stacks: their venv's folder and the pins that differ from .ci/constraints.txt.
STACKS = {
    "pinned": (".venv-bench", {}),
    "3.9.4": (".venv-bench-drift", DRIFT),
    "3.10.9": (".venv-bench-310", {"matplotlib": "3.10.9", "pyvista": "0.48.4", "vtk": "9.5.2"}),
}

sys.path.insert(0, str(PROJECT))
sys.path.insert(0, str(Path(__file__).resolve().parent))
import real_projects as real  # noqa: E402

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
        [
            str(python),
            "-m",
            "pip",
            "install",
            "-q",
            "-c",
            str(constraints),
            "-e",
            f"{ROOT}[test]",
            *PEERS,
            *(r for p in real.PROJECTS for r in p.requires),
        ],
        check=True,
    )
    return python


def _run(python: Path, folder: Path, suite: str, *args: str, mutation: str = "") -> tuple[set[str], float]:
    """Run one suite; return the figures whose tests failed, and the wall time."""
    env = {**os.environ, "MUTATION": mutation, "PYVISTA_OFF_SCREEN": "true"}
    failed, elapsed = real.junit_run(python, folder, folder / "report.xml", env, suite, *args)
    return {name.split("[", 1)[1].rstrip("]") if "[" in name else name for _, name in failed}, elapsed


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


def synthetic(pythons: dict[str, Path]) -> None:
    """The small project's suite: every change and none, on every stack, per tool."""
    rows = []
    with tempfile.TemporaryDirectory() as temp:
        folder = Path(temp) / "project"
        shutil.copytree(PROJECT, folder)
        (folder / "pytest.ini").write_text("[pytest]\ntcbviz_baselines = tcbviz-baselines\n")
        for tool, (suite, check, generate) in SUITES.items():
            _run(pythons["pinned"], folder, suite, *generate)
            caught = dict.fromkeys(pythons, 0)
            alarms = dict.fromkeys(pythons, 0)
            missed: list[str] = []
            seconds = 0.0
            for stack, python in pythons.items():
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
    print(f"\n## The small project: {total} real changes, {len(pythons) * (total + 1)} runs per tool\n")
    print("| tool | " + " | ".join(f"caught, {s}" for s in pythons) + " | "
          + " | ".join(f"false alarms, {s}" for s in pythons) + " | time (s) |")  # fmt: skip
    print("|---" * (2 * len(pythons) + 2) + "|")
    for tool, caught, alarms, seconds, _ in rows:
        print(f"| {tool} | " + " | ".join(f"{caught[s]}/{total}" for s in pythons) + " | "
              + " | ".join(str(alarms[s]) for s in pythons) + f" | {seconds:.0f} |")  # fmt: skip
    for tool, _, _, _, missed in rows:
        print(f"\n{tool} missed: {', '.join(missed) or 'nothing'}")


def _pyvista_version(python: Path) -> tuple[int, int]:
    done = subprocess.run(
        [str(python), "-c", "import pyvista; print(pyvista.__version__)"], capture_output=True, text=True
    )
    return tuple(int(p) for p in done.stdout.strip().split(".")[:2])  # type: ignore[return-value]


def real_suites(pythons: dict[str, Path], sources: dict[str, str]) -> None:
    """The real projects' own suites, unchanged: per project, engine and stack."""
    rows = []
    with tempfile.TemporaryDirectory() as temp:
        for project in real.PROJECTS:
            origin = real.clone(project, Path(temp) / project.name / "origin", sources.get(project.name))
            stacks = {
                s: p for s, p in pythons.items()
                if project.needs_pyvista is None or _pyvista_version(p) >= project.needs_pyvista
            }  # fmt: skip
            # which figures each change touches: the peer's generator, pixels compared
            plain = real.render_all(pythons["pinned"], origin, project, Path(temp) / project.name / "plain")
            touched = {}
            for change, edits in project.changes.items():
                real.apply(origin, edits)
                out = Path(temp) / project.name / "changed"
                after = real.render_all(pythons["pinned"], origin, project, out)
                touched[change] = real.touched(plain, after)
                real.restore(origin, edits)
            for engine in real.engines(project):
                folder = Path(temp) / project.name / engine
                shutil.copytree(origin, folder)
                real.make_baselines(pythons["pinned"], folder, project, engine)
                caught = dict.fromkeys(stacks, 0)
                alarms = dict.fromkeys(stacks, 0)
                seconds = 0.0
                for stack, python in stacks.items():
                    for change in ["", *project.changes]:
                        if change:
                            real.apply(folder, project.changes[change])
                        failed, elapsed = real.pytest(python, folder, *real.check_args(project, engine))
                        if change:
                            real.restore(folder, project.changes[change])
                        seconds += elapsed
                        hit = touched.get(change, set())
                        hits = [bool(real.figure_of(t, project) & hit) for t in failed]
                        alarms[stack] += hits.count(False)
                        caught[stack] += bool(change) and any(hits)
                rows.append((project, engine, caught, alarms, seconds, len(plain)))
    print("\n## Real projects, their test files unchanged\n")
    names = list(pythons)
    print("| project (figures, changes) | engine | " + " | ".join(f"caught, {s}" for s in names) + " | "
          + " | ".join(f"false alarms, {s}" for s in names) + " | time (s) |")  # fmt: skip
    print("|---" * (2 * len(names) + 3) + "|")
    for project, engine, caught, alarms, seconds, figures in rows:
        total = len(project.changes)
        cells = [f"{caught[s]}/{total}" if s in caught else "not run" for s in names]
        cells += [str(alarms[s]) if s in alarms else "not run" for s in names]
        head = f"| {project.name} ({figures}, {total}) | {engine} | "
        print(head + " | ".join(cells) + f" | {seconds:.0f} |")
    for project in real.PROJECTS:
        if project.needs_pyvista:
            print(f"\n{project.name} needs pyvista >= {'.'.join(map(str, project.needs_pyvista))}: "
                  "not run on older stacks")  # fmt: skip


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", choices=["synthetic", "real"], help="run one part only")
    parser.add_argument(
        "--source", action="append", default=[], metavar="NAME=PATH",
        help="a real project's clone or mirror to use instead of GitHub (repeatable)",
    )  # fmt: skip
    args = parser.parse_args(argv)
    sources = dict(item.split("=", 1) for item in args.source)
    unknown = sorted(set(sources) - {p.name for p in real.PROJECTS})
    if unknown:
        parser.error(f"--source: no project {unknown[0]!r}; the projects are "
                     + ", ".join(p.name for p in real.PROJECTS))  # fmt: skip
    pythons = {stack: _venv(ROOT / folder, pins) for stack, (folder, pins) in STACKS.items()}
    if args.only != "real":
        synthetic(pythons)
    if args.only != "synthetic":
        real_suites(pythons, sources)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
