"""On a stack other than the baselines' (run by .ci/compat in a second venv): verdicts that
tell library drift from real changes.

Not collected by the main run (its name does not start with ``test_``): on the pinned stack
there is no drift to report. Each test first checks that the stack really differs.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from mutations import MUTATIONS

from tcbviz import _stacks as stacks
from tcbviz.figures import REGISTRY, render
from tcbviz.regression import _baseline as baseline
from tcbviz.regression._compare import check_figure

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE))
from cases import IMAGE_ONLY_ON_A_DRIFTED_STACK, MUST_FAIL  # noqa: E402  (one list of what must fail)
from helpers import FIGURES, TESTS, copy_figures  # noqa: E402

pytest_plugins = ["pytester"]


@pytest.fixture(scope="module", autouse=True)
def _drifted_stack():
    found = {}
    for name, spec in REGISTRY.items():
        found.update(
            stacks.differences(
                baseline.Baselines(FIGURES).figure_stack(name) or {}, stacks.for_kind(spec.kind)
            )
        )
    assert any(k in found for k in stacks.RASTERISERS["2d"]), f"not a drifted stack: {found}"
    print("stack differences:", stacks.describe(found))


def test_pytest_m_figures_has_no_hard_failure_and_reports_the_drift(pytester):
    copy_figures(pytester.path / "figures")  # as committed: their stack is not this one
    (pytester.path / "test_figs.py").write_text((TESTS / "figures" / "test_figure_regression.py").read_text())
    pytester.makeini("[pytest]\ntcbviz_baselines = figures\nmarkers = figures: tcbviz's figure checks\n")
    result = pytester.runpytest_subprocess("-m", "figures", "-p", "no:cacheprovider", "-n", "2")
    print(result.stdout.str()[-6000:])
    result.assert_outcomes(passed=len(REGISTRY) + 1)
    result.stdout.fnmatch_lines(["*baselines rendered with*; this run*; differences: *matplotlib*"])
    result.stdout.no_fnmatch_line("*differences: none*")


@pytest.mark.parametrize("mutation", list(MUTATIONS))
def test_every_real_change_still_fails_or_is_reported(mutation):
    """Every figure whose maths a mutation changes still fails; the image-only change (a
    math font) must at least be reported as drift in the figures where it can be told apart
    from drift, since the image layer is advisory here."""
    math_font = mutation == "math typeset in another font"
    for name in IMAGE_ONLY_ON_A_DRIFTED_STACK if math_font else MUST_FAIL[mutation]:
        with MUTATIONS[mutation]():
            outcome = check_figure(FIGURES, render(REGISTRY[name], graphics=False))
        if math_font:
            assert not outcome.passed or outcome.drift, name
        else:
            assert not outcome.passed, (mutation, name)


def test_accept_refuses_on_this_stack(tmp_path):
    root = copy_figures(tmp_path / "figures")
    done = subprocess.run(
        [sys.executable, "-m", "tcbviz", "figures", "--accept", "--out", str(root)],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 1, done.stderr
    assert "refusing to --accept" in done.stderr and "bash .ci/setup" in done.stderr
