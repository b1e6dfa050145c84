"""Shared test helpers: where the repository's files are, baselines with a stack of choice,
Sphinx builds, a quiet local web server, and the explorer's page in headless Chromium.

A test that depends on which software stack rendered the baselines fakes that stack in a
copy of the manifest, instead of depending on what this machine has installed: the copy
records the running stack (so it is "the baselines' own"), with ``overrides`` on top (so
it is another, in exactly the entries named).
"""

from __future__ import annotations

import contextlib
import functools
import http.server
import json
import os
import shutil
import subprocess
import threading
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from tcbviz._stacks import for_kind

ROOT = Path(__file__).resolve().parent.parent
FIGURES = ROOT / "figures"
TESTS = ROOT / "tests"


def copy_baselines(target: Path, kinds: tuple[str, ...] = ("2d", "3d"), **overrides: Any) -> Path:
    """Copy the committed baselines to ``target`` with the running stack recorded in the manifest.

    ``overrides`` (e.g. ``matplotlib="3.10.9"``) replace entries of the recorded stack of the
    figures of ``kinds``, faking baselines rendered on another stack.
    """
    if not target.exists():
        shutil.copytree(FIGURES, target)
    restamp(target, kinds, **overrides)
    return target


def restamp(root: Path, kinds: tuple[str, ...] = ("2d", "3d"), **overrides: Any) -> None:
    """Record the running stack (with ``overrides`` for ``kinds``) for every figure under ``root``."""
    manifest = json.loads((root / "MANIFEST.json").read_text())
    for entry in manifest["figures"].values():
        entry["stack"] = for_kind(entry["kind"])
        if entry["kind"] in kinds:
            entry["stack"].update(overrides)
    (root / "MANIFEST.json").write_text(json.dumps(manifest, indent=1) + "\n")


def copy_figures(target: Path) -> Path:
    """A plain copy of the committed baselines (manifest as committed) at ``target``."""
    shutil.copytree(FIGURES, target)
    return target


# ---- pytest -m figures in a subprocess ---------------------------------------------------


class FigureRun:
    """A pytester project whose ``pytest -m figures`` checks the repository's figures against a
    copy of its baselines, optionally under a mutation of tcbviz (a name in tests/mutations.py).

    Its conftest installs render_cache.py: every such run of one test run shares the renders
    made under the same mutation, so each figure is drawn once per mutation per test run
    (the ``render_folder`` fixture names the folder).
    """

    def __init__(self, pytester: Any) -> None:
        self.pytester = pytester
        self.path: Path = pytester.path

    def setup(self, baselines: str = "figures", mutation: str | None = None) -> Path:
        """Baselines at ``baselines`` (stamped with the running stack), the checks, the ini."""
        root = self.path / baselines
        if not root.exists():
            copy_baselines(root)  # the baselines' own stack is the running one
        self.pytester.makeini(
            f"[pytest]\ntcbviz_baselines = {baselines}\nmarkers = figures: tcbviz's figure checks\n"
        )
        shutil.copyfile(TESTS / "figures" / "test_figure_regression.py", self.path / "test_figs.py")
        shutil.copyfile(TESTS / "render_cache.py", self.path / "render_cache.py")
        shutil.copyfile(TESTS / "mutations.py", self.path / "mutations.py")
        self.mutate(mutation)
        return root

    def mutate(self, mutation: str | None) -> None:
        """Run the next checks under ``mutation``, or unchanged (None)."""
        from render_cache import conftest

        self.pytester.makeconftest(conftest(mutation))

    def run(self, *args: str, cache: bool = False) -> Any:
        """``pytest -m figures ARGS`` in a subprocess; ``cache=False`` adds ``-p no:cacheprovider``
        (hypothesis's plugin is left out of every such run: see ``PYTEST_ADDOPTS`` in conftest)."""
        options = () if cache else ("-p", "no:cacheprovider")
        return self.pytester.runpytest_subprocess("-m", "figures", *options, *args)


def made_once(pytester: Any, kept: Path, make: Any) -> None:
    """Fill ``pytester.path`` with ``make(pytester)``'s files the first time (then keep a copy
    at ``kept``), with that copy every later time: for modules whose tests all start from
    the same pytest runs of one small project."""
    if kept.is_dir():
        shutil.copytree(kept, pytester.path, dirs_exist_ok=True, symlinks=True)
        return
    make(pytester)
    shutil.copytree(pytester.path, kept, symlinks=True)


# ---- Sphinx -------------------------------------------------------------------------------


def sphinx(
    *args: str, env: dict[str, str] | None = None, cwd: Path | None = None
) -> subprocess.CompletedProcess:
    """``python -m sphinx ARGS`` in a subprocess, output captured.

    ``python -m`` puts the working folder first on sys.path: pass ``cwd`` to keep a
    checkout's tcbviz/ from shadowing the one on PYTHONPATH.
    """
    import warm

    return warm.run("sphinx", *args, env=env, cwd=cwd, text=True)


