"""What a project moving its figure tests to tcbviz needs (pytester, a small outside project):
default names that cannot collide, stale baselines found and pruned, and a switch that turns
comparison off for a run.

Oracles: pytest's outcomes, the files and manifest entries the engine leaves, and pytest's
own node ids (a default name is the node id made a file name).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from helpers import made_once, run_pytest

from tcbviz.regression._plugin import default_name

FIGURE = """
import pytest
from matplotlib.figure import Figure


def drawn(k=1.0):
    fig = Figure(figsize=(2, 1.5), dpi=50)
    ax = fig.add_axes((0.2, 0.2, 0.7, 0.7))
    ax.plot([0, 1, 2], [0, k, 0])
    return fig
"""

TWO_MODULES = {
    "test_alpha": FIGURE + "\n\n@pytest.mark.tcbviz_figure\ndef test_pdf():\n    return drawn(1)\n",
    "test_beta": FIGURE + "\n\n@pytest.mark.tcbviz_figure\ndef test_pdf():\n    return drawn(2)\n",
}


def _run(pytester, *args):
    return run_pytest(pytester, *args)


def _manifest(pytester) -> dict:
    return json.loads((pytester.path / "figures" / "MANIFEST.json").read_text())["figures"]


@pytest.mark.parametrize(
    ("nodeid", "name"),
    [
        ("test_plots.py::test_damped", "test_plots.test_damped"),
        ("tests/unit/test_plots.py::TestA::test_damped", "tests.unit.test_plots.TestA.test_damped"),
        ("test_plots.py::test_p[a/b c]", "test_plots.test_p-a_b_c"),
        ("test_plots.py::test_p[é-1.5]", "test_plots.test_p-_-1.5"),
        ("_private.py::test_x", "private.test_x"),
    ],
)
def test_a_default_name_is_the_node_id_made_a_file_name(nodeid, name):
    """Hand-derived: folders and parts joined by '.', a parameter set after '-', others '_'."""
    assert default_name(nodeid) == name


def test_a_default_name_too_long_for_a_file_keeps_its_start_and_a_hash():
    long = "test_plots.py::test_p[" + "x" * 400 + "]"
    name = default_name(long)
    assert len(name) == 200 and name.startswith("test_plots.test_p-xxx")
    assert name != default_name(long.replace("]", "y]"))  # the hash tells them apart


def test_two_modules_with_one_test_name_get_two_baselines(pytester):
    """Was: two test_pdf in two modules shared one baseline, and nothing warned."""
    pytester.makepyfile(**TWO_MODULES)
    accepted = _run(pytester, "--tcbviz-accept")
    accepted.assert_outcomes(passed=2)
    assert set(_manifest(pytester)) == {"test_alpha.test_pdf", "test_beta.test_pdf"}
    _run(pytester).assert_outcomes(passed=2)


def test_parametrised_ids_with_slashes_and_spaces_make_valid_names(pytester):
    pytester.makepyfile(
        test_ids=FIGURE
        + "\n\n@pytest.mark.tcbviz_figure\n"
        + '@pytest.mark.parametrize("k", [1, 2], ids=["up/down", "two words"])\n'
        "def test_shape(k):\n    return drawn(k)\n"
    )
    _run(pytester, "--tcbviz-accept").assert_outcomes(passed=2)
    assert set(_manifest(pytester)) == {"test_ids.test_shape-up_down", "test_ids.test_shape-two_words"}


def test_one_name_from_two_tests_is_an_error_naming_both(pytester):
    """Two ids that clean to one name ('a/b' and 'a_b'): the second test fails and names the first."""
    pytester.makepyfile(
        test_clash=FIGURE
        + '\n\n@pytest.mark.tcbviz_figure\n@pytest.mark.parametrize("k", [1, 2], ids=["a/b", "a_b"])\n'
        "def test_shape(k):\n    return drawn(k)\n"
    )
    result = _run(pytester, "--tcbviz-accept")
    result.assert_outcomes(passed=1, failed=1)
    result.stdout.fnmatch_lines(
        [
            "*figure 'test_clash.test_shape-a_b' is checked by two tests, test_clash.py::test_shape?a/b? and "
            "test_clash.py::test_shape?a_b?*"
        ]
    )


@pytest.fixture(scope="module")
def renamed(tmp_path_factory):
    """Where the project of :func:`_renamed` is kept once made: every test starts from a copy."""
    return tmp_path_factory.mktemp("renamed") / "project"


def _renamed(pytester, kept: Path):
    """Accept two figures, then rename one test: its old baseline is stale. The two runs are
    made by the module's first test; the others copy the files they left (``kept``)."""

    def make(pytester):
        pytester.makepyfile(**TWO_MODULES)
        _run(pytester, "--tcbviz-accept").assert_outcomes(passed=2)
        pytester.makepyfile(test_beta=TWO_MODULES["test_beta"].replace("def test_pdf", "def test_svg"))
        _run(pytester, "--tcbviz-accept").assert_outcomes(passed=2)

    made_once(pytester, kept, make)
    figures = pytester.path / "figures"
    assert {"test_beta.test_pdf", "test_beta.test_svg"} <= set(_manifest(pytester))
    return figures


