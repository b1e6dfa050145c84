"""``pytest --tcbviz-mpl`` on a pytest-pyvista suite: tests that ask for ``verify_image_cache``
and show plotters, their files unchanged, checked through tcbviz's three layers (pytester;
pytest-pyvista 0.3 installed beside tcbviz, as in a project moving).

The suite is written as pytest-pyvista's README writes one (``Plotter.show()``, a mesh's
``plot()``, two plotters in one test, the fixture's ``skip`` and ``high_variance_test``, an
``image_cache_dir`` in the ini file); its PNG cache is made by pytest-pyvista itself
(``--add_missing_images``). Oracles: pytest's outcomes, the files in the cache folder,
pytest-pyvista's own verdict on that folder, and the callback a test gives ``show``.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest
from helpers import unimportable

pytestmark = pytest.mark.figures

SUITE = """
import os

import pytest
import pyvista as pv

pv.OFF_SCREEN = True
RADIUS = float(os.environ.get("RADIUS", "1"))


@pytest.fixture(autouse=True)
def _theme():
    pv.global_theme.load_theme(pv.plotting.themes._TestingTheme())


def test_sphere(verify_image_cache):
    pl = pv.Plotter()
    pl.add_mesh(pv.Sphere(radius=RADIUS), color="tan")
    pl.show()


def test_two_views(verify_image_cache):
    verify_image_cache.high_variance_test = True  # pytest-pyvista's wider RMS: not used here
    for view in ("xy", "yz"):
        pl = pv.Plotter()
        pl.add_mesh(pv.Cone(radius=0.5 * RADIUS), color="steelblue")
        pl.camera_position = view
        pl.show()


def test_mesh_plot(verify_image_cache):
    pv.Cube(x_length=RADIUS).plot(color="white")


def test_skipped(verify_image_cache):
    verify_image_cache.skip = True
    pv.Sphere(radius=RADIUS).plot()


def test_their_own_callback(verify_image_cache):
    seen = []
    pl = pv.Plotter()
    pl.add_mesh(pv.Cylinder())
    pl.show(before_close_callback=seen.append)
    assert seen == [pl]
