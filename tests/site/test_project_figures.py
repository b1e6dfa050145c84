"""A project's own figures in tcbviz's registry (an entry point) and in Sphinx (module:function).

The project is made here, outside tcbviz: a package ``myproj`` with a damped-oscillation
figure, made importable (and its entry point visible) through PYTHONPATH and a
``.dist-info`` folder, as an installed package would be. Oracles: what the CLI lists and
writes, and the files a real ``sphinx-build`` produces, before and after the project's
source changes.
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import pytest
import warm
from helpers import sphinx

FIGURES = '''
"""myproj's figures."""
import numpy as np
from matplotlib.figure import Figure

from tcbviz.figures import FigureSpec

DAMPING = {damping}


def damped(k=DAMPING):
    """A damped oscillation, drawn by myproj.

    More text that is not the caption.
    """
    fig = Figure(figsize=(4, 3), dpi=80)
    ax = fig.add_axes((0.15, 0.15, 0.8, 0.75))
    t = np.linspace(0, 10, 400)
    ax.plot(t, np.exp(-k * t) * np.cos(3 * t))
    return fig


FIGURES = [FigureSpec("myproj-damped", "A damped oscillation", "myproj", "2d", damped, style=None)]
'''


def _project(tmp_path: Path, damping: float = 0.3) -> dict[str, str]:
    package = tmp_path / "src" / "myproj"
    package.mkdir(parents=True, exist_ok=True)
    (package / "__init__.py").write_text("")
    (package / "figures.py").write_text(FIGURES.format(damping=damping))
    info = tmp_path / "src" / "myproj-0.1.dist-info"
    info.mkdir(exist_ok=True)
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: myproj\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text("[tcbviz.figures]\nmyproj = myproj.figures:FIGURES\n")
    return {**os.environ, "PYTHONPATH": str(tmp_path / "src")}


def _tcbviz(env: dict[str, str], *args: str) -> subprocess.CompletedProcess:
    return warm.run("tcbviz", *args, env=env, text=True)


def test_an_entry_point_adds_a_projects_figures_to_list_and_figures(tmp_path):
    env = _project(tmp_path)
    listed = _tcbviz(env, "list")
    assert listed.returncode == 0, listed.stderr
    assert "myproj-damped" in listed.stdout and "A damped oscillation" in listed.stdout
    out = tmp_path / "baselines"
    made = _tcbviz(env, "figures", "myproj-damped", "--out", str(out))
    assert made.returncode == 0, made.stderr
    assert (out / "myproj-damped.png").exists() and (out / "data" / "myproj-damped.json").exists()
    manifest = json.loads((out / "MANIFEST.json").read_text())["figures"]
    assert manifest["myproj-damped"]["source"] == "myproj"
    again = _tcbviz(env, "figures", "myproj-damped", "--out", str(out), "--accept")
    assert again.returncode == 0, again.stderr
    assert "1 kept" in again.stdout


def test_a_broken_entry_point_says_which_it_is(tmp_path):
    env = _project(tmp_path)
    (tmp_path / "src" / "myproj-0.1.dist-info" / "entry_points.txt").write_text(
        "[tcbviz.figures]\nmyproj = myproj.figures:NOTHING\n"
    )
    listed = _tcbviz(env, "list")
    assert listed.returncode != 0
    assert "the tcbviz.figures entry point 'myproj' (myproj.figures:NOTHING) failed" in listed.stderr


PAGE = """Figures
=======

.. tcbviz-figure:: myproj.figures:damped
   :width: 50%
"""


def _sphinx(source: Path, out: Path, env: dict[str, str], *extra: str) -> subprocess.CompletedProcess:
    return sphinx("-W", "-q", "-b", "html", *extra, str(source), str(out), env=env)


@pytest.mark.parametrize("jobs", [[], ["-j", "2"]], ids=["serial", "parallel"])
def test_sphinx_shows_a_projects_figure_and_never_a_stale_one(tmp_path, jobs):
    env = _project(tmp_path)
    docs = tmp_path / "docs"
    docs.mkdir()
    (docs / "conf.py").write_text('extensions = ["tcbviz.site.sphinxext"]\nproject = "myproj"\n')
    (docs / "index.rst").write_text(PAGE)
    out = tmp_path / "html"
    built = _sphinx(docs, out, env, *jobs)
    assert built.returncode == 0, built.stderr
    html = (out / "index.html").read_text()
    assert "A damped oscillation, drawn by myproj." in html and "More text" not in html
    first = sorted(p.name for p in (out / "_images").glob("myproj.figures-damped-*.png"))
    assert len(first) == 1
    unchanged = _sphinx(docs, out, env, *jobs)
    assert unchanged.returncode == 0, unchanged.stderr
    assert sorted(p.name for p in (out / "_images").glob("myproj.figures-damped-*.png")) == first
    _project(tmp_path, damping=0.5)  # the project's source changes; the page does not
    rebuilt = _sphinx(docs, out, env, *jobs)
    assert rebuilt.returncode == 0, rebuilt.stderr
    second = sorted(p.name for p in (out / "_images").glob("myproj.figures-damped-*.png"))
    assert len(second) == 1 and second != first
    assert second[0] in (out / "index.html").read_text()


def test_sphinx_names_a_missing_project_figure(tmp_path):
    env = _project(tmp_path)
    docs = tmp_path / "docs"
    docs.mkdir()
    (docs / "conf.py").write_text('extensions = ["tcbviz.site.sphinxext"]\nproject = "myproj"\n')
    (docs / "index.rst").write_text(PAGE.replace(":damped", ":nothing"))
    built = _sphinx(docs, tmp_path / "html", env)
    assert built.returncode != 0
    assert "myproj.figures has no function 'nothing'" in built.stderr


HELPER = "K = {k}\n"
USES_HELPER = '''
"""Figures that draw with a constant from a module of another top-level package."""
import numpy as np
from matplotlib.figure import Figure

