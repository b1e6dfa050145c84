"""``pytest --tcbviz-mpl``: a pytest-mpl suite, its test files unchanged, run through tcbviz's
three layers (pytester; pytest-mpl 0.19 installed beside tcbviz, as in a project moving).

The suite is written as pytest-mpl's documentation writes one: pyplot figures returned from
tests, ``baseline_dir``, ``filename``, ``style``, ``remove_text``, ``savefig_kwargs`` and a
parametrised test; its PNG baselines are made by pytest-mpl itself (``--mpl-generate-path``).
Oracles: pytest's outcomes, the files in the baseline folders, pyplot's open figures, and the
rcParams a test sees while it draws.
"""

from __future__ import annotations

import importlib.util
import json

import pytest
from helpers import run_pytest, unimportable


@pytest.fixture(autouse=True)
def _pytest_mpl():
    """pytest-mpl is this module's oracle (a skip locally, a failure in CI when it is missing)."""
    from helpers import require

    require(importlib.util.find_spec("pytest_mpl") is not None, "pytest-mpl (pip install pytest-mpl)")


SUITE = """
import os

import matplotlib.pyplot as plt
import numpy as np
import pytest

PEAK = float(os.environ.get("PEAK", "1"))


@pytest.mark.mpl_image_compare
def test_line():
    fig, ax = plt.subplots(figsize=(3, 2))
    ax.plot([0, 1, 2], [0, PEAK, 0])
    ax.set_title("a line")
    return fig


@pytest.mark.mpl_image_compare(baseline_dir="other", filename="scatter_plot.png", remove_text=True)
def test_scatter():
    fig, ax = plt.subplots(figsize=(3, 2))
    ax.scatter(np.arange(5), np.arange(5) ** 2 * PEAK)
    ax.set_title("hidden by remove_text")
    return fig


@pytest.mark.mpl_image_compare(style="default", savefig_kwargs={"dpi": 40})
def test_styled():
    import matplotlib

    # drawn inside the style: pytest-mpl's 'default' is not the 'classic' it uses otherwise
    first = matplotlib.rcParams["axes.prop_cycle"].by_key()["color"][0]
    if os.environ.get("COMPARING"):
        assert matplotlib.colors.to_hex(first) == "#1f77b4"
    fig, ax = plt.subplots(figsize=(3, 2))
    ax.bar([1, 2, 3], [3 * PEAK, 1, 2])
    return fig


@pytest.mark.mpl_image_compare
def test_classic_by_default():
    import matplotlib

    first = matplotlib.rcParams["axes.prop_cycle"].by_key()["color"][0]
    if os.environ.get("COMPARING"):  # pytest-mpl applies no style when it does not compare
        assert matplotlib.colors.to_hex(first) == "#0000ff"  # 'classic'
    fig, ax = plt.subplots(figsize=(3, 2))
    ax.plot([0, 1], [1, PEAK])
    return fig


@pytest.mark.mpl_image_compare
@pytest.mark.parametrize("k", [1, 2], ids=["one", "two"])  # pytest-mpl 0.19 fails on a '/' in an id
def test_param(k):
    fig, ax = plt.subplots(figsize=(3, 2))
    ax.plot([0, 1], [0, k * PEAK])
    return fig


def test_open_figures():
    assert plt.get_fignums() == [], plt.get_fignums()  # every returned figure was closed
"""

NAMES = {
    "baseline": {
        "test_line",
        "test_styled",
        "test_classic_by_default",
        "test_param_one",
        "test_param_two",
    },
    "other": {"scatter_plot"},
}


def _run(pytester, *args, **env):
    if "--tcbviz-mpl" in args or any(a.startswith("--mpl") for a in args):
        env = {**env, "COMPARING": "1"}  # the suite checks the style it draws in
    return run_pytest(pytester, *args, **env)


def _suite(pytester):
    pytester.makepyfile(test_plots=SUITE)
    # the baselines as the project has them: made by pytest-mpl, where pytest-mpl puts them
    made = _run(pytester, "--mpl-generate-path=baseline", "-k", "not scatter")
    made.assert_outcomes(skipped=5, passed=1)
    other = _run(pytester, "--mpl-generate-path=other", "-k", "scatter")
    other.assert_outcomes(skipped=1)
    return pytester.path


