"""The documentation site: a clean build, running examples, a real browser, no stale figures."""

from __future__ import annotations

import os
import re
import shutil
from pathlib import Path

import pytest
from helpers import ROOT, serve, sphinx

from tcbviz.regression._images import compare_images

DOCS = ROOT / "docs"


@pytest.fixture(scope="session")
def site(tmp_path_factory) -> Path:
    """The whole site, built as README says: -W --keep-going, html."""
    out = tmp_path_factory.mktemp("site") / "html"
    done = sphinx("-n", "-W", "--keep-going", "-b", "html", str(DOCS), str(out))  # every reference resolves
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-5000:]
    assert "WARNING" not in done.stderr, done.stderr
    return out


def test_site_has_every_page_and_figure(site):
    pages = {p.relative_to(site).as_posix() for p in site.rglob("*.html")}
    for page in (
        "index.html",
        "theory/nonuniform.html",
        "usage/cli.html",
        "usage/api.html",
        "usage/regression.html",
        "glossary.html",
        "gallery-3d.html",
    ):
        assert page in pages
    from tcbviz.figures import REGISTRY

    html = "".join(p.read_text() for p in site.rglob("*.html"))
    for name in REGISTRY:  # every registry figure appears somewhere in the site
        assert f"figure-{name}" in html, name
    cli = (site / "usage" / "cli.html").read_text()  # generated from the argument parser
    for option in ("--accept", "--jobs", "--format", "--match-speed"):
        assert option in cli, option


def test_code_examples_run(site, tmp_path):
    """Every example in the pages and in the API docstrings runs (Sphinx's doctest builder),
    from the pages the html build read (its doctrees, shared as Sphinx's Makefile shares them)."""
    doctrees = str(site / ".doctrees")
    done = sphinx("-q", "-b", "doctest", "-d", doctrees, str(DOCS), str(tmp_path / "doctest"))
    report = (tmp_path / "doctest" / "output.txt").read_text()
    assert done.returncode == 0, report[-4000:] + done.stderr[-2000:]
    tests = int(re.findall(r"(\d+) tests", report)[-1])  # the last count is the total
    assert tests >= 30
    assert "0 failures in tests" in report


@pytest.fixture
def served(site):
    with serve(site) as base:
        yield base


CHECK_PAGE = """async () => {
  await Promise.all(Array.from(document.images).map(i => i.complete ? 0 :
      new Promise(r => { i.onload = r; i.onerror = r; })));
  const maths = document.querySelectorAll('.math').length;
  if (maths && window.MathJax && MathJax.startup) { await MathJax.startup.promise; }
  const raw = Array.from(document.querySelectorAll('.math'))
      .filter(e => /\\\\\\(|\\\\\\[/.test(e.textContent) && !e.querySelector('mjx-container'));
  return {
    images: Array.from(document.images).map(i => [i.getAttribute('src'), i.naturalWidth]),
    maths: maths,
    typeset: document.querySelectorAll('mjx-container').length,
    raw: raw.map(e => e.textContent.slice(0, 60)),
    errors: document.querySelectorAll('mjx-merror').length,
  };
}"""


def test_every_page_in_a_real_browser(site, served, tmp_path_factory, browser):
    """Headless Chromium opens every page: images load, maths is typeset, no error logged,
    and nothing is fetched from outside this machine. Screenshots go beside the site."""
    shots = site.parent / "screenshots"
    shots.mkdir(exist_ok=True)
    pages = sorted(p.relative_to(site).as_posix() for p in site.rglob("*.html"))
    problems: list[str] = []
    context = browser.new_context(viewport={"width": 1280, "height": 900})

    def only_local(route):
        if route.request.url.startswith(served):
            return route.continue_()
        problems.append(f"external request: {route.request.url}")
        return route.abort()

    context.route("**/*", only_local)
    page = context.new_page()  # one tab for every page: a new tab costs a new renderer process
    showing = [""]
    page.on(
        "console",
        lambda m: problems.append(f"{showing[0]}: console {m.type}: {m.text}") if m.type == "error" else None,
    )
    page.on("pageerror", lambda e: problems.append(f"{showing[0]}: {e}"))
    page.on("requestfailed", lambda r: problems.append(f"{showing[0]}: failed {r.url}"))
    for page_name in pages:
        showing[0] = page_name
        page.goto(f"{served}/{page_name}", wait_until="load")
        state = page.evaluate(CHECK_PAGE)
        for src, width in state["images"]:
            if not width:
                problems.append(f"{page_name}: image {src} did not load")
        if state["maths"] and state["typeset"] < state["maths"]:
            problems.append(f"{page_name}: {state['maths'] - state['typeset']} formulas not typeset")
        problems.extend(f"{page_name}: raw TeX left: {t}" for t in state["raw"])
        if state["errors"]:
            problems.append(f"{page_name}: {state['errors']} MathJax errors")
        page.screenshot(path=str(shots / (page_name.replace("/", "-") + ".png")))  # the first screen
    context.close()
    assert problems == []
    assert len(list(shots.glob("*.png"))) == len(pages)


def _figure_in(page: Path) -> str:
    return re.search(r'src="(_images/note-3-catmull-rom-[0-9a-f]+\.png)"', page.read_text()).group(1)


def test_incremental_build_shows_a_changed_default_never_a_stale_figure(tmp_path):
    """Change the evaluator's tension default in a copy of tcbviz; the next incremental
    build (no -E) must show the new figure. Matplotlib's plot directive and sphinx-gallery
    serve the old one here."""
    package = tmp_path / "pkg"
    shutil.copytree(ROOT / "tcbviz", package / "tcbviz", ignore=shutil.ignore_patterns("__pycache__"))
    project = tmp_path / "docs"
    project.mkdir()
    (project / "conf.py").write_text('extensions = ["tcbviz.site.sphinxext"]\nproject = "t"\n')
    (project / "index.rst").write_text("Figure\n======\n\n.. tcbviz-figure:: note-3-catmull-rom\n")
    env = {**os.environ, "PYTHONPATH": str(package)}
    out = tmp_path / "html"

    def build() -> str:
        done = sphinx("-W", "-b", "html", str(project), str(out), env=env, cwd=tmp_path)
        assert done.returncode == 0, done.stderr[-3000:]
        return done.stdout

    build()
    before = _figure_in(out / "index.html")
    first = (out / before).read_bytes()
    assert "0 changed" in build()  # nothing changed: nothing re-read, the same image
    assert _figure_in(out / "index.html") == before

    spline = package / "tcbviz" / "core" / "_spline.py"
    source = spline.read_text()
    assert "tension: ArrayLike = 0.0," in source
    spline.write_text(source.replace("tension: ArrayLike = 0.0,", "tension: ArrayLike = 0.5,"))
    build()  # incremental: same output folder, same environment, index.rst untouched
    after = _figure_in(out / "index.html")
    assert after != before
    diff = compare_images(first, (out / after).read_bytes())
    assert diff.differing > 500, "the new figure shows the new tension"
