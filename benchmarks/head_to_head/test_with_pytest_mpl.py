"""The project's suite as a pytest-mpl and pytest-pyvista user writes it."""

import pytest

from figures import MATPLOTLIB, PYVISTA


@pytest.mark.parametrize("build", MATPLOTLIB, ids=lambda f: f.__name__)
@pytest.mark.mpl_image_compare(baseline_dir="mpl-baseline", style="default")
def test_matplotlib(build):
    return build()


@pytest.mark.parametrize("build", PYVISTA, ids=lambda f: f.__name__)
def test_pyvista(build, verify_image_cache):
    plotter = build()
    plotter.show()