def build_site(project: Path, pages: dict[str, str], conf: str = "") -> Path:
    """A Sphinx project of ``pages`` with the real extension, built to HTML with -W."""
    project.mkdir(parents=True, exist_ok=True)
    (project / "conf.py").write_text(f'extensions = ["tcbviz.site.sphinxext"]\nproject = "t"\n{conf}')
    for name, content in pages.items():
        (project / name).parent.mkdir(parents=True, exist_ok=True)
        (project / name).write_text(content)
    out = project / "_build"
    done = sphinx("-W", "-q", "-b", "html", str(project), str(out), cwd=project)
    assert done.returncode == 0, done.stderr[-3000:]
    return out


#: Sites already built in this test run, by their pages and configuration (see shared_site).
_SITES: dict[tuple, Path] = {}
#: The page most site tests open: one explorer, alone.
EXPLORER_PAGE = {"index.rst": "Explore\n=======\n\n.. tcbviz-explorer::\n"}


def shared_site(tmp_path_factory: Any, pages: dict[str, str], conf: str = "") -> Path:
    """:func:`build_site`, built once per test run (per worker under xdist) for each set of
    ``pages`` and ``conf``: the test modules that open the same page read one build. Nothing
    writes into a built site; a module that writes beside it (screenshots) uses names of its
    own."""
    key = (tuple(sorted(pages.items())), conf)
    if key not in _SITES:
        _SITES[key] = build_site(tmp_path_factory.mktemp("site"), pages, conf)
    return _SITES[key]


# ---- a local web server ----------------------------------------------------------------------


class QuietHandler(http.server.SimpleHTTPRequestHandler):
    """Serves a folder without logging every request."""

    def log_message(self, format: str, *args: Any) -> None:
        pass


@contextlib.contextmanager
def serve(folder: Path) -> Iterator[str]:
    """Serve ``folder`` on a free local port; yields the base URL."""
    handler = functools.partial(QuietHandler, directory=str(folder))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}"
    finally:
        server.shutdown()
        server.server_close()


def unimportable(package: str) -> str:
    """The source of a plugin that, loaded first (``-p gone``), makes ``package`` unimportable
    for the rest of the run, as if it were not installed: a finder ahead of every other,
    pytest's own too."""
    return (
        "import sys\n\n\nclass Gone:\n    def find_spec(self, name, path=None, target=None):\n"
        f"        if name.partition('.')[0] == {package!r}:\n"
        "            raise ModuleNotFoundError(name)\n\n\nsys.meta_path.insert(0, Gone())\n"
    )


def run_pytest(pytester: Any, *args: str, **env: str) -> Any:
    """A pytester run in a subprocess (without the cache plugin), with ``env`` set for it alone."""
    import pytest

    with pytest.MonkeyPatch.context() as patch:
        for key, value in env.items():
            patch.setenv(key, value)
        return pytester.runpytest_subprocess("-p", "no:cacheprovider", *args)


# ---- figures drawn by a new interpreter (conftest.py's fresh_renders) -----------------------

#: What a new interpreter renders for the fresh-process tests, given ``k`` and names: every
#: other figure of the registry from the k-th on, checked against ``figures/`` (a line
#: ``FAILED [names]``), then a SHA-256 of each named figure in every format and of its
#: text-free layer (a line ``name format digest`` each).
FRESH_RENDER = """
import hashlib, sys
from tcbviz.figures import REGISTRY, render
from tcbviz.regression._compare import check_figure
share = list(REGISTRY.items())[int(sys.argv[1])::2]
print("FAILED", [n for n, s in share if not check_figure("figures", render(s, graphics=False)).passed])
for name in sys.argv[2:]:
    r = render(REGISTRY[name], ("png", "svg", "pdf"))
    for fmt, blob in sorted(r.files.items()):
        print(name, fmt, hashlib.sha256(blob).hexdigest())
    print(name, "graphics", hashlib.sha256(r.graphics).hexdigest())
"""
#: A figure of each family the hashes cover: a 2-D curve, a 2-D comparison and a 3-D sweep.
FRESH_NAMES = ("note-4-tension", "nonuniform-rules", "sweep-bias")


# ---- the explorer in headless Chromium -----------------------------------------------------

#: The note's six keys (Geometric Tools' unit test), the explorer's default curve.
NOTE_KEYS = [[14, 256], [14, 86], [142, 86], [142, 256], [270, 256], [270, 86]]


class _Lease:
    """A pooled page's context, lent to one test: ``close()`` hands the page back.

    Anything else asked of the context (a CDP session, a permission) may change what the next
    test would meet, so the page is then closed for good instead of handed back.
    """

    def __init__(self, key: tuple, context: Any, page: Any, listeners: list) -> None:
        self._key, self._context, self._page, self._listeners = key, context, page, listeners
        self._kept = True

    def __getattr__(self, name: str) -> Any:
        self._kept = False
        return getattr(self._context, name)

    def close(self) -> None:
        for event, listener in self._listeners:
            self._page.remove_listener(event, listener)
        if self._kept and not self._page.is_closed() and self._key not in _POOL:
            for key in ("Shift", "Control", "Alt", "Meta"):
                self._page.keyboard.up(key)
            self._page.mouse.up()
            self._page.goto("about:blank")
            _POOL[self._key] = (self._context, self._page)
        else:
            self._context.close()


