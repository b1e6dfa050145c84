"""The regression engine on a project's own figures (pytester): not TCB, not in the registry.

A tiny outside project with a matplotlib figure, a test that returns a figure (the marker),
a pyvista scene and a two-figure comparison: it fails with no baseline, approves with
``--tcbviz-accept``, passes, fails on a real change (a damping of 0.3 against 0.301), runs
under ``-n 2``, and keeps its manifest entries with their stacks. Oracle: the engine's own
verdicts read from pytest's outcomes, and the files it writes.
"""

from __future__ import annotations

import json
import os

PROJECT = """
import os

import numpy as np
import pytest
from matplotlib.figure import Figure

DAMPING = float(os.environ.get("DAMPING", "0.3"))


def damped(k=DAMPING):
    fig = Figure(figsize=(4, 3), dpi=80)
    ax = fig.add_axes((0.15, 0.15, 0.8, 0.75))
    t = np.linspace(0, 10, 400)
    ax.plot(t, np.exp(-k * t) * np.cos(3 * t), color="C1")
    ax.set_title("a damped oscillation")
    return fig


def test_damped(figure_regression):
    figure_regression.check(damped(), name="damped")


@pytest.mark.tcbviz_figure(name="returned", tolerance={"graphics_pixels": 0})
def test_returned():
    return damped()


def test_equal(figure_regression):
    figure_regression.check_equal(damped(), damped())
"""

SCENE = """
import pyvista as pv


def test_sphere(figure_regression):
    plotter = pv.Plotter(off_screen=True, window_size=(200, 150))
    plotter.add_mesh(pv.Sphere(theta_resolution=12, phi_resolution=12), color="tan")
    figure_regression.check(plotter, name="sphere")
    plotter.close()


def test_mesh(figure_regression):
    figure_regression.check(pv.Cube(), name="cube")
"""


def _project(pytester, scene=False):
    pytester.makepyfile(test_project=PROJECT)
    if scene:
        pytester.makepyfile(test_scene=SCENE)
    pytester.makeini("[pytest]\n")
    return pytester.path / "figures"


def _run(pytester, *args, **env):
    for key, value in env.items():
        os.environ[key] = value
    try:
        return pytester.runpytest_subprocess("-p", "no:cacheprovider", *args)
    finally:
        for key in env:
            del os.environ[key]


def test_no_baseline_fails_then_accept_writes_it_then_it_passes(pytester):
    root = _project(pytester)
    first = _run(pytester)
    first.assert_outcomes(failed=2, passed=1)
    first.stdout.fnmatch_lines(
        ["*figure 'damped' has no baseline*create it with:*-m pytest --tcbviz-accept*"]
    )
    accepted = _run(pytester, "--tcbviz-accept")
    accepted.assert_outcomes(passed=3)
    accepted.stdout.fnmatch_lines(["*approved (--tcbviz-accept): 2 figures written: *"])
    for name in ("damped", "returned"):
        assert (root / f"{name}.png").exists() and (root / "graphics" / f"{name}.png").exists()
        assert (root / "data" / f"{name}.json").exists()
    manifest = json.loads((root / "MANIFEST.json").read_text())["figures"]
    assert set(manifest) == {"damped", "returned"}
    assert manifest["damped"]["kind"] == "2d" and manifest["damped"]["stack"]["matplotlib"]
    again = _run(pytester)
    again.assert_outcomes(passed=3)
    again.stdout.fnmatch_lines(["*2 figures checked against*, 0 failed*"])


def test_a_real_change_fails_in_the_data_layer_and_names_the_command(pytester):
    _project(pytester)
    _run(pytester, "--tcbviz-accept")
    changed = _run(pytester, DAMPING="0.301")
    changed.assert_outcomes(failed=2, passed=1)
    changed.stdout.fnmatch_lines(
        [
            "*figure 'damped' differs from its baseline:*",
            "*data: * values differ*",
            "*approve the changes*-m pytest --tcbviz-accept*test_project.py::test_damped*",
        ]
    )
    assert (pytester.path / ".tcbviz-results" / "index.html").exists()


def test_under_xdist_the_summary_covers_every_worker(pytester):
    _project(pytester)
    _run(pytester, "--tcbviz-accept")
    result = _run(pytester, "-n", "2", DAMPING="0.301")
    result.assert_outcomes(failed=2, passed=1)
    result.stdout.fnmatch_lines(["*2 figures checked against*, 2 failed*"])


def test_the_manifest_keeps_a_projects_entries_when_tcbviz_writes_its_own(pytester):
    root = _project(pytester)
    _run(pytester, "--tcbviz-accept")
    from tcbviz.cli import main

    assert main(["figures", "note-3-catmull-rom", "--out", str(root), "--quiet"]) == 0
    manifest = json.loads((root / "MANIFEST.json").read_text())["figures"]
    assert {"damped", "returned", "note-3-catmull-rom"} <= set(manifest)
    assert list(manifest) == sorted(manifest)  # by name: the engine knows no registry order


