"""The pytest plugin end to end (pytester): xdist, stale results, stack-aware verdicts, approvals.

A stack mismatch is faked without installing another matplotlib: the copied baselines'
MANIFEST.json says they were rendered by matplotlib 3.10.9 with FreeType 2.6.1.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from cases import IMAGE_ONLY_ON_A_DRIFTED_STACK, MUST_FAIL
from helpers import copy_figures, restamp

from tcbviz import baseline
from tcbviz.cli import main
from tcbviz.figures import REGISTRY
from tcbviz.stacks import for_kind

HERE = Path(__file__).parent
IMAGE_ONLY = IMAGE_ONLY_ON_A_DRIFTED_STACK
SWAPPED = MUST_FAIL["incoming and outgoing swapped"]  # what swapped tangents fail
CHECKS = len(REGISTRY) + 1  # every figure, and the orphan-baseline check

MUTATED = """
import tcbviz.testing
_mutation = tcbviz.testing.{mutation}()
_mutation.__enter__()
"""


def _setup(pytester: pytest.Pytester, baselines: str = "figures", mutation: str | None = None) -> Path:
    root = pytester.path / baselines
    if not root.exists():
        copy_figures(root)
        restamp(root)  # the baselines' own stack is the running one, whatever this machine has
    pytester.makeini(f"[pytest]\ntcbviz_baselines = {baselines}\n")
    (pytester.path / "test_figs.py").write_text((HERE / "test_figure_regression.py").read_text())
    if mutation:
        pytester.makeconftest(MUTATED.format(mutation=mutation))
    return root


def _fake_old_stack(root: Path) -> None:
    """The running stack for every figure, but matplotlib 3.10.9 and FreeType 2.6.1 for 2-D."""
    restamp(root, kinds=("2d",), matplotlib="3.10.9", freetype="2.6.1")


def test_xdist_workers_results_are_merged_in_the_controller(pytester):
    """Under -n 2 each worker overwrote index.html and the summary was missing."""
    _setup(pytester, mutation="swapped_tangents")
    result = pytester.runpytest_subprocess("-m", "figures", "-p", "no:cacheprovider", "-n", "2")
    result.assert_outcomes(failed=len(SWAPPED), passed=CHECKS - len(SWAPPED))
    result.stdout.fnmatch_lines(
        ["*tcbviz figure regression*", f"*{len(REGISTRY)} figures checked against*, {len(SWAPPED)} failed*"]
    )
    page = (pytester.path / ".tcbviz-results" / "index.html").read_text()
    assert f"{len(SWAPPED)} figure(s) differ" in page
    for name in SWAPPED:
        assert f'id="{name}"' in page


def test_a_green_run_retires_the_previous_review_page(pytester):
    _setup(pytester, mutation="swapped_tangents")
    pytester.runpytest_subprocess("-m", "figures", "-p", "no:cacheprovider", "-k", "note-5 or note-3")
    results = pytester.path / ".tcbviz-results"
    assert (results / "index.html").exists() and (results / "note-5-continuity").exists()
    (pytester.path / "conftest.py").unlink()
    result = pytester.runpytest_subprocess(
        "-m", "figures", "-p", "no:cacheprovider", "-k", "note-5 or note-3"
    )
    result.assert_outcomes(passed=2)
    assert not results.exists(), sorted(p.name for p in results.rglob("*"))


def test_the_approve_command_names_baselines_kept_elsewhere(pytester):
    _setup(pytester, baselines="elsewhere/baselines", mutation="swapped_tangents")
    result = pytester.runpytest_subprocess("-m", "figures", "-p", "no:cacheprovider", "-k", "note-5")
    result.stdout.fnmatch_lines(["*tcbviz figures --accept --out elsewhere/baselines note-5-continuity*"])


def test_a_drifted_stack_reports_the_image_layer_and_fails_only_real_changes(pytester):
    """An image-only change (another math font) on a stack whose rasteriser differs from the
    baselines' is reported, not failed; the summary says what differs."""
    _fake_old_stack(_setup(pytester, mutation="math_font_changed"))
    result = pytester.runpytest_subprocess("-m", "figures", "-p", "no:cacheprovider")
    result.assert_outcomes(passed=CHECKS)
    result.stdout.fnmatch_lines(
        [
            "*baselines rendered with*matplotlib 3.10.9*; this run*matplotlib*differences: *matplotlib "
            "3.10.9 -> *freetype 2.6.1 -> *",
            f"*{len(REGISTRY)} figures checked against*, 0 failed, {len(IMAGE_ONLY)} with image drift*",
            "*drift  note-4-tension: image: * pixels differ beyond anti-aliasing*(reported, not failed*",
        ]
    )
    page = (pytester.path / ".tcbviz-results" / "index.html").read_text()
    assert "drifted" in page and "matplotlib 3.10.9 -&gt;" in page
    # strict: the image-only figures now fail, and one the mutation leaves alone still passes
    # (a subset: the non-strict run above covered every figure)
    chosen = [*IMAGE_ONLY, "note-3-catmull-rom"]
    strict = pytester.runpytest_subprocess(
        "-m", "figures", "-p", "no:cacheprovider", "--tcbviz-strict", "-k", " or ".join(chosen)
    )
    strict.assert_outcomes(failed=len(IMAGE_ONLY), passed=1)
    strict.stdout.fnmatch_lines(["*stack differs from the baselines': matplotlib 3.10.9 -> *"])


def test_a_drifted_stack_still_fails_every_real_change(pytester):
    """Also after a drifted run has filled pytest's cache of image verdicts: the cache is
    keyed by the PNG just rendered, so a real change can never hit a remembered pass."""
    _fake_old_stack(_setup(pytester, mutation="math_font_changed"))
    pytester.runpytest_subprocess("-m", "figures").assert_outcomes(passed=CHECKS)
    assert list((pytester.path / ".pytest_cache").rglob("*imagediff*")), "the cache was filled"
    pytester.makeconftest(MUTATED.format(mutation="swapped_tangents"))
    result = pytester.runpytest_subprocess("-m", "figures")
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
    for name, entry in baseline.read_manifest(root)["figures"].items():
        assert entry["stack"] == for_kind(entry["kind"]), name
    assert main(["figures", "--accept", "--out", str(root)]) == 0  # the stacks agree again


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


def test_a_failure_shows_the_test_not_the_plugin_and_a_command_that_runs(pytester):
    """No plugin source in the traceback (C.12), the approve command is one that exists here,
    and one figure is 'figure', not 'figures'."""
    _setup(pytester, mutation="swapped_tangents")
    result = pytester.runpytest_subprocess("-m", "figures", "-p", "no:cacheprovider", "-k", "note-5")
    result.assert_outcomes(failed=1)
    text = result.stdout.str()
    assert "def check(self" not in text and "__tracebackhide__" not in text
    assert "1 figure checked against" in text
    command = next(line for line in text.splitlines() if "approve the changes" in line).split(": ", 1)[1]
    executable = command.split(" figures --accept")[0]
    assert Path(executable).exists() or shutil.which(executable), command
