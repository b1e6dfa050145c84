"""The Sphinx extension under parallel builds, read-only sources, repeated figures and stale images."""

from __future__ import annotations

import os
import re
import shutil
import stat
import subprocess
from pathlib import Path

from helpers import ROOT, sphinx

TWO_FIGURE_PAGES = {
    f"page{i}.rst": f"Page {i}\n{'=' * 6}\n\n.. tcbviz-figure:: note-3-catmull-rom\n\n"
    ".. tcbviz-figure:: note-4-tension\n"
    for i in range(6)
}


def _project(tmp_path: Path, pages: dict[str, str]) -> tuple[Path, dict[str, str]]:
    """A small docs project over an editable copy of tcbviz (PYTHONPATH)."""
    package = tmp_path / "pkg"
    shutil.copytree(ROOT / "tcbviz", package / "tcbviz", ignore=shutil.ignore_patterns("__pycache__"))
    project = tmp_path / "docs"
    project.mkdir()
    (project / "conf.py").write_text('extensions = ["tcbviz.site.sphinxext"]\nproject = "t"\n')
    toc = "\n".join(f"   {name[:-4]}" for name in pages)
    (project / "index.rst").write_text(f"Index\n=====\n\n.. toctree::\n\n{toc}\n")
    for name, text in pages.items():
        (project / name).write_text(text)
    return project, {**os.environ, "PYTHONPATH": str(package)}


def _build(project: Path, out: Path, env: dict[str, str], *extra: str) -> subprocess.CompletedProcess[str]:
    done = sphinx("-W", *extra, "-b", "html", str(project), str(out), env=env, cwd=project.parent)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-4000:]
    assert "Traceback" not in done.stderr, done.stderr
    return done


def _change_tension_default(env: dict[str, str], value: str) -> None:
    spline = Path(env["PYTHONPATH"]) / "tcbviz" / "core" / "_spline.py"
    source = spline.read_text()
    spline.write_text(re.sub(r"tension: ArrayLike = [0-9.]+,", f"tension: ArrayLike = {value},", source))


def test_parallel_incremental_builds_after_a_library_change_never_race(tmp_path):
    """Property, repeated: -j 2 incremental builds after each tcbviz change succeed. Two
    processes used to delete the same stale image (FileNotFoundError, 2 runs in 6)."""
    project, env = _project(tmp_path, TWO_FIGURE_PAGES)
    out = tmp_path / "html"
    _build(project, out, env, "-j", "2")
    for value in ("0.1", "0.2", "0.3", "0.4"):
        _change_tension_default(env, value)
        _build(project, out, env, "-j", "2")
        images = sorted(p.name for p in (out / "_images").iterdir())
        # superseded keys are gone from the site: one image per figure
        assert [name.rsplit("-", 1)[0] for name in images] == ["note-3-catmull-rom", "note-4-tension"], images
        cache = Path(out / ".doctrees" / "tcbviz-figures")
        assert len(list(cache.iterdir())) == 2


def test_a_read_only_source_tree_builds(tmp_path):
    """The figure cache lives with the doctrees, not in the sources."""
    project, env = _project(tmp_path, {"page.rst": "Page\n====\n\n.. tcbviz-figure:: note-3-catmull-rom\n"})
    for path in [project, *project.iterdir()]:
        path.chmod(path.stat().st_mode & ~(stat.S_IWUSR | stat.S_IWGRP | stat.S_IWOTH))
    try:
        # root ignores permission bits: check that nothing is written there, too
        before = sorted(p.name for p in project.iterdir())
        _build(project, tmp_path / "html", env)
        assert sorted(p.name for p in project.iterdir()) == before
    finally:
        project.chmod(0o755)


def test_a_figure_used_twice_on_a_page_gets_unique_ids(tmp_path):
    page = "Page\n====\n\n.. tcbviz-figure:: note-3-catmull-rom\n\n.. tcbviz-figure:: note-3-catmull-rom\n"
    project, env = _project(tmp_path, {"page.rst": page})
    _build(project, tmp_path / "html", env)
    html = (tmp_path / "html" / "page.html").read_text()
    ids = re.findall(r'id="(figure-note-3-catmull-rom[^"]*)"', html)
    assert ids == ["figure-note-3-catmull-rom", "figure-note-3-catmull-rom-2"]


def test_explorer_keys_are_read_as_the_key_file_reader_reads_them(tmp_path):
    """A closed JSON key file that repeats its first point is a 3-key loop for tcbviz plot:
    the directive's :keys: must take it the same way (oracle: the CLI on the same text)."""
    import json as _json

    from helpers import build_site

    from tcbviz.cli import main

    text = '{"points": [[0,0],[1,1],[2,0],[0,0]], "times": [0,1,2,3], "ends": "closed"}'
    key_file = tmp_path / "closed.json"
    key_file.write_text(text)
    assert main(["plot", str(key_file), "--out", str(tmp_path / "o.png")]) == 0
    out = build_site(
        tmp_path / "site", {"index.rst": f"Closed\n======\n\n.. tcbviz-explorer::\n   :keys: {text}\n"}
    )
    html = (out / "index.html").read_text()
    config = _json.loads(
        html.split("data-config='", 1)[1].split("'", 1)[0].replace("&#39;", "'").replace("&amp;", "&")
    )
    assert len(config["points"]) == 3 and config["ends"] == "closed"
