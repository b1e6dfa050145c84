"""Output the docs quote, produced again and compared, so that a quoted message cannot go
stale; and what the new figures' captions claim, checked on the curves they draw.

Oracles: a real pytest run of the figure check under a mutation (its own failure message),
the registry, and hand-derived tangents.
"""

from __future__ import annotations

import re
import shutil

import numpy as np
import pytest
from helpers import FIGURES, ROOT

from tcbviz import TCBSpline

QUOTED = ROOT / "docs" / "usage" / "regression.rst"
CHECK = """
from mutations import weight_sign_error

from tcbviz import figures


def test_note5(figure_regression):
    with weight_sign_error():
        figure_regression.check(figures.render(figures.get("note-5-continuity"), graphics=False))
"""


def _quoted_failure() -> list[str]:
    text = QUOTED.read_text()
    block = text.split("    figure 'note-5-continuity' differs from its baseline:", 1)[1]
    lines = ["figure 'note-5-continuity' differs from its baseline:"]
    for line in block.splitlines()[1:]:
        if not line.startswith("    "):
            break
        lines.append(line[4:])
    return lines


def test_the_regression_pages_failure_message_is_the_real_one(pytester):
    shutil.copytree(FIGURES, pytester.path / "figures")
    pytester.makepyfile(test_note5=CHECK)
    shutil.copyfile(ROOT / "tests" / "mutations.py", pytester.path / "mutations.py")
    pytester.makeini("[pytest]\n")
    run = pytester.runpytest_subprocess("-p", "no:cacheprovider")
    run.assert_outcomes(failed=1)
    out = run.stdout.str()
    start = out.index("figure 'note-5-continuity' differs from its baseline:")
    real = [re.sub(r"^E\s{0,11}", "", line) for line in out[start:].splitlines()[:8]]
    real = [line.replace(f"{pytester.path}/", "").strip() for line in real]
    real = [re.sub(r"\S*/tcbviz figures", ".venv/bin/tcbviz figures", line) for line in real]
    assert [line.strip() for line in _quoted_failure()] == real


def test_the_pages_figure_counts_are_the_registrys():
    """Where a page states how many figures there are now, it is the registry's count."""
    from tcbviz.figures import REGISTRY

    two_d = sum(spec.kind == "2d" for spec in REGISTRY.values())
    text = " ".join(QUOTED.read_text().split())
    assert f"tcbviz 0.1.0, {len(REGISTRY)} figures" in text
    assert f"the {two_d} 2-D figures took" in text and f"all {len(REGISTRY)} figures, 3-D included" in text


# ---- what the new figures' captions say ---------------------------------------------------

BEND = np.array([[0.0, 0.0], [4.0, 3.0], [9.0, 1.0]])


def test_the_kinds_of_smoothness_are_what_the_panels_say():
    """Hand-derived: τ = 1 zeroes both tangents; the per-segment eqs 8–9 with steps 1 and 3
    give parallel tangents in the ratio (Δ₋/Δ₊)² = 1/9; γ = 0.7 at a bend is a corner."""
    plain = TCBSpline(BEND)
    assert np.array_equal(plain.incoming[1], plain.outgoing[1])
    tight = TCBSpline(BEND, tension=[0.0, 1.0, 0.0])
    assert not tight.incoming[1].any() and not tight.outgoing[1].any()
    uneven = TCBSpline(BEND, [0.0, 1.0, 4.0], rule="kochanek-bartels")
    tin, tout = uneven.incoming[1], uneven.outgoing[1]
    assert abs(tin[0] * tout[1] - tin[1] * tout[0]) < 1e-12  # parallel
    assert np.linalg.norm(tout) / np.linalg.norm(tin) == pytest.approx(1 / 9)
    corner = TCBSpline(BEND, continuity=[0.0, 0.7, 0.0])
    tin, tout = corner.incoming[1], corner.outgoing[1]
    assert abs(tin[0] * tout[1] - tin[1] * tout[0]) > 1.0  # not parallel: neither G¹ nor C¹


def test_continuity_on_parallel_chords_keeps_the_line_and_jumps_the_speed():
    """The continuity page's numbers: (1.75, 1.75) and (1.25, 1.25) at key 1."""
    points = np.array([[0.0, 0.0], [1.0, 1.0], [3.0, 3.0], [4.0, 4.0]])
    spline = TCBSpline(points, continuity=[0.0, 0.5, 0.5, 0.0], ends="duplicate")
    assert spline.incoming[1].tolist() == [1.75, 1.75] and spline.outgoing[1].tolist() == [1.25, 1.25]
    xy = spline(np.linspace(0, 3, 301))
    assert np.allclose(xy[:, 0], xy[:, 1])  # a straight line: G¹ throughout
