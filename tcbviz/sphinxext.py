"""Sphinx extension: ``.. tcbviz-figure:: NAME`` puts a registry figure into the docs.

The figure is rendered at build time from the registry and cached under a key that covers
the tcbviz source code, the figure's parameters and the rendering stack (matplotlib,
FreeType, VTK, OpenGL renderer...). The image file is named after the key, and before every
build Sphinx is told to re-read each page whose figures' keys changed, so an incremental
build after a change to the evaluator shows the new figure, never a stale one.

Usage in ``conf.py``: ``extensions = ["tcbviz.sphinxext"]``; in a page::

    .. tcbviz-figure:: note-4-tension
       :width: 90%

       An optional caption that replaces the registry's.
"""

from __future__ import annotations

import hashlib
import json
from functools import cache
from importlib.resources import files
from pathlib import Path
from typing import Any

from docutils import nodes
from docutils.parsers.rst import directives
from sphinx.util.docutils import SphinxDirective

__all__ = ["TCBFigure", "figure_key", "setup"]

FOLDER = "_figures"


@cache
def _code_digest() -> str:
    """SHA-256 over every source and style file of the installed tcbviz package."""
    digest = hashlib.sha256()
    root = Path(str(files("tcbviz")))
    for path in sorted(root.rglob("*")):
        if path.suffix in (".py", ".mplstyle") and "__pycache__" not in path.parts:
            digest.update(str(path.relative_to(root)).encode())
            digest.update(path.read_bytes())
    return digest.hexdigest()


def figure_key(name: str) -> str:
    """The cache key of a registry figure: code, parameters and rendering stack."""
    from tcbviz.baseline import stack
    from tcbviz.figures import get

    spec = get(name)
    parts = {
        "code": _code_digest(),
        "name": spec.name,
        "kind": spec.kind,
        "builder": f"{spec.builder.__module__}.{spec.builder.__qualname__}",
        "params": repr(sorted(spec.params.items())),
        "stack": stack(with_3d=spec.kind == "3d"),
    }
    return hashlib.sha256(json.dumps(parts, sort_keys=True).encode()).hexdigest()[:20]


def _ensure_image(srcdir: Path, name: str, key: str) -> str:
    """Render figure ``name`` into ``srcdir/_figures`` unless its keyed file exists."""
    from tcbviz.atomic import write_bytes_atomic
    from tcbviz.figures import get, render

    folder = srcdir / FOLDER
    target = folder / f"{name}-{key}.png"
    if not target.exists():
        png = render(get(name), graphics=False).files["png"]
        write_bytes_atomic(target, png)
        for old in folder.glob(f"{name}-*.png"):  # earlier keys of this figure
            if old != target and old.stem.rsplit("-", 1)[0] == name:
                old.unlink()
    return f"/{FOLDER}/{target.name}"


class TCBFigure(SphinxDirective):
    """``.. tcbviz-figure:: NAME``: a registry figure with its caption and source."""

    required_arguments = 1
    has_content = True
    option_spec = {  # noqa: RUF012  (docutils reads a plain class attribute)
        "width": directives.length_or_percentage_or_unitless,
        "alt": directives.unchanged,
        "class": directives.class_option,
    }

    def run(self) -> list[nodes.Node]:
        from tcbviz.figures import UnknownFigureError, get

        name = self.arguments[0]
        try:
            spec = get(name)
        except UnknownFigureError as exc:
            raise self.error(str(exc)) from None
        key = figure_key(name)
        uri = _ensure_image(Path(self.env.srcdir), name, key)
        keys = self.env.tcbviz_figures.setdefault(self.env.docname, {})  # type: ignore[attr-defined]
        keys[name] = key
        image = nodes.image(uri=uri, alt=self.options.get("alt", spec.caption))
        if "width" in self.options:
            image["width"] = self.options["width"]
        figure = nodes.figure("", image, classes=["tcbviz-figure", *self.options.get("class", [])])
        figure["ids"] = [f"figure-{name}"]
        caption = nodes.caption()
        if self.content:
            caption += self.parse_content_to_nodes()
        else:
            text = nodes.paragraph(text=spec.caption + " ")
            text += nodes.emphasis(text=f"({spec.source}; figure {name})")
            caption += text
        figure += caption
        return [figure]


def _init_env(app: Any) -> None:
    if not hasattr(app.env, "tcbviz_figures"):
        app.env.tcbviz_figures = {}


def _outdated(app: Any, env: Any, added: set, changed: set, removed: set) -> list[str]:
    """Pages whose figures' keys no longer match: re-read them even if the page is unchanged."""
    stale = []
    for docname, figures in getattr(env, "tcbviz_figures", {}).items():
        if docname in removed:
            continue
        try:
            if any(figure_key(name) != key for name, key in figures.items()):
                stale.append(docname)
        except ValueError:  # a figure left the registry: re-read to report it
            stale.append(docname)
    return stale


def _purge(app: Any, env: Any, docname: str) -> None:
    getattr(env, "tcbviz_figures", {}).pop(docname, None)


def _merge(app: Any, env: Any, docnames: set, other: Any) -> None:
    env.tcbviz_figures.update(getattr(other, "tcbviz_figures", {}))


def setup(app: Any) -> dict[str, Any]:
    from tcbviz import __version__

    app.add_directive("tcbviz-figure", TCBFigure)
    app.connect("builder-inited", _init_env)
    app.connect("env-get-outdated", _outdated)
    app.connect("env-purge-doc", _purge)
    app.connect("env-merge-info", _merge)
    return {"version": __version__, "parallel_read_safe": True, "parallel_write_safe": True, "env_version": 1}