def test_a_pytest_mpl_suite_runs_unchanged_approves_once_and_reruns_clean(pytester):
    root = _suite(pytester)
    before = {p.name for p in (root / "baseline").iterdir()}
    assert before == {f"{n}.png" for n in NAMES["baseline"]}
    first = _run(pytester, "--tcbviz-mpl")
    first.assert_outcomes(failed=6, passed=1)  # no data or text-free layer yet
    first.stdout.fnmatch_lines(
        ["*has no baseline*an image baseline is there*-m pytest --tcbviz-accept --tcbviz-mpl*"]
    )
    accepted = _run(pytester, "--tcbviz-mpl", "--tcbviz-accept")
    accepted.assert_outcomes(passed=7)
    # pytest-mpl's own PNGs are the oracle of the drawing: tcbviz draws each in its style,
    # backend, remove_text and savefig_kwargs, and renders the very same pixels, so every one
    # is adopted as the image layer (a PNG that differed would be re-recorded, and said so)
    notes = [
        line for line in accepted.stdout.lines if "adopted as the image" in line or "re-recorded" in line
    ]
    assert len(notes) == 6 and all("adopted" in line for line in notes), accepted.stdout.str()
    for folder, names in NAMES.items():
        manifest = json.loads((root / folder / "MANIFEST.json").read_text())["figures"]
        assert set(manifest) == names
        for name in names:
            assert (root / folder / "graphics" / f"{name}.png").exists()
            assert (root / folder / "data" / f"{name}.json").exists()
    clean = _run(pytester, "--tcbviz-mpl")
    clean.assert_outcomes(passed=7)
    clean.stdout.fnmatch_lines(["*6 figures checked against*, 0 failed*"])


def test_a_real_change_fails_every_figure_it_touches(pytester):
    _suite(pytester)
    _run(pytester, "--tcbviz-mpl", "--tcbviz-accept").assert_outcomes(passed=7)
    changed = _run(pytester, "--tcbviz-mpl", PEAK="1.001")  # a 0.1 % data change
    changed.assert_outcomes(failed=6, passed=1)
    changed.stdout.fnmatch_lines(["*data: * values differ*"])


def test_without_the_flag_pytest_mpl_and_tcbviz_leave_each_other_alone(pytester):
    _suite(pytester)
    _run(pytester, "--tcbviz-mpl", "--tcbviz-accept").assert_outcomes(passed=7)
    plain = _run(pytester)  # neither compares: pytest-mpl's default without --mpl
    plain.assert_outcomes(passed=7)
    assert "tcbviz figure regression" not in plain.stdout.str()
    both = _run(pytester, "--tcbviz-mpl", "--mpl")
    both.stderr.fnmatch_lines(["*--tcbviz-mpl and pytest-mpl's --mpl both compare the figures: choose one*"])


def test_one_name_in_two_folders_is_two_baselines_and_in_one_folder_an_error(pytester):
    """pytest-mpl names a PNG by the test's name: two test_pdf in two modules are two
    baselines when each module has its own folder (as windrose's suite has), and an error
    naming both tests when they share one."""
    body = "import pytest\nimport matplotlib.pyplot as plt\n\n\n"
    body += "@pytest.mark.mpl_image_compare(baseline_dir={!r})\n"
    body += "def test_pdf():\n    fig, ax = plt.subplots()\n    ax.plot([0, {}])\n    return fig\n"
    pytester.makepyfile(test_one=body.format("out/one", 1), test_two=body.format("out/two", 2))
    _run(pytester, "--tcbviz-mpl", "--tcbviz-accept").assert_outcomes(passed=2)
    _run(pytester, "--tcbviz-mpl").assert_outcomes(passed=2)
    pytester.makepyfile(test_two=body.format("out/one", 2))
    shared = _run(pytester, "--tcbviz-mpl", "--tcbviz-accept")
    shared.assert_outcomes(passed=1, failed=1)
    shared.stdout.fnmatch_lines(
        ["*figure 'test_pdf' is checked by two tests, test_one.py::test_pdf and test_two.py::test_pdf*"]
    )


def test_a_filename_that_several_tests_give_is_one_baseline_they_all_match(pytester):
    """As mpl-scatter-density's suite has it: two parametrised tests that must draw one
    picture name one PNG with filename=; the second compares with what the first wrote."""
    body = "import pytest\nimport matplotlib.pyplot as plt\n\n\n"
    body += '@pytest.mark.parametrize("k", [1, {}])\n@pytest.mark.mpl_image_compare(filename="same.png")\n'
    body += "def test_same(k):\n    fig, ax = plt.subplots()\n    ax.plot([0, k])\n    return fig\n"
    pytester.makepyfile(test_same=body.format(1))
    _run(pytester, "--tcbviz-mpl", "--tcbviz-accept").assert_outcomes(passed=2)
    _run(pytester, "--tcbviz-mpl").assert_outcomes(passed=2)
    _run(pytester, "--tcbviz-mpl", "-n", "2").assert_outcomes(passed=2)
    pytester.makepyfile(test_same=body.format(2))  # the second now draws another picture
    _run(pytester, "--tcbviz-mpl").assert_outcomes(passed=1, failed=1)