def test_a_full_run_lists_stale_baselines_with_the_command_that_removes_them(pytester, renamed):
    _renamed(pytester, renamed)
    result = _run(pytester)
    result.assert_outcomes(passed=2)
    result.stdout.fnmatch_lines(
        [
            "*stale baselines (no test checked them in this full run): test_beta.test_pdf; "
            "remove them with: *-m pytest --tcbviz-prune*"
        ]
    )
    narrowed = _run(pytester, "-k", "alpha")  # a partial run: nothing can be called stale
    narrowed.assert_outcomes(passed=1)
    assert "stale baselines" not in narrowed.stdout.str()
    named = _run(pytester, "test_alpha.py")
    assert "stale baselines" not in named.stdout.str()


def test_prune_removes_stale_baselines_after_a_full_green_run_only(pytester, renamed):
    figures = _renamed(pytester, renamed)
    refused = _run(pytester, "--tcbviz-prune", "-k", "alpha")
    refused.stdout.fnmatch_lines(["*--tcbviz-prune removed nothing: 1 test(s) were deselected*"])
    workers = _run(pytester, "--tcbviz-prune", "-k", "alpha", "-n", "2")  # deselected on the workers
    workers.stdout.fnmatch_lines(["*--tcbviz-prune removed nothing: the run was narrowed (-k)*"])
    assert (figures / "test_beta.test_pdf.png").exists()
    pytester.makepyfile(test_gamma="def test_broken():\n    assert False\n")
    red = _run(pytester, "--tcbviz-prune")
    red.stdout.fnmatch_lines(["*--tcbviz-prune removed nothing: 1 test report(s) failed and 0 skipped*"])
    assert (figures / "test_beta.test_pdf.png").exists()
    (pytester.path / "test_gamma.py").unlink()
    pruned = _run(pytester, "--tcbviz-prune")
    pruned.assert_outcomes(passed=2)
    pruned.stdout.fnmatch_lines(["*removed (--tcbviz-prune): 1 stale baseline(s): test_beta.test_pdf*"])
    assert "test_beta.test_pdf" not in _manifest(pytester)
    for path in ("test_beta.test_pdf.png", "graphics/test_beta.test_pdf.png", "data/test_beta.test_pdf.json"):
        assert not (figures / path).exists(), path
    assert (figures / "test_beta.test_svg.png").exists()  # the others stay
    again = _run(pytester)
    again.assert_outcomes(passed=2)
    assert "stale baselines" not in again.stdout.str() and "without a figure" not in again.stdout.str()


