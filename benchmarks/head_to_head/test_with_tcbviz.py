"""The same suite with tcbviz's figure_regression."""

import pytest

from figures import MATPLOTLIB, PYVISTA


@pytest.mark.parametrize("build", MATPLOTLIB + PYVISTA, ids=lambda f: f.__name__)
def test_figure(build, figure_regression):
    figure = build()
    figure_regression.check(figure, name=build.__name__)
    if hasattr(figure, "close"):
        figure.close()
