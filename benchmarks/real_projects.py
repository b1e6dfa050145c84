"""Three real projects' own figure suites, unchanged, under their own plugin and under tcbviz.

Used by ``bench_head_to_head.py`` (its ``real`` part). Each project is cloned at a pinned
commit (or taken from ``--source NAME=PATH``, a clone or a bare mirror); each engine gets a
copy of its own, makes its baselines there on the pinned stack with its own command
(pytest-mpl's ``--mpl-generate-path``, one module at a time into the module's own folder;
pytest-pyvista's ``--reset_image_cache``; tcbviz's ``--tcbviz-mpl --tcbviz-accept``), and
then runs the suite with no change and with each planted change on every stack.

Which figures a change touches is decided by neither engine: the peer's own generator
renders every figure on the pinned stack with and without the change, and a figure is
touched when any pixel differs (numpy on the decoded PNGs). A change is *caught* when a
touched figure fails; a *false alarm* is a failing test whose figure no change touched.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path


@dataclass(frozen=True)
class Project:
    name: str
    url: str
    commit: str
    requires: tuple[str, ...]
    tests: str  # what pytest is given, from the clone's root
    plugin: str  # "mpl" or "pyvista": the peer the project uses
    #: a planted change: its description -> (file, text, replacement) edits
    changes: dict[str, tuple[tuple[str, str, str], ...]]
    #: pytest-mpl only: each test module and its baseline folder (its marker's baseline_dir)
    folders: dict[str, str] = field(default_factory=dict)
    #: the oldest pyvista it runs on, if it needs one newer than a stack has
    needs_pyvista: tuple[int, int] | None = None


PROJECTS = [
    Project(
        "windrose",
        "https://github.com/python-windrose/windrose",
        "843407483272d3fc344c1b57e0ec9fef9b2b8033",
        ("pandas",),
        "tests",
        "mpl",
        {
            "16 sectors to 18": (("windrose/windrose.py", "nsector = 16", "nsector = 18"),),
            "legend labels to 2 decimals": (
                ("windrose/windrose.py", 'left", decimal_places=1,', 'left", decimal_places=2,'),
            ),
            "every sector turned by 0.1 %": (
                ("windrose/windrose.py", "/ nsector) + np.pi / 2", "/ nsector) + np.pi / 2 * 1.001"),
            ),
        },
        folders={
            "tests/test_windrose_factory.py": "tests/output",
            "tests/test_windrose_np_mpl_func.py": "tests/output/func",
            "tests/test_windrose_np_mpl_oo.py": "tests/output/oo",
            "tests/test_windrose_pandas.py": "tests/output/df",
        },
    ),
    Project(
        "mpl-scatter-density",
        "https://github.com/astrofrog/mpl-scatter-density",
        "cb079febd281865f1cd464815b44b820329c4676",
        ("fast-histogram",),
        "mpl_scatter_density/tests",
        "mpl",
        {
            "density at 70 dpi, not 72": tuple(
                (f"mpl_scatter_density/{module}.py", "dpi=72", "dpi=70")
                for module in ("base_image_artist", "generic_density_artist", "scatter_density_axes")
            ),
            "a one-colour map's clear end 10 % opaque": (
                ("mpl_scatter_density/color.py", "'alpha': [(0.0, 0.0, 0.0),", "'alpha': [(0.0, 0.1, 0.1),"),
            ),
        },
        folders={
            f"mpl_scatter_density/tests/test_{module}.py": "mpl_scatter_density/tests/baseline/3.0.x"
            for module in ("scatter_density_artist", "generic_density_artist", "scatter_density_axes")
        },
    ),
    Project(
        "pyvista-manifold",
        "https://github.com/pyvista/pyvista-manifold",
        "d9b3084e15fe95fca21d3027f04422f1be83c22e",
        ("manifold3d==3.5.5",),  # 4.0 lacks the FillRule its code imports
        "tests",
        "pyvista",
        {
            "every mesh lightblue, not lightsteelblue": (
                ("tests/test_image_regression.py", "color='lightsteelblue'", "color='lightblue'"),
            ),
            "a sphere's resolution 64 to 63": (
                ("tests/test_image_regression.py", "1.2, theta_resolution=64", "1.2, theta_resolution=63"),
            ),
            "a cut sphere's radius by 0.1 %": (
                ("tests/test_image_regression.py", "radius=0.7, center", "radius=0.7007, center"),
            ),
            "the gyroid's edge length 0.15 to 0.16": (
                ("tests/test_image_regression.py", "edge_length=0.15", "edge_length=0.16"),
            ),
        },
        needs_pyvista=(0, 48),  # its accessor is registered through pyvista 0.48's API
    ),
]


def clone(project: Project, into: Path, source: str | None) -> Path:
    """The project at its pinned commit, in ``into`` (from ``source`` if given).

    A mirror may lack a project's largest files (windrose's sample CSVs, which its tests do
    not read): those are left out of the checkout, and named.
    """
    git = ["git", "-C", str(into)]
    subprocess.run(["git", "clone", "-q", "--no-checkout", source or project.url, str(into)], check=True)
    listing = subprocess.run(
        [*git, "ls-tree", "-r", project.commit], check=True, capture_output=True, text=True
    ).stdout.splitlines()
    absent = []
    for line in listing:
        meta, path = line.split("\t", 1)
        sha = meta.split()[2]
        if subprocess.run([*git, "cat-file", "-e", sha], capture_output=True).returncode:
            absent.append(path)
    if absent:
        print(f"bench: {project.name}: not in the source, left out: {', '.join(absent)}", file=sys.stderr)
        subprocess.run(
            [*git, "sparse-checkout", "set", "--no-cone", "/*", *(f"!/{p}" for p in absent)], check=True
        )
    subprocess.run([*git, "checkout", "-q", project.commit], check=True)
    return into


def apply(folder: Path, edits: tuple[tuple[str, str, str], ...]) -> None:
    """A planted change, each edit's text required to be there (else the change is stale)."""
    for path, text, replacement in edits:
        file = folder / path
        source = file.read_text()
        if text not in source:
            raise SystemExit(f"bench: {path} of the pinned commit has no {text!r}: update the change")
        file.write_text(source.replace(text, replacement))


