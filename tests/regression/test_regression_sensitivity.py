"""The figure checks themselves: they fail on real changes and pass on re-render noise.

Every change here is a mutation of a real code path (tests/mutations.py), never an edited image.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from cases import MUST_FAIL, TWO_D
from helpers import FIGURES, ROOT, copy_baselines
from mutations import MUTATIONS, font_drift
from PIL import Image

from tcbviz.figures import REGISTRY, render
from tcbviz.regression._compare import check_figure

BASELINES = FIGURES  # the repository's, wherever pytest runs from


def failures(names, context, root=BASELINES):
    """The figures among ``names`` that fail their check while ``context`` is active."""
    failed = {}
    for name in names:
        with context():  # the graphics layer, if needed, renders inside check_figure
            outcome = check_figure(root, render(REGISTRY[name], graphics=False))
        if not outcome.passed:
            failed[name] = outcome
    return failed


@pytest.mark.parametrize("mutation", list(MUTATIONS))
def test_every_mutation_fails_the_figures_it_changes(mutation):
    failed = failures(MUST_FAIL[mutation], MUTATIONS[mutation])
    assert sorted(failed) == sorted(MUST_FAIL[mutation])


def test_a_shift_fails_the_strict_graphics_layer_not_only_the_data():
    """A one-pixel shift is caught by the pixels too, not just the axes position in data."""
    failed = failures(["note-3-catmull-rom"], MUTATIONS["drawing shifted by 1 px"])
    outcome = failed["note-3-catmull-rom"]
    assert outcome.graphics is not None and outcome.graphics.differing > 1000
    assert any(r.startswith("graphics") for r in outcome.reasons)


def test_tension_change_of_a_hundredth_is_caught_by_the_data_layer():
    """Too small for pixel metrics (REFERENCE §7); the data layer names the values."""
    outcome = failures(["note-4-tension"], MUTATIONS["tension +0.01 at key 3"])["note-4-tension"]
    assert outcome.data.mismatches > 100
    assert outcome.reasons[0].startswith("data:")


def test_font_drift_passes_every_2d_figure_where_freetype_differs(tmp_path):
    """Other text hinting (a stand-in for a FreeType change) is re-render noise where the
    baselines were rendered by another FreeType: all pass, the drift is reported."""
    root = copy_baselines(tmp_path / "figures", kinds=("2d",), freetype="2.6.1")
    assert failures(TWO_D, font_drift, root) == {}


def test_on_the_baselines_own_stack_any_image_change_fails(tmp_path):
    """The same figure on the same stack is the same bytes, so hinting drift there is a real
    change; and so is a hand edit of the PNG, even one pixel."""
    root = copy_baselines(tmp_path / "figures")
    assert sorted(failures(TWO_D, font_drift, root)) == sorted(TWO_D)
    for pixels in (1, 49, 400):
        image = np.asarray(Image.open(root / "note-4-tension.png").convert("RGB")).copy()
        side = int(pixels**0.5)
        image[100 : 100 + side, 100 : 100 + side] = (255, 0, 0)
        Image.fromarray(image).save(root / "note-4-tension.png")
        outcome = check_figure(root, render(REGISTRY["note-4-tension"], graphics=False))
        assert not outcome.passed, pixels
        assert any("not the PNG the manifest records" in r for r in outcome.reasons)
        counted = f"{side * side} pixel differs" if side == 1 else f"{side * side} pixels differ"
        assert any(counted in r and "same stack" in r for r in outcome.reasons)
        shutil.copy(FIGURES / "note-4-tension.png", root / "note-4-tension.png")


def test_fresh_process_rerender_passes_every_figure(fresh_renders):
    """Every figure, drawn by a new interpreter, passes against figures/ (``fresh_renders``:
    each of its two processes checks half of them)."""
    for run in fresh_renders:
        assert run.returncode == 0, run.stderr[-3000:]
    assert [run.stdout.splitlines()[0] for run in fresh_renders] == ["FAILED []"] * 2


def test_pytest_m_figures_fails_under_a_mutation_and_writes_the_review_page(figure_run):
    figure_run.setup(mutation="swapped_tangents")
    result = figure_run.run("-k", "note-5 or note-3")
    result.assert_outcomes(failed=1, passed=1)
    result.stdout.fnmatch_lines(
        [
            "*figure 'note-5-continuity' differs from its baseline*",
            "*2 figures checked against*, 1 failed*",
            "*tcbviz figures --accept note-5-continuity*",
        ]
    )
    page = figure_run.path / ".tcbviz-results" / "index.html"
    assert "note-5-continuity" in page.read_text()
    assert (figure_run.path / ".tcbviz-results" / "note-5-continuity" / "diff.png").exists()


def test_pytest_m_figures_passes_untouched_and_flags_missing_and_orphan_baselines(figure_run):
    figure_run.setup()
    result = figure_run.run("-k", "note-3")
    result.assert_outcomes(passed=1)
    (figure_run.path / "figures" / "note-3-catmull-rom.png").unlink()
    (figure_run.path / "figures" / "retired-figure.png").write_bytes(b"x")
    result = figure_run.run("-k", "note-3 or every_baseline")
    result.assert_outcomes(failed=2)
    result.stdout.fnmatch_lines(
        [
            "*has no baseline*create it with: *tcbviz figures --accept note-3-catmull-rom*",
            "*baseline without a figure: *retired-figure.png*",
        ]
    )


def test_review_page_works_offline_in_a_real_browser(tmp_path, browser):
    """The review page loads with no network and no console error, and its slider moves."""
    from mutations import weight_sign_error

    from tcbviz.regression._review import write_failure, write_review

    with weight_sign_error():
        outcome = check_figure(BASELINES, render(REGISTRY["note-5-continuity"], graphics=False))
    write_failure(tmp_path, Path(BASELINES), outcome)
    header = "baselines rendered with matplotlib 3.11.2; this run matplotlib 3.11.2; differences: none"
    approve = "To approve: tcbviz figures --accept note-5-continuity"
    page_path = write_review(tmp_path, Path(BASELINES), [outcome.name], header, approve)
    errors, requests = [], []
    page = browser.new_page()
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("request", lambda r: requests.append(r.url))
    page.goto(page_path.as_uri())
    page.locator("input[type=range]").first.fill("30")
    clip = page.evaluate("document.querySelector('.slider .over').style.clipPath")
    sizes = page.evaluate("Array.from(document.images).map(i => i.naturalWidth)")
    page.close()
    assert errors == []
    assert [u for u in requests if not u.startswith(("file:", "data:"))] == []
    assert clip == "inset(0px 0px 0px 30%)"
    assert len(sizes) >= 4 and all(sizes)
    text = page_path.read_text()
    assert "tcbviz figures --accept note-5-continuity" in text and header in text
    assert "data: " in text and "(fails)" in text  # the verdict, from the folder's summary.json
    assert "np.float64" not in text


def test_the_committed_evidence_covers_every_figure_of_the_registry():
    """The regression guide quotes docs/tolerance-summary.txt and -evidence.txt, written by
    benchmarks/tolerance_evidence.py --write: a figure added without re-running it fails
    here, instead of leaving the guide's counts stale."""
    docs = ROOT / "docs"
    table = (docs / "tolerance-evidence.txt").read_text().splitlines()[1:]
    assert {line.split()[0] for line in table} == set(REGISTRY)
    two_d = sum(spec.kind == "2d" for spec in REGISTRY.values())
    first = (docs / "tolerance-summary.txt").read_text().splitlines()[0]
    assert first == f"figures: {len(REGISTRY)} ({two_d} 2-D, {len(REGISTRY) - two_d} 3-D)"