def test_comparison_can_be_turned_off_for_a_run(pytester):
    """pytest-mpl's default without --mpl: the tests run and draw, nothing is compared (no
    baseline exists here, so a comparison would fail)."""
    pytester.makepyfile(**TWO_MODULES)
    off = _run(pytester, "--tcbviz-no-compare")
    off.assert_outcomes(passed=2)
    off.stdout.fnmatch_lines(["*2 figures drawn and not compared (--tcbviz-no-compare)*"])
    assert not (pytester.path / "figures").exists()
    pytester.makeini("[pytest]\ntcbviz_compare = false\n")
    _run(pytester).assert_outcomes(passed=2)
    pytester.makeini("[pytest]\n")
    _run(pytester).assert_outcomes(failed=2)  # on again: no baselines
    usage = _run(pytester, "--tcbviz-no-compare", "--tcbviz-prune")
    usage.stderr.fnmatch_lines(["*--tcbviz-prune needs the figures compared: drop --tcbviz-no-compare*"])


# ---- hash-only baselines -------------------------------------------------------------------------

COLOURED = """
import os

import pytest
from matplotlib.figure import Figure


@pytest.mark.tcbviz_figure(name="wave")
def test_wave():
    fig = Figure(figsize=(2, 1.5), dpi=50)
    ax = fig.add_axes((0.2, 0.2, 0.7, 0.7))
    peak, colour = float(os.environ.get("PEAK", "1")), os.environ.get("COLOUR", "C0")
    line = ax.plot([0, 1, 2], [0, peak, 0], color=colour)
    line[0].set_antialiased(os.environ.get("SMOOTH", "1") == "1")  # pixels only: not a number drawn
    return fig
"""


def _env_run(pytester, *args, **env):
    return run_pytest(pytester, *args, **env)


def test_hash_only_baselines_keep_no_png_and_still_catch_every_change(pytester):
    """A project that keeps no PNG in git: the manifest holds each image's SHA-256, the data
    layer stays numbers. Oracle: the files left, and pytest's outcomes on real changes."""
    pytester.makepyfile(test_wave=COLOURED)
    _run(pytester, "--tcbviz-accept", "--tcbviz-hash-only").assert_outcomes(passed=1)
    figures = pytester.path / "figures"
    assert sorted(p.relative_to(figures).as_posix() for p in figures.rglob("*") if p.is_file()) == [
        "MANIFEST.json",
        "data/wave.json",
    ]
    entry = _manifest(pytester)["wave"]
    assert entry["hash_only"] is True and set(entry["sha256"]) == {"png", "graphics", "data"}
    _run(pytester).assert_outcomes(passed=1)
    data = _env_run(pytester, PEAK="1.001")  # a number moved: the data layer
    data.assert_outcomes(failed=1)
    data.stdout.fnmatch_lines(["*data: * values differ*"])
    colour = _env_run(pytester, COLOUR="C3")  # a colour is data too
    colour.assert_outcomes(failed=1)
    colour.stdout.fnmatch_lines(["*data: * values differ*color*"])
    assert (pytester.path / ".tcbviz-results" / "wave" / "result.png").exists()  # this run's image


def test_hash_only_accept_turns_png_baselines_into_hashes(pytester):
    pytester.makepyfile(test_wave=COLOURED)
    _run(pytester, "--tcbviz-accept").assert_outcomes(passed=1)
    figures = pytester.path / "figures"
    assert (figures / "wave.png").exists() and (figures / "graphics" / "wave.png").exists()
    converted = _run(pytester, "--tcbviz-accept", "--tcbviz-hash-only")
    converted.assert_outcomes(passed=1)
    converted.stdout.fnmatch_lines(["*approved (--tcbviz-accept): 1 figure written: wave*"])
    assert not (figures / "wave.png").exists() and not (figures / "graphics" / "wave.png").exists()
    assert _manifest(pytester)["wave"]["hash_only"] is True
    pytester.makeini("[pytest]\ntcbviz_hash_only = true\n")
    again = _run(pytester, "--tcbviz-accept")  # already hashes: nothing to write
    again.assert_outcomes(passed=1)
    assert "approved" not in again.stdout.str()


