"""Shared test configuration: hypothesis profiles and one headless Chromium for the whole
run (Debian's, driven by Playwright; no browser download). The strategies for key frames
are ``strategies.py``'s: a module of its own, as ``from conftest import`` would find
whichever ``conftest`` was imported last (``tests/site`` has one too)."""

from __future__ import annotations

import functools
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from _pytest.pytester import Pytester
from hypothesis import HealthCheck, settings

# CI replays a fixed set of examples so that a red run can be reproduced; locally hypothesis
# explores. Both skip the per-example deadline: numpy's first call can be slow.
settings.register_profile(
    "ci",
    derandomize=True,
    deadline=None,
    max_examples=60,
    database=None,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile("dev", deadline=None, max_examples=60)
settings.load_profile("ci" if os.environ.get("CI") else "dev")

pytest_plugins = ["pytester"]

# The pytest runs the suite starts (pytester's subprocesses, the plugin's own runs) hold no
# property test; hypothesis's plugin would cost each of them a second of start-up (measured:
# 1.47 s against 0.47 s for an empty run), and there are about sixty of them. pytester clears
# PYTEST_ADDOPTS for its runs, so it is set again for each test that uses it.
_NO_HYPOTHESIS = "-p no:hypothesispytest"
os.environ["PYTEST_ADDOPTS"] = " ".join(filter(None, [os.environ.get("PYTEST_ADDOPTS", ""), _NO_HYPOTHESIS]))


CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
CHROMIUM_FLAGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]


@pytest.fixture(scope="session")
def fresh_renders() -> list[subprocess.CompletedProcess]:
    """Two new interpreters side by side (the machine has two cores), run once for the tests
    that need one: each checks half the figures against figures/, then hashes
    ``helpers.FRESH_NAMES`` in every format, each having drawn other figures before."""
    from helpers import FRESH_NAMES, FRESH_RENDER, ROOT

    processes = [
        subprocess.Popen(
            [sys.executable, "-c", FRESH_RENDER, share, *FRESH_NAMES],
            cwd=ROOT,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        for share in ("0", "1")
    ]
    outputs = [p.communicate(timeout=300) for p in processes]
    return [subprocess.CompletedProcess(p.args, p.returncode, *out) for p, out in zip(processes, outputs)]


@pytest.fixture(scope="session")
def browser():
    """Headless Chromium, launched once per test run (per worker under xdist)."""
    from helpers import require
    from playwright import sync_api

    require(Path(CHROMIUM).exists(), "Debian's chromium")
    with sync_api.sync_playwright() as pw:
        chromium = pw.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_FLAGS)
        yield chromium
        chromium.close()


@pytest.fixture
def pytester(pytester, monkeypatch):
    """pytester, but keeping the modules a test imports in this process, and its runs
    without hypothesis's plugin (see ``_NO_HYPOTHESIS``).

    pytester restores ``sys.modules`` to its state before the test, which removes every
    module first imported during it: matplotlib, VTK or a tcbviz module imported there for
    the first time is imported again by a later test, as a second copy. Objects of the two
    copies then fail each other's isinstance checks ("Invalid arguments to set_clip_path"),
    half-removed packages fail to import ("partially initialized module 'pyvista'"), and a
    mock.patch lands on a copy nobody calls. Under -n 2 that depends on which worker runs
    which test first. Every run here is a subprocess (runpytest_subprocess), so nothing
    needs the restore; the snapshot is replaced by one that keeps every module.
    """
    from _pytest.pytester import SysModulesSnapshot

    assert hasattr(pytester, "_sys_modules_snapshot"), "pytest changed pytester's internals"
    pytester._sys_modules_snapshot = SysModulesSnapshot(preserve=lambda name: True)
    monkeypatch.setenv("PYTEST_ADDOPTS", _NO_HYPOTHESIS)  # pytester cleared it
    monkeypatch.setattr(pytester, "popen", functools.partial(_warm_popen, pytester.popen))
    return pytester


def _warm_popen(popen, cmdargs, stdout=subprocess.PIPE, stderr=subprocess.PIPE, stdin=None, **kw):
    """pytester's ``popen``, but a ``python -m pytest`` run whose output goes to files is
    forked from the warm helper (warm.py) where that is the same run as a new interpreter."""
    import warm

    stdin = Pytester.CLOSE_STDIN if stdin is None else stdin
    command = [os.fspath(a) for a in cmdargs]
    files = hasattr(stdout, "name") and hasattr(stderr, "name")
    if command[:2] == [sys.executable, "-mpytest"] and stdin is Pytester.CLOSE_STDIN and files and not kw:
        path = os.pathsep.join(filter(None, [os.getcwd(), os.environ.get("PYTHONPATH")]))
        env = {**os.environ, "PYTHONPATH": path}  # as pytester's popen gives it
        streams = {"stdout": Path(stdout.name), "stderr": Path(stderr.name), "stdin": Path(os.devnull)}
        started = warm.start("pytest", command[2:], cwd=Path.cwd(), env=env, **streams)
        if started is not None:
            return started
    return popen(cmdargs, stdout=stdout, stderr=stderr, stdin=stdin, **kw)


@pytest.fixture(scope="session")
def render_folder(tmp_path_factory) -> Path:
    """Where the ``pytest -m figures`` subprocesses of this test run keep their renders
    (render_cache.py); under xdist one folder for all workers."""
    base = tmp_path_factory.getbasetemp()
    if os.environ.get("PYTEST_XDIST_WORKER"):
        base = base.parent  # the run's folder, above the workers' own
    folder = base / "renders"
    folder.mkdir(exist_ok=True)
    return folder


@pytest.fixture
def figure_run(pytester, monkeypatch, render_folder):
    """A :class:`helpers.FigureRun` that shares this test run's renders."""
    from helpers import FigureRun
    from render_cache import FOLDER

    monkeypatch.setenv(FOLDER, str(render_folder))
    return FigureRun(pytester)
