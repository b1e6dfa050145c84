"""Sphinx extension: ``.. tcbviz-figure:: NAME`` puts a registry figure into the docs.

The figure is rendered at build time from the registry and cached under a key that covers
the tcbviz source code, the figure's parameters and the rendering stack (matplotlib,
FreeType, VTK, OpenGL renderer...). The image file is named after the key, and before every
build Sphinx is told to re-read each page whose figures' keys changed, so an incremental
build after a change to the evaluator shows the new figure, never a stale one.

The cache lives in the doctree folder (the source tree may be read-only), superseded images
are removed from it and from the built site's ``_images``, and every step is safe under
``sphinx-build -j N``: parallel readers render into the cache atomically and tolerate each
other's clean-up.

Usage in ``conf.py``: ``extensions = ["tcbviz.site.sphinxext"]``; in a page::

    .. tcbviz-figure:: note-4-tension
       :width: 90%

       An optional caption that replaces the registry's.

A project's own figures work the same way, named ``module:function``: the function takes no
arguments and returns a matplotlib Figure or a pyvista Plotter or mesh, drawn as it draws it
(no tcbviz style), captioned by its docstring's first paragraph unless the directive has
content. Its cache key covers the source of the module and of every module it can reach
through its imports outside the standard library and installed packages (another top-level
package of the project too), and the rendering stack::

    .. tcbviz-figure:: mypkg.figures:damped
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import re
import urllib.parse
from importlib.resources import files
from pathlib import Path
from typing import Any

from docutils import nodes
from docutils.parsers.rst import directives
from sphinx.util.docutils import SphinxDirective

FOLDER = "tcbviz-figures"


_USER_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*(?:\.[A-Za-z_][A-Za-z0-9_]*)*:[A-Za-z_][A-Za-z0-9_]*")


def _user_function(name: str) -> Any:
    """The function of a ``module:function`` figure name (raises ValueError if there is none,
    or the name is not a dotted module path and a function name)."""
    import importlib

    if not _USER_NAME.fullmatch(name):
        raise ValueError(
            f"figure {name!r}: a project's figure is named module:function, with a dotted module "
            "path and a function name (e.g. mypkg.figures:damped)"
        )
    module_name, _, attribute = name.partition(":")
    try:
        module = importlib.import_module(module_name)
    except Exception as exc:  # an import that fails in any way is the page's error, with file and line
        raise ValueError(
            f"figure {name!r}: cannot import {module_name!r}: {type(exc).__name__}: {exc}"
        ) from None
    function = getattr(module, attribute, None)
    if not callable(function):
        raise ValueError(f"figure {name!r}: {module_name} has no function {attribute!r}")
    return function


def _library_folders() -> tuple[str, ...]:
    """The folders of the standard library and of installed packages (their code is covered
    by the rendering stack's versions, not by the project's sources)."""
    import sysconfig

    names = ("stdlib", "platstdlib", "purelib", "platlib")
    return tuple(sorted({os.path.realpath(sysconfig.get_paths()[n]) for n in names}))


_DIGESTS: dict[tuple[str, int, int], str] = {}


def _source_digest(path: str) -> str | None:
    """SHA-256 of a source file, remembered by (path, mtime, size) within a build."""
    try:
        info = os.stat(path)
    except OSError:
        return None
    key = (path, info.st_mtime_ns, info.st_size)
    if key not in _DIGESTS:
        with open(path, "rb") as handle:
            _DIGESTS[key] = hashlib.sha256(handle.read()).hexdigest()
    return _DIGESTS[key]


def _imported_names(path: str, module_name: str, is_package: bool) -> set[str]:
    """The modules a source file imports (absolute names; ``from a import b`` gives ``a``
    and ``a.b``, since ``b`` may be a submodule), from its syntax tree."""
    import ast

    try:
        with open(path, "rb") as handle:
            tree = ast.parse(handle.read(), path)
    except (OSError, SyntaxError, ValueError):
        return set()
    package = module_name if is_package else module_name.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".") if package else []
                keep = len(parts) - (node.level - 1)
                if keep < 0:
                    continue
                base = ".".join([*parts[:keep], *([base] if base else [])])
            if base:
                found.add(base)
                found.update(f"{base}.{alias.name}" for alias in node.names if alias.name != "*")
    return found


def _module_file(name: str) -> tuple[str | None, bool]:
    """Where module ``name``'s source is, and whether it is a package, without importing it
    when it is not loaded yet (None: no source file, a built-in, or not found)."""
    import importlib.util
    import sys

    module = sys.modules.get(name)
    if module is not None:
        path = getattr(module, "__file__", None)
        return path, hasattr(module, "__path__")
    try:
        spec = importlib.util.find_spec(name)
    except (ImportError, ValueError, AttributeError):
        return None, False
    if spec is None or not spec.has_location:
        return None, False
    return spec.origin, spec.submodule_search_locations is not None


def _project_sources(module_name: str) -> dict[str, str]:
    """SHA-256 of the source of every module a project's figure can reach outside the
    standard library and installed packages: its own module, every module it imports, and
    theirs in turn, with their parent packages, found from the import statements (so the
    key does not depend on what happened to be loaded before)."""
    libraries = _library_folders()
    digests: dict[str, str] = {}
    queue = [module_name]
    seen: set[str] = set()
    while queue:
        name = queue.pop()
        if name in seen:
            continue
        seen.add(name)
        parts = name.split(".")
        queue.extend(".".join(parts[:k]) for k in range(1, len(parts)))  # parents run first
        path, is_package = _module_file(name)
        if not path or not path.endswith(".py") or os.path.realpath(path).startswith(libraries):
            continue
        digest = _source_digest(path)
        if digest is None:
            continue
        digests[name] = digest
        queue.extend(_imported_names(path, name, is_package))
    return dict(sorted(digests.items()))


def _user_key(name: str) -> str:
    from tcbviz._stacks import code_digest, stack

    function = _user_function(name)
    parts = {
        "code": code_digest(),
        "name": name,
        "sources": _project_sources(function.__module__),
        "stack": stack(with_3d=True),
    }
    return hashlib.sha256(json.dumps(parts, sort_keys=True).encode()).hexdigest()[:20]


def _file_stem(name: str) -> str:
    """A file name for a figure name (``mypkg.figures:damped`` becomes ``mypkg.figures-damped``)."""
    return re.sub(r"[^A-Za-z0-9._-]", "-", name)


def figure_key(name: str) -> str:
    """The cache key of a figure: code, parameters (or a project's sources) and rendering stack."""
    from tcbviz._stacks import code_digest, stack
    from tcbviz.figures import get

    if ":" in name:
        return _user_key(name)
    spec = get(name)
    parts = {
        "code": code_digest(),
        "name": spec.name,
        "kind": spec.kind,
        "builder": f"{spec.builder.__module__}.{spec.builder.__qualname__}",
        "params": repr(sorted(spec.params.items())),
        "stack": stack(with_3d=spec.kind == "3d"),
    }
    return hashlib.sha256(json.dumps(parts, sort_keys=True).encode()).hexdigest()[:20]


def _ensure_image(cache_dir: Path, name: str, key: str) -> Path:
    """Render figure ``name`` into ``cache_dir`` unless its keyed file exists; drop older keys."""
    from tcbviz._atomic import write_bytes_atomic
    from tcbviz.figures import get, render

    stem = _file_stem(name)
    target = cache_dir / f"{stem}-{key}.png"
    if not target.exists():
        if ":" in name:
            from tcbviz.regression._user import close, rendered

            figure = _user_function(name)()
            png = rendered(figure, stem, source=f"figure {name}").files["png"]
            close(figure)
        else:
            png = render(get(name), graphics=False).files["png"]
        write_bytes_atomic(target, png)
        for old in cache_dir.glob(f"{stem}-*.png"):  # earlier keys of this figure
            if old != target and old.stem.rsplit("-", 1)[0] == stem:
                old.unlink(missing_ok=True)  # another parallel reader may have removed it
    return target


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
        if ":" in name:
            spec = self._user_spec(name)
        else:
            try:
                spec = get(name)
            except UnknownFigureError as exc:
                raise self.error(str(exc)) from None
        try:
            key = figure_key(name)
            path = _ensure_image(Path(self.env.doctreedir) / FOLDER, name, key)
        except (TypeError, ValueError) as exc:
            raise self.error(str(exc)) from None
        except Exception as exc:  # a project's figure that raises: the page's error, not a crash
            raise self.error(f"figure {name!r} raised {type(exc).__name__}: {exc}") from None
        keys = self.env.tcbviz_figures.setdefault(self.env.docname, {})  # type: ignore[attr-defined]
        keys[name] = key
        # relative to the page's folder, which Sphinx resolves wherever the cache is
        here = Path(self.env.srcdir) / Path(self.env.docname).parent
        uri = Path(os.path.relpath(path, here)).as_posix()
        image = nodes.image(uri=uri, alt=self.options.get("alt", spec.caption))
        if "width" in self.options:
            image["width"] = self.options["width"]
        figure = nodes.figure("", image, classes=["tcbviz-figure", *self.options.get("class", [])])
        # one page may show a figure twice: ids must stay unique on the page
        used = self.env.temp_data.setdefault("tcbviz_figure_ids", {})
        used[name] = used.get(name, 0) + 1
        figure["ids"] = [f"figure-{_file_stem(name)}" + (f"-{used[name]}" if used[name] > 1 else "")]
        caption = nodes.caption()
        if self.content:
            caption += self.parse_content_to_nodes()
        else:
            text = nodes.paragraph(text=spec.caption + " ")
            where = f"figure {name}" if ":" in name else f"{spec.source}; figure {name}"
            text += nodes.emphasis(text=f"({where})")
            caption += text
        figure += caption
        if getattr(spec, "explore", None) is not None and "explore" in self.env.found_docs:
            # a link that opens the explorer on this figure's curve (html builders)
            up = "../" * self.env.docname.count("/")
            state = urllib.parse.quote(json.dumps(dict(spec.explore), separators=(",", ":")))
            link = nodes.reference("", "Open in the explorer", refuri=f"{up}explore.html#{state}")
            figure += nodes.paragraph("", "", link, classes=["tcbviz-explore-link"])
        return [figure]

    def _user_spec(self, name: str) -> Any:
        """What the directive needs of a project's figure: its caption (the docstring) and source."""
        from types import SimpleNamespace

        try:
            function = _user_function(name)
        except ValueError as exc:
            raise self.error(str(exc)) from None
        doc = (function.__doc__ or "").strip().split("\n\n")[0]
        return SimpleNamespace(name=name, caption=" ".join(doc.split()) or name, source=name, explore=None)


def _init_env(app: Any) -> None:
    if not hasattr(app.env, "tcbviz_figures"):
        app.env.tcbviz_figures = {}
    if not hasattr(app.env, "tcbviz_explorer_pages"):
        app.env.tcbviz_explorer_pages = set()


def _outdated(app: Any, env: Any, added: set, changed: set, removed: set) -> list[str]:
    """Pages whose figures' keys no longer match: re-read them even if the page is unchanged."""
    stale = []
    for docname, figures in getattr(env, "tcbviz_figures", {}).items():
        if docname in removed:
            continue
        try:
            if any(figure_key(name) != key for name, key in figures.items()):
                stale.append(docname)
        except Exception:  # a figure left the registry, or its module fails: re-read to report it
            stale.append(docname)
    return stale


def _purge(app: Any, env: Any, docname: str) -> None:
    getattr(env, "tcbviz_figures", {}).pop(docname, None)
    getattr(env, "tcbviz_explorer_pages", set()).discard(docname)


def _merge(app: Any, env: Any, docnames: set, other: Any) -> None:
    env.tcbviz_figures.update(getattr(other, "tcbviz_figures", {}))
    env.tcbviz_explorer_pages.update(getattr(other, "tcbviz_explorer_pages", set()) & set(docnames))


class TCBExplorer(SphinxDirective):
    """``.. tcbviz-explorer::``: the interactive explorer (tcbviz/explorer/), starting on the
    note's six keys; ``:figure: NAME`` starts it on a 2-D registry figure's curve, and
    ``:keys:`` on any other, given as a JSON key file (the fields ``tcbviz plot`` reads:
    points, times, tension, continuity, bias, rule, ends, match_speed).

    ``:keys:`` is checked at build time by the key-file reader and :class:`~tcbviz.TCBSpline`,
    so a typo or an invalid value is a Sphinx error naming the page and line, never a page
    that silently shows another curve. Dials left out default per key, as in key files.
    """

    has_content = False
    option_spec = {"keys": directives.unchanged, "figure": directives.unchanged}  # noqa: RUF012

    def run(self) -> list[nodes.Node]:
        config: dict[str, Any] = {}
        if "figure" in self.options:
            from tcbviz.figures import UnknownFigureError, get

            try:
                spec = get(self.options["figure"])
            except UnknownFigureError as exc:
                raise self.error(str(exc)) from None
            if spec.explore is None:
                raise self.error(f"figure {spec.name!r} has no explorer configuration")
            config.update(spec.explore)
        if "keys" in self.options:
            config.update(self._keys(self.options["keys"]))
        self.env.tcbviz_explorer_pages.add(self.env.docname)  # type: ignore[attr-defined]
        attribute = _attribute(config)
        presets = _attribute(explorer_presets())
        html = (
            f"<div class='tcbviz-explorer' data-config='{attribute}' data-presets='{presets}'>"
            "<p>The explorer needs JavaScript.</p></div>"
        )
        return [nodes.raw("", html, format="html")]

    def _keys(self, text: str) -> dict[str, Any]:
        """The explorer state of a ``:keys:`` key file, validated as ``tcbviz plot`` would."""
        from tcbviz.core._spline import TCBSpline
        from tcbviz.figures import explorer_state
        from tcbviz.keyfile import KeyFileError, parse_json_keys, spline_keywords

        try:  # read exactly as the key-file reader and tcbviz plot read a key file
            keys = spline_keywords(parse_json_keys(text, ":keys:"), where=":keys:")
        except KeyFileError as exc:
            raise self.error(str(exc)) from None
        try:
            spline = TCBSpline(keys.pop("points"), keys.pop("times", None), **keys)
        except (TypeError, ValueError) as exc:
            raise self.error(f":keys: {exc}") from None
        return explorer_state(
            spline.points,
            spline.times,
            rule=spline.rule,
            ends=spline.ends if spline.ends != "tangents" else keys["ends"],
            match_speed=spline.match_speed,
            tension=spline.tension,
            continuity=spline.continuity,
            bias=spline.bias,
        )


#: The explorer's scripts in load order: the evaluator (its parts first), the exports, the state and undo, the
#: text that comes and goes, then the view: its helpers, its parts by what they draw and
#: handle, and last explorer.js, which joins them and starts every explorer on the page.
EXPLORER_SCRIPTS = (
    "tcb-repr.js", "tcb-length.js", "tcb.js", "export.js", "state.js", "keyio.js",
    "ui.js", "panels.js", "canvas.js", "overlay.js", "side.js", "graph.js", "speed.js", "table.js",
    "gestures.js", "explorer.js",
)  # fmt: skip

#: A camera path for the presets: eight 3-D keys rising around a subject, uneven times.
CAMERA_PATH = {
    "points": [
        [0.0, -120.0, 40.0],
        [85.0, -85.0, 55.0],
        [120.0, 0.0, 70.0],
        [85.0, 85.0, 90.0],
        [0.0, 120.0, 110.0],
        [-85.0, 85.0, 120.0],
        [-120.0, 0.0, 100.0],
        [-60.0, -60.0, 60.0],
    ],
    "times": [0.0, 1.0, 2.5, 3.5, 4.5, 6.0, 7.0, 8.0],
    "ends": "natural",
    "tension": [0.0, 0.0, 0.3, 0.0, 0.0, 0.0, 0.3, 0.0],
}


def explorer_presets() -> dict[str, Any]:
    """The curves the explorer offers under "preset": the note's Figures 3-6, the uneven-times
    example and a 3-D camera path, as explorer states (from the figure registry, so a preset
    shows what the figure shows)."""
    from tcbviz.figures import get

    names = {
        "Figure 3: Catmull–Rom": "note-3-catmull-rom",
        "Figure 4: tension": "note-4-tension",
        "Figure 5: continuity": "note-5-continuity",
        "Figure 6: bias": "note-6-bias",
        "uneven times (steps 1, 3, 1, 2)": "nonuniform-rules",
    }
    presets: dict[str, Any] = {label: get(name).explore for label, name in names.items()}
    presets["camera path (3-D keys)"] = CAMERA_PATH
    return presets


def _attribute(value: Any) -> str:
    """JSON for a single-quoted HTML attribute."""
    return json.dumps(value).replace("&", "&amp;").replace("'", "&#39;")


def _explorer_assets(app: Any) -> None:
    """Ship the explorer's script and style with every HTML build (classic scripts: file://)."""
    folder = str(files("tcbviz") / "site" / "explorer")
    if folder not in app.config.html_static_path:
        app.config.html_static_path.append(folder)


def _explorer_page(app: Any, pagename: str, templatename: str, context: dict, doctree: Any) -> None:
    """Link the explorer's script and style into the pages that show an explorer, only."""
    if pagename in getattr(app.env, "tcbviz_explorer_pages", ()):
        for script in EXPLORER_SCRIPTS:
            app.add_js_file(script)
        app.add_css_file("explorer.css")


def _remove_superseded(app: Any, exception: Exception | None) -> None:
    """Delete images of earlier keys from the cache and the built site's ``_images``.

    Runs once, in the main process, after a successful build.
    """
    if exception is not None:
        return
    from tcbviz.figures import REGISTRY

    current = {
        f"{_file_stem(name)}-{key}.png"
        for figures in getattr(app.env, "tcbviz_figures", {}).values()
        for name, key in figures.items()
    }
    # the registry's figures and the project figures the pages show (module:function)
    shown = {
        _file_stem(name) for figures in getattr(app.env, "tcbviz_figures", {}).values() for name in figures
    }
    stems = sorted(set(REGISTRY) | shown)
    pattern = re.compile(rf"^({'|'.join(map(re.escape, stems))})-[0-9a-f]{{20}}\d*\.png$")
    for folder in (Path(app.doctreedir) / FOLDER, Path(app.outdir) / "_images"):
        if not folder.is_dir():
            continue
        for path in folder.iterdir():
            if pattern.match(path.name) and path.name not in current:
                with contextlib.suppress(FileNotFoundError):
                    path.unlink()


def setup(app: Any) -> dict[str, Any]:
    from tcbviz import __version__

    app.add_directive("tcbviz-figure", TCBFigure)
    app.add_directive("tcbviz-explorer", TCBExplorer)
    app.connect("builder-inited", _explorer_assets)
    app.connect("html-page-context", _explorer_page)
    app.connect("builder-inited", _init_env)
    app.connect("env-get-outdated", _outdated)
    app.connect("env-purge-doc", _purge)
    app.connect("env-merge-info", _merge)
    app.connect("build-finished", _remove_superseded)
    return {"version": __version__, "parallel_read_safe": True, "parallel_write_safe": True, "env_version": 4}