def test_on_another_stack_a_hash_only_image_is_drift_and_the_data_still_guards(pytester):
    """No pixels kept, so another matplotlib's bytes cannot be measured: a change of pixels
    alone (antialiasing off) is reported there, not failed; what the figure draws (a colour,
    a value) is data and still fails. On the baselines' own stack the pixel change fails."""
    from helpers import restamp

    pytester.makepyfile(test_wave=COLOURED)
    _run(pytester, "--tcbviz-accept", "--tcbviz-hash-only").assert_outcomes(passed=1)
    pixels = _env_run(pytester, SMOOTH="0")
    pixels.assert_outcomes(failed=1)
    pixels.stdout.fnmatch_lines(["*SHA-256 differs from the baseline's, on the baselines' own stack*"])
    restamp(pytester.path / "figures", ("2d",), matplotlib="3.9.4")
    drifted = _env_run(pytester, SMOOTH="0")
    drifted.assert_outcomes(passed=1)
    drifted.stdout.fnmatch_lines(["*drift*SHA-256 differs*reported, not failed: the stack differs*"])
    _env_run(pytester, COLOUR="C3").assert_outcomes(failed=1)
    _env_run(pytester, PEAK="1.001").assert_outcomes(failed=1)


# ---- hostile places: prune and hash-only meet a FIFO, a device, a folder or a link ------------


def _hostile(path, kind, secret):
    import os
    import stat

    if kind == "device":
        path.unlink(missing_ok=True)
        try:
            os.mknod(path, stat.S_IFCHR | 0o600, os.makedev(1, 3))  # /dev/null's numbers
        except PermissionError:  # a device node takes root (CI runs as root)
            pytest.skip("making a device node needs root")
        return
    from test_hostile_store import _plant

    _plant(path, kind, secret)


@pytest.mark.parametrize("kind", ["fifo", "device", "folder", "symlink"])
@pytest.mark.parametrize(
    "layer", ["test_beta.test_pdf.png", "graphics/test_beta.test_pdf.png", "data/test_beta.test_pdf.json"]
)
def test_prune_leaves_what_is_not_a_file_where_a_stale_baseline_was(pytester, renamed, tmp_path, kind, layer):
    """End to end through pytest: nothing hangs on a FIFO or a device, no link is followed
    out of the folder, and what is not a regular file stays as it is."""
    figures = _renamed(pytester, renamed)
    secret = tmp_path / "secret.txt"
    secret.write_text("outside the folder")
    place = figures / layer
    _hostile(place, kind, secret)
    pruned = _run(pytester, "--tcbviz-prune")
    pruned.assert_outcomes(passed=2)
    assert "test_beta.test_pdf" not in _manifest(pytester)
    assert place.exists() or place.is_symlink()  # left, not opened, not removed
    assert secret.read_text() == "outside the folder"


@pytest.mark.parametrize("kind", ["fifo", "folder", "symlink"])
def test_hash_only_refuses_to_remove_what_is_not_a_png_it_wrote(pytester, tmp_path, kind):
    pytester.makepyfile(test_wave=COLOURED)
    _run(pytester, "--tcbviz-accept").assert_outcomes(passed=1)
    secret = tmp_path / "secret.png"
    secret.write_bytes(b"outside the folder")
    place = pytester.path / "figures" / "wave.png"
    _hostile(place, kind, secret)
    refused = _run(pytester, "--tcbviz-accept", "--tcbviz-hash-only")
    refused.assert_outcomes(failed=1)
    refused.stdout.fnmatch_lines(["*figure 'wave': cannot write its baselines under*"])
    assert place.exists() or place.is_symlink()
    assert secret.read_bytes() == b"outside the folder"