def test_baselines_and_results_from_the_command_line(pytester):
    _project(pytester)
    _run(pytester, "--tcbviz-accept", "--tcbviz-baselines", "elsewhere/base")
    assert (pytester.path / "elsewhere" / "base" / "damped.png").exists()
    result = _run(
        pytester, "--tcbviz-baselines", "elsewhere/base", "--tcbviz-results", "out/review", DAMPING="0.31"
    )
    result.assert_outcomes(failed=2, passed=1)
    assert (pytester.path / "out" / "review" / "index.html").exists()
    result.stdout.fnmatch_lines(["*--tcbviz-accept --tcbviz-baselines elsewhere/base*"])


def test_accept_refuses_another_stack_and_accept_stack_re_records(pytester):
    root = _project(pytester)
    _run(pytester, "--tcbviz-accept")
    manifest = json.loads((root / "MANIFEST.json").read_text())
    for entry in manifest["figures"].values():
        entry["stack"]["matplotlib"] = "3.10.9"
    (root / "MANIFEST.json").write_text(json.dumps(manifest))
    refused = _run(pytester, "--tcbviz-accept", DAMPING="0.31")
    refused.assert_outcomes(failed=2, passed=1)
    refused.stdout.fnmatch_lines(["*--tcbviz-accept refuses, the stack that writes its files differs*"])
    accepted = _run(pytester, "--tcbviz-accept-stack", DAMPING="0.31")
    accepted.assert_outcomes(passed=3)
    entries = json.loads((root / "MANIFEST.json").read_text())["figures"]
    assert all(e["stack"]["matplotlib"] != "3.10.9" for e in entries.values())


def test_pyvista_scenes_and_meshes(pytester):
    _project(pytester, scene=True)
    _run(pytester, "--tcbviz-accept", "test_scene.py")
    result = _run(pytester, "test_scene.py")
    result.assert_outcomes(passed=2)
    manifest = json.loads((pytester.path / "figures" / "MANIFEST.json").read_text())["figures"]
    assert manifest["sphere"]["kind"] == "3d" and "vtk" in manifest["sphere"]["stack"]
    data = json.loads((pytester.path / "figures" / "data" / "cube.json").read_text())
    assert data  # mesh points and cells


WRONG = """
import pytest
from matplotlib.figure import Figure


def test_not_a_figure(figure_regression):
    figure_regression.check([1, 2, 3], name="numbers")


def test_no_name(figure_regression):
    figure_regression.check(Figure())


def test_twice(figure_regression):
    figure_regression.check(Figure(), name="same")
    figure_regression.check(Figure(), name="same")


def test_separator(figure_regression):
    figure_regression.check(Figure(), name="sub/dir")


def test_unknown_tolerance(figure_regression):
    figure_regression.check(Figure(), name="tol", tolerance={"pixels": 3})


def test_different(figure_regression):
    a, b = Figure(), Figure()
    a.add_subplot().plot([0, 1], [0, 1])
    b.add_subplot().plot([0, 1], [0, 1.001])
    figure_regression.check_equal(a, b)


@pytest.mark.tcbviz_figure
def test_returns_nothing():
    Figure()
"""


def test_wrong_use_gets_a_clear_error(pytester):
    pytester.makepyfile(test_wrong=WRONG)
    result = _run(pytester, "--tcbviz-accept")  # the first check of 'same' then passes
    result.assert_outcomes(failed=7)
    result.stdout.fnmatch_lines_random(
        [
            "*TypeError: a figure check takes a matplotlib Figure, a pyvista Plotter or a pyvista mesh; "
            "got builtins.list*",
            "*TypeError: check(figure, name=...) needs the baseline's name*",
            "*ValueError: figure 'same' is checked twice in this test*",
            "*FigureNameError: name must not hold a path separator; got 'sub/dir'*",
            "*ValueError: tolerance has no field 'pixels'*",
            "*FigureMismatch: the two figures differ:*",
            "*TypeError: test_returns_nothing is marked tcbviz_figure but returned None*",
        ]
    )


def test_an_unwritable_baseline_path_is_a_clear_failure_even_as_root(pytester):
    _project(pytester)
    (pytester.path / "blocker").write_text("a file where the folder should be")
    result = _run(pytester, "--tcbviz-accept", "--tcbviz-baselines", "blocker/figures", "-k", "damped")
    result.assert_outcomes(failed=1)
    result.stdout.fnmatch_lines(["*cannot write its baselines under*blocker*"])
