"""Figure regression checks: every registry figure against its committed baseline.

``pytest -m figures`` runs exactly these. Each check re-renders the figure and compares its
data (tight float tolerance), its text-free graphics layer (strict) and its full image
(anti-aliasing-aware, per-figure tolerance); see tcbviz.regression._compare and the docs' regression guide.
"""

from __future__ import annotations

import pytest

from tcbviz import figures
from tcbviz.regression import Baselines

pytestmark = pytest.mark.figures


@pytest.mark.parametrize("name", list(figures.REGISTRY))
def test_figure_matches_its_baseline(figure_regression, name):
    # tcbviz's figures reach the engine as any client's do: rendered, under their subject
    figure_regression.check(figures.render(figures.get(name), graphics=False))


def test_every_baseline_belongs_to_a_figure(figure_regression):
    """A baseline file that no registry figure owns is an error, not litter."""
    assert [str(p) for p in Baselines(figure_regression.baselines).orphans(figures.REGISTRY)] == []
