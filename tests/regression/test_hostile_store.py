"""A hostile checkout's baseline folder, end to end: the pytest run and the CLI.

Git stores symbolic links, and a checkout may hold a FIFO, a folder or a link where a
baseline file should be. Each kind of bad file at each place of the store must give a failed
verdict naming the file, in bounded time (no hang, no traceback), read nothing outside the
store, write nothing through a link and replace nothing that is not a regular file.
Oracles: the run's own output and exit code, and the bytes and kinds of the files around.
"""

from __future__ import annotations

import base64
import json
import os
import stat
import subprocess
from pathlib import Path

import pytest
import warm
from helpers import copy_figures, made_once

SECRET = b"hunter2-secret-of-the-runner\n"
PROJECT = """
import numpy as np
import pytest
from matplotlib.figure import Figure

NAMES = {names!r}


def draw(k):
    fig = Figure(figsize=(2, 1.5), dpi=40)
    fig.add_subplot().plot(np.linspace(0, 1, 12) ** (1 + k))
    return fig


@pytest.mark.parametrize("name", NAMES)
def test_figure(figure_regression, name):
    figure_regression.check(draw(NAMES.index(name)), name=name)
"""
LAYERS = {"png": "{}.png", "graphics": "graphics/{}.png", "data": "data/{}.json"}
KINDS = ("fifo", "folder", "symlink")
WORDS = {"fifo": "is a FIFO", "folder": "folder", "symlink": "is a symbolic link"}


def _plant(path: Path, kind: str, secret: Path) -> None:
    """Put a FIFO, a folder or a link to ``secret`` at ``path`` (replacing what was there)."""
    if path.is_dir() and not path.is_symlink():
        path.rmdir()
    else:
        path.unlink(missing_ok=True)
    if kind == "fifo":
        os.mkfifo(path)
    elif kind == "folder":
        path.mkdir()
    else:
        path.symlink_to(secret)


def _kind(path: Path) -> str:
    mode = os.lstat(path).st_mode
    return (
        "symlink"
        if stat.S_ISLNK(mode)
        else "fifo"
        if stat.S_ISFIFO(mode)
        else "folder"
        if stat.S_ISDIR(mode)
        else "file"
    )


def _leaked(folder: Path) -> list[Path]:
    """Files under ``folder`` that hold the secret, as it is or in base64."""
    marks = (SECRET.strip(), base64.b64encode(SECRET)[:20])
    found = []
    for path in folder.rglob("*") if folder.exists() else ():
        if path.is_file() and not path.is_symlink() and any(m in path.read_bytes() for m in marks):
            found.append(path)
    return found


@pytest.fixture(scope="module")
def accepted_project(tmp_path_factory):
    """Where the first :func:`project` keeps its files once accepted, for the others to copy."""
    return tmp_path_factory.mktemp("accepted") / "project"


@pytest.fixture
def project(pytester, tmp_path_factory, accepted_project):
    """A project with one figure per (layer, kind) and a clean one, its baselines accepted
    (by the module's first test; the others copy what that run left), and a secret outside
    it that a link could point at."""
    secret = tmp_path_factory.mktemp("outside") / "secret.env"
    secret.write_bytes(SECRET)

    def make(pytester):
        names = [f"{layer}-{kind}" for layer in LAYERS for kind in KINDS] + ["clean"]
        pytester.makepyfile(test_project=PROJECT.format(names=names))
        pytester.makeini("[pytest]\n")
        accepted = pytester.runpytest_subprocess("-p", "no:cacheprovider", "--tcbviz-accept", timeout=120)
        assert accepted.ret == 0, accepted.stdout.str()

    made_once(pytester, accepted_project, make)
    return pytester, pytester.path / "figures", secret


def test_every_bad_file_at_every_place_is_a_verdict_and_nothing_leaks(project):
    pytester, root, secret = project
    for layer, pattern in LAYERS.items():
        for kind in KINDS:
            _plant(root / pattern.format(f"{layer}-{kind}"), kind, secret)
    run = pytester.runpytest_subprocess("-p", "no:cacheprovider", timeout=120)  # a hang fails here
    out = run.stdout.str()
    run.assert_outcomes(passed=1, failed=9)
    assert "Traceback" not in out and "IsADirectoryError" not in out
    for layer, pattern in LAYERS.items():
        for kind in KINDS:
            path = root / pattern.format(f"{layer}-{kind}")
            assert any(str(path) in line and WORDS[kind] in line for line in out.splitlines()), (layer, kind)
    assert _leaked(pytester.path / ".tcbviz-results") == []  # no copy, no base64 in index.html
    assert (pytester.path / ".tcbviz-results" / "index.html").exists()

    accept = pytester.runpytest_subprocess("-p", "no:cacheprovider", "--tcbviz-accept", timeout=120)
    accept.assert_outcomes(passed=1, failed=9)
    assert "cannot write its baselines" in accept.stdout.str()
    assert secret.read_bytes() == SECRET  # never written through a link
    for layer, pattern in LAYERS.items():
        for kind in KINDS:  # a FIFO is still a FIFO, a folder a folder, a link a link
            assert _kind(root / pattern.format(f"{layer}-{kind}")) == kind