def restore(folder: Path, edits: tuple[tuple[str, str, str], ...]) -> None:
    """Undo a planted change: its files only (the baselines an engine wrote stay)."""
    paths = sorted({path for path, _, _ in edits})
    subprocess.run(["git", "-C", str(folder), "checkout", "-q", "--", *paths], check=True)


def _env(folder: Path) -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": str(folder), "PYVISTA_OFF_SCREEN": "true", "MPLBACKEND": "agg"}


def junit_run(
    python: Path, folder: Path, report: Path, env: dict[str, str], *args: str
) -> tuple[list[tuple[str, str]], float]:
    """One pytest run in ``folder``: the tests that failed or erred (classname, name), read
    from its JUnit XML report, and the wall time."""
    report.unlink(missing_ok=True)
    start = time.perf_counter()
    done = subprocess.run(
        [str(python), "-m", "pytest", "-q", f"--junitxml={report}", *args],
        cwd=folder,
        env=env,
        capture_output=True,
        text=True,
    )
    elapsed = time.perf_counter() - start
    if not report.exists():  # pytest did not get to run the tests: say why, count nothing
        raise SystemExit(f"bench: pytest {' '.join(args)} in {folder} ran no test:\n{done.stdout[-2000:]}")
    failed = [
        (case.get("classname", ""), case.get("name", ""))
        for case in ET.parse(report).getroot().iter("testcase")
        if case.find("failure") is not None or case.find("error") is not None
    ]
    return failed, elapsed


def pytest(python: Path, folder: Path, *args: str) -> tuple[set[str], float]:
    """Run the project's suite; the tests that failed (``module::name``) and the wall time."""
    report = folder.parent / f"{folder.name}-report.xml"
    failed, elapsed = junit_run(python, folder, report, _env(folder), *args)
    return {f"{classname}::{name}" for classname, name in failed}, elapsed


def _pixels(path: Path) -> object:
    import numpy as np
    from PIL import Image

    with Image.open(path) as image:
        return np.asarray(image.convert("RGBA"))


def render_all(python: Path, folder: Path, project: Project, out: Path) -> dict[str, Path]:
    """Every figure as the peer's own generator renders it: stem -> PNG."""
    if out.exists():
        shutil.rmtree(out)
    out.mkdir(parents=True)
    if project.plugin == "mpl":
        for module in project.folders:
            target = out / Path(module).stem
            pytest(python, folder, module, f"--mpl-generate-path={target}", "-p", "no:tcbviz")
    else:
        into = f"--image_cache_dir={out}"
        pytest(python, folder, project.tests, "--reset_image_cache", into, "-p", "no:tcbviz")
    return {str(p.relative_to(out).with_suffix("")): p for p in out.rglob("*.png")}


def touched(before: dict[str, Path], after: dict[str, Path]) -> set[str]:
    """The figures whose pixels differ (or that appear or vanish) between two renderings."""
    import numpy as np

    changed = set(before) ^ set(after)
    for stem in set(before) & set(after):
        a, b = _pixels(before[stem]), _pixels(after[stem])
        if a.shape != b.shape or not np.array_equal(a, b):  # type: ignore[attr-defined]
            changed.add(stem)
    return changed


def figure_of(test: str, project: Project) -> set[str]:
    """The rendered figures a failing test (``classname::name``) stands for."""
    classname, _, name = test.partition("::")
    module = classname.split(".")
    if project.plugin == "pyvista":
        stem = name.removeprefix("test_")
        return {stem} | {f"{stem}_{i}" for i in range(1, 10)}
    for path in project.folders:
        parts = Path(path).with_suffix("").parts
        if tuple(module[: len(parts)]) == parts or module[-len(parts) :] == list(parts):
            clean = re.sub(r"[\[\]/]", "_", name).rstrip("_")
            return {f"{Path(path).stem}/{clean}", f"{Path(path).stem}/{name.split('[')[0]}"}
    return {name}


def make_baselines(python: Path, folder: Path, project: Project, engine: str) -> None:
    """The engine's own baselines, made in place on the pinned stack by its own command."""
    if engine == "tcbviz":
        pytest(python, folder, project.tests, "--tcbviz-mpl", "--tcbviz-accept", "-p", "no:pyvista")
    elif project.plugin == "pyvista":
        pytest(python, folder, project.tests, "--reset_image_cache", "-p", "no:tcbviz")
    else:  # pytest-mpl writes one folder for all: one module at a time, into its own folder
        for module, baseline in project.folders.items():
            generated = folder.parent / f"{folder.name}-generated"
            shutil.rmtree(generated, ignore_errors=True)
            pytest(python, folder, module, f"--mpl-generate-path={generated}", "-p", "no:tcbviz")
            for png in generated.glob("*.png"):
                shutil.copyfile(png, folder / baseline / png.name)


def check_args(project: Project, engine: str) -> list[str]:
    if engine == "tcbviz":
        return [project.tests, "--tcbviz-mpl", "-p", "no:pyvista"]
    if project.plugin == "pyvista":
        return [project.tests, "-p", "no:tcbviz"]
    return [project.tests, "--mpl", "-p", "no:tcbviz"]


def engines(project: Project) -> list[str]:
    return ["pytest-mpl" if project.plugin == "mpl" else "pytest-pyvista", "tcbviz"]