def test_an_unknown_keyword_is_named(pytester):
    pytester.makepyfile(
        test_bad="import pytest\nimport matplotlib.pyplot as plt\n\n\n"
        "@pytest.mark.mpl_image_compare(tolerence=3)\ndef test_typo():\n    return plt.figure()\n"
    )
    result = _run(pytester, "--tcbviz-mpl")
    result.assert_outcomes(failed=1)
    result.stdout.fnmatch_lines(
        ["*TypeError: mpl_image_compare takes pytest-mpl's keywords only*got tolerence=*"]
    )


def test_generate_path_accepts_every_figure_into_one_folder(pytester):
    """``--mpl-generate-path=DIR``: as pytest-mpl writes its PNGs, every figure into DIR, here
    with all three layers; the folder then serves as ``--mpl-baseline-path``."""
    pytester.makepyfile(test_plots=SUITE)
    made = _run(pytester, "--tcbviz-mpl", "--mpl-generate-path=generated")
    made.assert_outcomes(passed=7)
    generated = pytester.path / "generated"
    names = NAMES["baseline"] | NAMES["other"]
    assert set(json.loads((generated / "MANIFEST.json").read_text())["figures"]) == names
    assert {p.stem for p in (generated / "data").iterdir()} == names
    assert not (pytester.path / "baseline").exists()
    _run(pytester, "--tcbviz-mpl", "--mpl-baseline-path=generated", "-k", "not scatter").assert_outcomes(
        passed=6
    )


def test_results_path_and_a_json_summary_say_what_failed_and_where(pytester):
    """``--mpl-results-path`` holds the failed figures' results and the review page;
    ``--mpl-generate-summary=json`` adds ``results.json`` with pytest-mpl's keys (oracle:
    the test outcomes, and the files named there exist)."""
    _suite(pytester)
    _run(pytester, "--tcbviz-mpl", "--tcbviz-accept").assert_outcomes(passed=7)
    changed = _run(
        pytester, "--tcbviz-mpl", "--mpl-results-path=res", "--mpl-generate-summary=json,html", PEAK="1.001"
    )
    changed.assert_outcomes(failed=6, passed=1)
    res = pytester.path / "res"
    changed.stdout.fnmatch_lines(
        [f"*review page: {res / 'index.html'}*", f"*JSON report*{res / 'results.json'}*"]
    )
    summary = json.loads((res / "results.json").read_text())
    assert set(summary) == {f"test_plots.py::{n}" for n in ("test_line", "test_scatter", "test_styled",
                            "test_classic_by_default", "test_param[one]", "test_param[two]")}  # fmt: skip
    for entry in summary.values():
        assert entry["status"] == "failed" and "data:" in entry["status_msg"]
        assert (res / entry["result_image"]).is_file() and (res / entry["baseline_image"]).is_file()
    assert (res / "index.html").is_file() and not (pytester.path / ".tcbviz-results").exists()


def test_a_summary_format_pytest_mpl_lacks_is_a_usage_error(pytester):
    pytester.makepyfile(test_plots=SUITE)
    bad = _run(pytester, "--tcbviz-mpl", "--mpl-generate-summary=json,pdf")
    bad.stderr.fnmatch_lines(["*--mpl-generate-summary: 'pdf' is not one of html, json, basic-html*"])


def test_without_pytest_mpl_installed_its_flags_and_ini_names_still_work(pytester):
    """A project that removed pytest-mpl keeps its flags and its ini configuration: tcbviz
    defines them (oracle: pytest accepts them with warnings as errors, and the figures land
    where they say)."""
    pytester.makepyfile(test_plots=SUITE)
    pytester.makeini("[pytest]\nmpl-results-path = from-ini\nmpl-default-tolerance = 5\n")
    # pytest-mpl made unimportable and its plugin not loaded, as if not installed: a plugin
    # loaded first (-p) puts a finder that refuses it ahead of every other, pytest's own too
    pytester.makepyfile(gone=unimportable("pytest_mpl"))
    code = (
        "import sys, pytest; sys.exit(pytest.main(['-p', 'gone', '-p', 'no:pytest_mpl', '-p', "
        "'no:cacheprovider', '-W', 'error', '--tcbviz-mpl', '--mpl-generate-path=generated', "
        "'--mpl-use-full-test-name']))"
    )
    import sys

    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("COMPARING", "1")
        done = pytester.run(sys.executable, "-c", code)
    assert done.ret == 0, done.stdout.str() + done.stderr.str()
    manifest = json.loads((pytester.path / "generated" / "MANIFEST.json").read_text())["figures"]
    assert "test_plots.test_line" in manifest  # --mpl-use-full-test-name was read
    broken = pytester.run(sys.executable, "-c", code.replace("--mpl-generate-path=generated", "--mpl-bogus"))
    assert broken.ret != 0 and "--mpl-bogus" in broken.stderr.str()