#: One idle page per browser and set of context options: a new context and page cost Chromium
#: about 0.7 s more than navigating a page it already has (a new renderer process).
_POOL: dict[tuple, tuple[Any, Any]] = {}


def open_page(browser: Any, url: str, wait: bool = True, clock: bool = False, init: str = "", **context: Any):
    """A page at ``url`` in a fresh context, or in a pooled one (``about:blank`` between tests,
    no listener, cookie-free ``file:`` and local pages); returns ``(context, page, problems)``,
    where ``problems`` collects console errors, failed loads, page errors and any request that
    leaves the site (the explorer must need no network). ``clock`` and ``init`` change a page
    for good, so they always get a page of their own."""
    context["viewport"] = context.get("viewport", {"width": 1280, "height": 1000})
    key = (id(browser), repr(sorted(context.items())))
    pooled = not clock and not init and key in _POOL
    if pooled:
        ctx, page = _POOL.pop(key)
    else:
        ctx = browser.new_context(**context)
        page = ctx.new_page()
    if clock:  # Playwright's clock: performance.now and requestAnimationFrame, from t = 0
        page.clock.install(time=0)
    if init:
        page.add_init_script(init)
    problems: list[str] = []
    origin = url.split("/")[0] + "//" + url.split("/")[2] if url.startswith("http") else "file:"
    listeners = [
        (
            "console",
            lambda m: (
                problems.append(m.text)
                if m.type == "error" and "Failed to load resource" not in m.text
                else None
            ),
        ),
        # a failed load is reported by URL (the browser's own favicon.ico probe excepted)
        (
            "response",
            lambda r: (
                problems.append(f"{r.status} {r.url}")
                if r.status >= 400 and not r.url.endswith("/favicon.ico")
                else None
            ),
        ),
        ("pageerror", lambda e: problems.append(str(e))),
        (
            "request",
            lambda r: problems.append(r.url) if not r.url.startswith(("file:", "data:", origin)) else None,
        ),
    ]
    for event, listener in listeners:
        page.on(event, listener)
    page.goto(url)  # returns after the load event, so after the explorers' boot (DOMContentLoaded)
    booted = "window.tcbviz && window.tcbviz.explorer && window.tcbviz.explorer.instances.length > 0"
    # one evaluate (4 ms) where a wait_for_function costs 50-90 ms: Playwright first injects its
    # script into the new document; a page whose explorer boots later still gets the wait
    if wait and not page.evaluate(booted):
        page.wait_for_function(booted)
    if clock:  # from here on, time moves only by page.clock.run_for
        page.clock.pause_at(60_000)
        return ctx, page, problems
    return _Lease(key, ctx, page, listeners), page, problems


def spline_of(state: dict) -> Any:
    """The curve a page state describes, built by Python (:class:`tcbviz.TCBSpline`)."""
    from tcbviz import TCBSpline

    ends = state["ends"]
    return TCBSpline(
        state["points"],
        state["times"] if ends != "closed" or len(state["times"]) > len(state["points"]) else None,
        tension=state["tension"],
        continuity=state["continuity"],
        bias=state["bias"],
        rule=state["rule"],
        ends=tuple(ends) if isinstance(ends, list) else ends,
        match_speed=state["matchSpeed"],
    )


def page_state(page: Any) -> dict:
    """The first explorer's state, as its data-state attribute shows it."""
    return json.loads(page.get_attribute(".tcbviz-explorer", "data-state"))


def key_file(page: Any) -> dict:
    """The key file the explorer offers for ``tcbviz plot``."""
    return json.loads(page.input_value("textarea[aria-label='key file for tcbviz plot']"))


def screen_of(page: Any, point: list[float]) -> list[float]:
    """Where a data point of the canvas is on the screen (CSS px)."""
    return page.evaluate(
        """(p) => { const svg = document.querySelector('.tx-canvas > g'); const m = svg.getScreenCTM();
                  return [m.a * p[0] + m.c * p[1] + m.e, m.b * p[0] + m.d * p[1] + m.f]; }""",
        point,
    )


# ---- the real readers the tests run ----------------------------------------------------------

#: Under this variable (CI sets it) a test whose real reader is missing fails instead of skipping.
REQUIRE_READERS = bool(os.environ.get("TCBVIZ_REQUIRE_READERS"))
TEST_SETUP = "bash .ci/setup --tests"


def require(present: bool, what: str) -> None:
    """Skip the calling test when its real reader ``what`` is missing, saying which command
    installs it; with ``TCBVIZ_REQUIRE_READERS`` set (as CI does, right after installing
    every reader), fail instead: a skip there would hide a broken set-up."""
    import pytest

    if present:
        return
    message = f"{what} is missing; {TEST_SETUP} installs it"
    if REQUIRE_READERS:
        pytest.fail(f"{message} (TCBVIZ_REQUIRE_READERS is set, so a missing reader fails)")
    pytest.skip(message)