import helper


def damped():
    """Damped by helper.K."""
    fig = Figure(figsize=(3, 2), dpi=60)
    t = np.linspace(0, 10, 200)
    fig.add_subplot().plot(t, np.exp(-helper.K * t))
    return fig
'''


def test_a_figure_is_rebuilt_when_a_module_of_another_package_it_imports_changes(tmp_path):
    """docs/figs.py importing a sibling top-level module: a change there must reach the page
    (the cache key covers what the figure's module imports, not only its own package)."""
    src = tmp_path / "src"
    src.mkdir()
    (src / "figs.py").write_text(USES_HELPER)
    (src / "helper.py").write_text(HELPER.format(k=0.3))
    env = {**os.environ, "PYTHONPATH": str(src)}
    docs = tmp_path / "docs"
    docs.mkdir()
    (docs / "conf.py").write_text('extensions = ["tcbviz.site.sphinxext"]\nproject = "p"\n')
    (docs / "index.rst").write_text("Figures\n=======\n\n.. tcbviz-figure:: figs:damped\n")
    out = tmp_path / "html"
    assert _sphinx(docs, out, env).returncode == 0
    first = sorted(p.name for p in (out / "_images").glob("figs-damped-*.png"))
    (src / "helper.py").write_text(HELPER.format(k=0.9))
    rebuilt = _sphinx(docs, out, env)
    assert rebuilt.returncode == 0, rebuilt.stderr
    second = sorted(p.name for p in (out / "_images").glob("figs-damped-*.png"))
    assert len(first) == len(second) == 1 and first != second


RAISES = """
def boom():
    raise RuntimeError("boom inside the user's figure")


def zero():
    return 1 / 0
"""


@pytest.mark.parametrize(
    ("target", "fragment"),
    [
        ("raises:boom", "figure 'raises:boom' raised RuntimeError: boom inside the user's figure"),
        ("raises:zero", "figure 'raises:zero' raised ZeroDivisionError"),
        ("../../etc/passwd:x", "a project's figure is named module:function"),
        (":func", "a project's figure is named module:function"),
        ("broken:f", "cannot import 'broken': SyntaxError"),
    ],
)
def test_a_failing_project_figure_is_an_error_with_file_and_line_not_a_crash(tmp_path, target, fragment):
    src = tmp_path / "src"
    src.mkdir()
    (src / "raises.py").write_text(RAISES)
    (src / "broken.py").write_text("def f(:\n")
    env = {**os.environ, "PYTHONPATH": str(src)}
    docs = tmp_path / "docs"
    docs.mkdir()
    (docs / "conf.py").write_text('extensions = ["tcbviz.site.sphinxext"]\nproject = "p"\n')
    (docs / "index.rst").write_text(f"Figures\n=======\n\n.. tcbviz-figure:: {target}\n")
    built = _sphinx(docs, tmp_path / "html", env, "--keep-going")
    assert built.returncode == 1, built.stderr  # a warning turned error, not Sphinx's crash (2)
    assert "please report this" not in built.stderr and "Exception occurred" not in built.stderr
    assert f"index.rst:4: ERROR: {fragment}" in built.stderr or (
        "index.rst:4:" in built.stderr and fragment in built.stderr
    ), built.stderr