@pytest.mark.parametrize("kind", KINDS)
def test_a_bad_manifest_fails_every_figure_and_is_not_replaced(project, kind):
    pytester, root, secret = project
    _plant(root / "MANIFEST.json", kind, secret)
    run = pytester.runpytest_subprocess("-p", "no:cacheprovider", "-k", "clean or png-fifo", timeout=120)
    run.assert_outcomes(failed=2)
    assert f"baseline {root / 'MANIFEST.json'}" in run.stdout.str()
    accept = pytester.runpytest_subprocess(
        "-p", "no:cacheprovider", "--tcbviz-accept", "-k", "clean", timeout=120
    )
    accept.assert_outcomes(failed=1)
    assert _kind(root / "MANIFEST.json") == kind and secret.read_bytes() == SECRET


@pytest.mark.parametrize("where", ["root", "graphics"])
def test_a_linked_folder_of_the_store_is_refused(project, tmp_path_factory, where):
    """A link in a folder's place (the store itself, or graphics/) would send every read
    and write elsewhere: refused, and the folder it points at is left as it was."""
    pytester, root, _ = project
    elsewhere = tmp_path_factory.mktemp("elsewhere")
    folder = root if where == "root" else root / "graphics"
    os.rename(folder, elsewhere / "moved")
    folder.symlink_to(elsewhere / "moved", target_is_directory=True)
    before = {p: p.read_bytes() for p in (elsewhere / "moved").rglob("*") if p.is_file()}
    for args in ([], ["--tcbviz-accept"]):
        run = pytester.runpytest_subprocess("-p", "no:cacheprovider", "-k", "clean", *args, timeout=120)
        run.assert_outcomes(failed=1)
        assert "is a symbolic link" in run.stdout.str()
    assert {p: p.read_bytes() for p in (elsewhere / "moved").rglob("*") if p.is_file()} == before


def test_a_linked_results_folder_is_not_written_through(project, tmp_path_factory):
    pytester, root, _ = project
    elsewhere = tmp_path_factory.mktemp("published")
    (pytester.path / ".tcbviz-results").symlink_to(elsewhere, target_is_directory=True)
    (root / "clean.png").write_bytes((root / "png-fifo.png").read_bytes())  # a real failure
    run = pytester.runpytest_subprocess("-p", "no:cacheprovider", "-k", "clean", timeout=120)
    run.assert_outcomes(failed=1)
    assert "not written" in run.stdout.str()
    assert list(elsewhere.iterdir()) == []


def test_a_figure_without_a_record_fails_and_accept_records_it(project):
    """Deleting a figure's manifest entry must not turn tamper detection off."""
    pytester, root, _ = project
    manifest = json.loads((root / "MANIFEST.json").read_text())
    del manifest["figures"]["clean"]
    (root / "MANIFEST.json").write_text(json.dumps(manifest))
    from PIL import Image

    with Image.open(root / "clean.png") as image:  # a 5×5 red block, on this same stack
        pixels = image.convert("RGB")
    for x in range(5):
        for y in range(5):
            pixels.putpixel((x, y), (255, 0, 0))
    pixels.save(root / "clean.png")
    run = pytester.runpytest_subprocess("-p", "no:cacheprovider", "-k", "clean", timeout=120)
    run.assert_outcomes(failed=1)
    out = run.stdout.str()
    assert "has no record of it" in out and "--accept re-records it" in out
    assert "baseline without a figure" not in out  # the figure was checked in this run
    accept = pytester.runpytest_subprocess(
        "-p", "no:cacheprovider", "--tcbviz-accept", "-k", "clean", timeout=120
    )
    accept.assert_outcomes(passed=1)
    assert "clean" in json.loads((root / "MANIFEST.json").read_text())["figures"]
    again = pytester.runpytest_subprocess("-p", "no:cacheprovider", "-k", "clean", timeout=120)
    again.assert_outcomes(passed=1)


def test_a_corrupt_manifest_fails_every_figure(project):
    pytester, root, _ = project
    (root / "MANIFEST.json").write_text("{garbage")
    run = pytester.runpytest_subprocess("-p", "no:cacheprovider", "-k", "clean", timeout=120)
    run.assert_outcomes(failed=1)
    assert "is not readable JSON" in run.stdout.str()


# ---- the CLI on the repository's own store ---------------------------------------------------

CLI_FIGURE = "note-3-catmull-rom"
CLI_PLACES = {
    "png": f"{CLI_FIGURE}.png",
    "graphics": f"graphics/{CLI_FIGURE}.png",
    "data": f"data/{CLI_FIGURE}.json",
    "manifest": "MANIFEST.json",
}


def _tcbviz(*args: str) -> subprocess.CompletedProcess[str]:
    return warm.run("tcbviz", *args, timeout=180, text=True)


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize(("place", "accept"), [(p, True) for p in CLI_PLACES] + [("png", False)])
def test_tcbviz_figures_refuses_each_bad_file_in_one_line(tmp_path, place, accept, kind):
    """``tcbviz figures`` (the main job) and ``--accept`` (which reads the store, then writes
    it) with a FIFO, a folder or a link at each place: one line, exit 1, nothing replaced."""
    root = copy_figures(tmp_path / "figures")
    secret = tmp_path / "secret.env"
    secret.write_bytes(SECRET)
    target = root / CLI_PLACES[place]
    _plant(target, kind, secret)
    result = _tcbviz("figures", CLI_FIGURE, "--out", str(root), "-j", "1", *(["--accept"] if accept else []))
    assert result.returncode == 1, result.stdout + result.stderr
    assert "Traceback" not in result.stderr
    errors = [line for line in result.stderr.splitlines() if line.startswith("tcbviz: error:")]
    assert len(errors) == 1 and str(target) in errors[0], result.stderr
    assert _kind(target) == kind and secret.read_bytes() == SECRET
