"""The pytest plugin end to end (pytester): xdist, stale results, stack-aware verdicts, approvals.

A stack mismatch is faked without installing another matplotlib: the copied baselines'
MANIFEST.json says they were rendered by matplotlib 3.10.9 with FreeType 2.6.1.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from cases import IMAGE_ONLY_ON_A_DRIFTED_STACK, MUST_FAIL
from helpers import copy_figures, made_once, restamp

from tcbviz._stacks import for_kind
from tcbviz.cli import main
from tcbviz.figures import REGISTRY
from tcbviz.regression import _baseline as baseline

IMAGE_ONLY = IMAGE_ONLY_ON_A_DRIFTED_STACK
SWAPPED = MUST_FAIL["incoming and outgoing swapped"]  # what swapped tangents fail
CHECKS = len(REGISTRY) + 1  # every figure, and the orphan-baseline check


def _fake_old_stack(root: Path) -> None:
    """The running stack for every figure, but matplotlib 3.10.9 and FreeType 2.6.1 for 2-D."""
    restamp(root, kinds=("2d",), matplotlib="3.10.9", freetype="2.6.1")


@pytest.fixture
def drifted(figure_run, tmp_path_factory) -> pytest.LineMatcher:
    """``figure_run`` after a full run under another math font on a faked old stack, with
    pytest's cache; the run's output. The two drifted-stack tests start from that same run:
    it is made once per test run, and each test gets a copy of its folder (review page and
    filled cache included)."""

    def make(pytester):
        _fake_old_stack(figure_run.setup(mutation="math_font_changed"))
        first = figure_run.run(cache=True)
        first.assert_outcomes(passed=CHECKS)
        (pytester.path / "first-run.txt").write_text(first.stdout.str())

    made_once(figure_run.pytester, tmp_path_factory.getbasetemp() / "drifted-first-run", make)
    return pytest.LineMatcher((figure_run.path / "first-run.txt").read_text().splitlines())


def test_xdist_workers_results_are_merged_in_the_controller(figure_run):
    """Under -n 2 each worker overwrote index.html and the summary was missing."""
    figure_run.setup(mutation="swapped_tangents")
    result = figure_run.run("-n", "2")
    result.assert_outcomes(failed=len(SWAPPED), passed=CHECKS - len(SWAPPED))
    result.stdout.fnmatch_lines(
        ["*tcbviz figure regression*", f"*{len(REGISTRY)} figures checked against*, {len(SWAPPED)} failed*"]
    )
    page = (figure_run.path / ".tcbviz-results" / "index.html").read_text()
    assert f"{len(SWAPPED)} figure(s) differ" in page
    for name in SWAPPED:
        assert f'id="{name}"' in page


def test_a_green_run_retires_the_previous_review_page(figure_run):
    figure_run.setup(mutation="swapped_tangents")
    figure_run.run("-k", "note-5 or note-3")
    results = figure_run.path / ".tcbviz-results"
    assert (results / "index.html").exists() and (results / "note-5-continuity").exists()
    figure_run.mutate(None)
    result = figure_run.run("-k", "note-5 or note-3")
    result.assert_outcomes(passed=2)
    assert not results.exists(), sorted(p.name for p in results.rglob("*"))


def test_the_approve_command_names_baselines_kept_elsewhere(figure_run):
    figure_run.setup(baselines="elsewhere/baselines", mutation="swapped_tangents")
    result = figure_run.run("-k", "note-5")
    result.stdout.fnmatch_lines(["*tcbviz figures --accept --out elsewhere/baselines note-5-continuity*"])


def test_a_drifted_stack_reports_the_image_layer_and_fails_only_real_changes(figure_run, drifted):
    """An image-only change (another math font) on a stack whose rasteriser differs from the
    baselines' is reported, not failed (every check passed: ``drifted``); the summary says
    what differs."""
    drifted.fnmatch_lines(
        [
            "*baselines rendered with*matplotlib 3.10.9*; this run*matplotlib*differences: *matplotlib "
            "3.10.9 -> *freetype 2.6.1 -> *",
            f"*{len(REGISTRY)} figures checked against*, 0 failed, {len(IMAGE_ONLY)} with image drift*",
            "*drift  note-4-tension: image: * pixels differ beyond anti-aliasing*(reported, not failed*",
        ]
    )
    page = (figure_run.path / ".tcbviz-results" / "index.html").read_text()
    assert "drifted" in page and "matplotlib 3.10.9 -&gt;" in page
    # strict: the image-only figures now fail, and one the mutation leaves alone still passes
    # (a subset: the non-strict run above covered every figure)
    chosen = [*IMAGE_ONLY, "note-3-catmull-rom"]
    strict = figure_run.run("--tcbviz-strict", "-k", " or ".join(chosen))
    strict.assert_outcomes(failed=len(IMAGE_ONLY), passed=1)
    strict.stdout.fnmatch_lines(["*stack differs from the baselines': matplotlib 3.10.9 -> *"])


def test_a_drifted_stack_still_fails_every_real_change(figure_run, drifted):
    """Also after a drifted run has filled pytest's cache of image verdicts (``drifted``): the
    cache is keyed by the PNG just rendered, so a real change can never hit a remembered pass."""
    assert list((figure_run.path / ".pytest_cache").rglob("*imagediff*")), "the cache was filled"
    figure_run.mutate("swapped_tangents")
    result = figure_run.run(cache=True)
    result.assert_outcomes(failed=len(SWAPPED), passed=CHECKS - len(SWAPPED))
    result.stdout.fnmatch_lines(["*approve: the stack differs from the baselines'*--accept-stack*"])


def test_accept_refuses_on_another_stack_and_accept_stack_restamps(tmp_path, capsys):
    root = tmp_path / "figures"
    copy_figures(root)
    _fake_old_stack(root)
    before = {p: p.read_bytes() for p in root.rglob("*") if p.is_file()}
    assert main(["figures", "--accept", "--out", str(root)]) == 1
    err = capsys.readouterr().err
    assert "refusing to --accept" in err and "matplotlib 3.10.9 -> " in err and "bash .ci/setup" in err
    assert before == {p: p.read_bytes() for p in root.rglob("*") if p.is_file()}
    assert main(["figures", "--accept-stack", "note-3-catmull-rom", "--out", str(root)]) == 2
    assert main(["figures", "--accept-stack", "--out", str(root)]) == 0
    for name, entry in baseline.Baselines(root).read_manifest()["figures"].items():
        assert entry["stack"] == for_kind(entry["kind"]), name
    # the stacks agree again, for a figure of each kind (the loop above read every entry)
    assert main(["figures", "--accept", "note-3-catmull-rom", "space-curve", "--out", str(root)]) == 0


def test_accept_is_not_refused_for_packages_that_write_no_file(tmp_path, capsys):
    """numpy and scipy draw no pixels: another version of them must not block --accept (D.1)."""
    root = tmp_path / "figures"
    copy_figures(root)
    restamp(root, numpy="1.26.0", scipy="1.11.0")
    assert main(["figures", "--accept", "note-3-catmull-rom", "--out", str(root), "-j", "1"]) == 0
    assert "refusing" not in capsys.readouterr().err
    restamp(root, kinds=("2d",), pillow="9.0.0")  # Pillow encodes the PNGs: that one refuses
    assert main(["figures", "--accept", "note-3-catmull-rom", "--out", str(root), "-j", "1"]) == 1
    err = capsys.readouterr().err
    assert "pillow 9.0.0 -> " in err and "pip install pillow==9.0.0" in err and "--accept-stack" in err


def test_a_failure_shows_the_test_not_the_plugin_and_a_command_that_runs(figure_run):
    """No plugin source in the traceback (C.12), the approve command is one that exists here,
    and one figure is 'figure', not 'figures'."""
    figure_run.setup(mutation="swapped_tangents")
    result = figure_run.run("-k", "note-5")
    result.assert_outcomes(failed=1)
    text = result.stdout.str()
    assert "def check(self" not in text and "__tracebackhide__" not in text
    assert "1 figure checked against" in text
    command = next(line for line in text.splitlines() if "approve the changes" in line).split(": ", 1)[1]
    executable = command.split(" figures --accept")[0]
    assert Path(executable).exists() or shutil.which(executable), command


def test_each_figure_is_drawn_once_per_mutation_and_never_reused_across_mutations(
    figure_run, tmp_path, monkeypatch
):
    """The plugin tests' runs share renders (render_cache.py): a second run under the same
    mutation draws nothing, and a run under another mutation, or none, draws its own."""
    from render_cache import DRAWS, FOLDER

    monkeypatch.setenv(FOLDER, str(tmp_path))  # this test's own folder: no other test's draws
    figure_run.setup(mutation="swapped_tangents")
    pick = ("-k", "note-5 or note-3")
    figure_run.run(*pick).assert_outcomes(failed=1, passed=1)
    figure_run.run(*pick).assert_outcomes(failed=1, passed=1)  # the same verdicts from reused renders
    figure_run.mutate(None)
    figure_run.run(*pick).assert_outcomes(passed=2)
    draws = sorted((tmp_path / DRAWS).read_text().splitlines())
    assert draws == [
        "graphics note-5-continuity swapped_tangents",  # its PNG differs: the check needs the layer
        "render note-3-catmull-rom None",
        "render note-3-catmull-rom swapped_tangents",
        "render note-5-continuity None",
        "render note-5-continuity swapped_tangents",
    ]


def test_the_entry_point_plugin_imports_almost_nothing():
    """Every pytest run of every project that installs tcbviz imports the plugin: it must pull
    in a few tcbviz modules and neither numpy nor matplotlib (oracle: sys.modules of a fresh
    interpreter), and register no marker of tcbviz's own."""
    code = (
        "import sys, pytest; before = set(sys.modules); import tcbviz.regression._plugin as p; "
        "new = set(sys.modules) - before; "
        "print(sorted(m for m in new if m.startswith('tcbviz'))); "
        "print(sorted({m.split('.')[0] for m in new} & {'numpy', 'matplotlib', 'scipy', 'PIL', 'pyvista'}))"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    tcbviz_modules, heavy = done.stdout.splitlines()
    import ast

    assert len(ast.literal_eval(tcbviz_modules)) <= 5 and ast.literal_eval(heavy) == []
    import inspect

    from tcbviz.regression import _plugin as pytest_plugin

    assert '"figures' not in inspect.getsource(pytest_plugin.pytest_configure)