"""
INI = "[pytest]\nimage_cache_dir = cache\n"
NAMES = {"sphere", "two_views", "two_views_1", "mesh_plot", "their_own_callback"}
#: Where ``bash .ci/setup --tests`` installs pytest-pyvista: a folder that only these tests
#: put on the path (installed in the venv, its plugin would load into every pytest run there).
ORACLE = Path(sys.prefix) / "pytest-pyvista"


def _run(pytester, *args, **env):
    """A run with pytest-pyvista installed beside tcbviz (and pytest's cache plugin, which
    pytest-pyvista needs)."""
    from helpers import require

    require((ORACLE / "pytest_pyvista").is_dir(), f"pytest-pyvista (in {ORACLE})")
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("PYTHONPATH", str(ORACLE))
        for key, value in env.items():
            patch.setenv(key, value)
        return pytester.runpytest_subprocess(*args)


def _suite(pytester):
    pytester.makepyfile(test_views=SUITE)
    pytester.makeini(INI)
    return pytester.path


def _without_pytest_pyvista(pytester, *args):
    """A run in which pytest-pyvista cannot be imported and its plugin is not loaded (a plugin
    loaded first puts a finder that refuses it ahead of every other)."""
    pytester.makepyfile(gone=unimportable("pytest_pyvista"))
    options = ("-p", "gone", "-p", "no:pyvista", "-p", "no:cacheprovider", "-W", "error")
    return pytester.runpytest_subprocess(*options, *args)


def test_a_pytest_pyvista_suite_runs_unchanged_approves_once_and_reruns_clean(pytester):
    root = _suite(pytester)
    # the cache as the project has it, made by pytest-pyvista
    made = _run(pytester, "--add_missing_images")
    made.assert_outcomes(passed=5)
    assert {p.stem for p in (root / "cache").glob("*.png")} == NAMES
    first = _run(pytester, "--tcbviz-mpl")
    first.assert_outcomes(failed=4, passed=1)  # no data or text-free layer yet; one skips its check
    first.stdout.fnmatch_lines(["*has no baseline*an image baseline is there*--tcbviz-accept --tcbviz-mpl*"])
    accepted = _run(pytester, "--tcbviz-mpl", "--tcbviz-accept")
    accepted.assert_outcomes(passed=5)
    # pytest-pyvista's PNGs are the oracle of the scene: the same plotter on the same stack
    # gives the same pixels, so each is adopted as the image layer, and says so
    notes = [
        line for line in accepted.stdout.lines if "adopted as the image" in line or "re-recorded" in line
    ]
    assert len(notes) == 5 and all("adopted" in line for line in notes), accepted.stdout.str()
    manifest = json.loads((root / "cache" / "MANIFEST.json").read_text())["figures"]
    assert set(manifest) == NAMES
    clean = _run(pytester, "--tcbviz-mpl")
    clean.assert_outcomes(passed=5)
    clean.stdout.fnmatch_lines(["*5 figures checked against*cache, 0 failed*"])
    # installed but blocked (-p no:pyvista): tcbviz defines its options and ini name itself
    _run(pytester, "--tcbviz-mpl", "-p", "no:pyvista", "-W", "error").assert_outcomes(passed=5)
    # without the flag pytest-pyvista is back in charge, and the folder tcbviz wrote is its cache
    theirs = _run(pytester)
    theirs.assert_outcomes(passed=5)
    changed = _run(pytester, "--tcbviz-mpl", RADIUS="1.002")  # a 0.2 % change of size
    changed.assert_outcomes(failed=3, passed=2)
    changed.stdout.fnmatch_lines(["*figure 'sphere' differs from its baseline*"])


def test_without_pytest_pyvista_its_options_and_ini_name_still_work(pytester):
    """A project that removed pytest-pyvista keeps its ini value and flags: tcbviz defines them
    (oracle: pytest accepts them with warnings as errors, and the files land where they say)."""
    root = _suite(pytester)
    added = _without_pytest_pyvista(pytester, "--tcbviz-mpl", "--add_missing_images")
    assert added.ret == 0, added.stdout.str() + added.stderr.str()
    assert set(json.loads((root / "cache" / "MANIFEST.json").read_text())["figures"]) == NAMES
    again = _without_pytest_pyvista(pytester, "--tcbviz-mpl")
    assert again.ret == 0, again.stdout.str()
    ignored = _without_pytest_pyvista(pytester, "--tcbviz-mpl", "--ignore_image_cache", "-k", "sphere")
    assert ignored.ret == 0 and "figures checked" not in ignored.stdout.str(), ignored.stdout.str()
    moved = _without_pytest_pyvista(pytester, "--tcbviz-mpl", "--image_cache_dir=elsewhere", "-k", "sphere")
    assert moved.ret == 1 and "has no baseline" in moved.stdout.str()
    reset = _without_pytest_pyvista(
        pytester, "--tcbviz-mpl", "--image_cache_dir=elsewhere", "--reset_image_cache"
    )
    assert reset.ret == 0 and (root / "elsewhere" / "data" / "sphere.json").is_file()


def test_a_test_that_asks_for_the_fixture_and_shows_nothing_fails_unless_allowed(pytester):
    pytester.makeini(INI)
    pytester.makepyfile(
        test_idle="def test_idle(verify_image_cache):\n    pass\n\n\n"
        "def test_allowed(verify_image_cache):\n    verify_image_cache.allow_useless_fixture = True\n"
    )
    idle = _without_pytest_pyvista(pytester, "--tcbviz-mpl")
    assert idle.ret == 1, idle.stdout.str()
    idle.stdout.fnmatch_lines(["*test_idle asks for verify_image_cache but showed no plotter*"])
    assert "2 passed, 1 error" in idle.stdout.str()  # test_idle itself passes, its teardown errs
    allowed = _without_pytest_pyvista(pytester, "--tcbviz-mpl", "--allow_useless_fixture")
    assert allowed.ret == 0, allowed.stdout.str()
