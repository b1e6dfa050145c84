"""One render per figure per test run, for the pytest runs that the plugin tests start.

The plugin tests (test_plugin.py, test_regression_sensitivity.py) each run ``pytest -m
figures`` in a pytester subprocess, some under a mutation of tcbviz. Each of those runs would
draw its figures again, though two runs under the same mutation draw the very same figures:
the renders are reproducible to the byte (test_figures.py holds that). This module, written
into each of those subprocesses' conftest, keeps each figure's render in a folder that the
whole test run shares, so that a figure is drawn once per run under each mutation.

A render is only ever reused where it is the same render:

* the key names the mutation the subprocess's conftest activates (None for none), and the
  conftest is the only thing that changes tcbviz in those subprocesses;
* the key names the figure, its formats, the Python, the digest of tcbviz's code and the
  2-D stack;
* only a registry figure is kept (a project's own spec of the same name is drawn afresh);
* the folder lives for one test run (pytest's basetemp), so no other code can meet it.

The text-free graphics layer, which a check rasterises only when a PNG differs, is kept the
same way when it is first drawn, and a reused render draws it only if no run has yet.
"""

from __future__ import annotations

import functools
import hashlib
import os
import pickle
import sys
from pathlib import Path
from typing import Any

#: The environment variable that names the shared folder; no folder, no reuse.
FOLDER = "TCBVIZ_TEST_RENDERS"
#: The file in that folder with a line for each figure drawn: what, figure, mutation.
DRAWS = "draws.log"

CONFTEST = """
import render_cache
render_cache.install({mutation!r})
"""
#: The mutation active in this process, held: a context manager collected would undo it.
_ACTIVE: list[Any] = []


def conftest(mutation: str | None) -> str:
    """The conftest of a figure run: the cache installed, then the mutation (if any) active."""
    return CONFTEST.format(mutation=mutation)


@functools.cache
def _running() -> str:
    """The code and the stack drawing here (one for the run, but a key should say what it assumes)."""
    from tcbviz._stacks import code_digest, stack

    return repr((sys.executable, code_digest(), sorted(stack(with_3d=False).items())))


def _key(*parts: Any) -> str:
    return hashlib.sha256(repr((parts, _running())).encode()).hexdigest()[:32]


def _load(folder: Path, key: str) -> Any:
    try:
        return pickle.loads((folder / key).read_bytes())
    except FileNotFoundError:
        return None


def _drawn(folder: Path, what: str, name: str, mutation: str | None) -> None:
    """Log a real draw (one short line, appended: whole even when xdist workers race)."""
    with open(folder / DRAWS, "a") as log:
        log.write(f"{what} {name} {mutation}\n")


def _store(folder: Path, key: str, value: Any) -> None:
    from tcbviz._atomic import write_bytes_atomic

    write_bytes_atomic(folder / key, pickle.dumps(value))  # xdist workers may race: atomic


def install(mutation: str | None) -> None:
    """Activate ``mutation`` (a name in tests/mutations.py) and reuse renders made under it."""
    import mutations

    import tcbviz.figures as figures
    from tcbviz.regression._rendered import Rendered

    if mutation is not None:  # for the whole subprocess
        _ACTIVE.append(getattr(mutations, mutation)())
        _ACTIVE[-1].__enter__()
    where = os.environ.get(FOLDER)
    if not where:
        return
    folder = Path(where)
    draw = figures.render

    def graphics_of(spec: Any) -> bytes:
        key = _key("graphics", spec.name, mutation)
        layer = _load(folder, key)
        if layer is None:
            _drawn(folder, "graphics", spec.name, mutation)
            layer = draw(spec).graphics
            _store(folder, key, layer)
        return layer

    def render(spec: Any, formats: tuple[str, ...] = ("png",), *, graphics: bool = True) -> Any:
        if figures.REGISTRY.get(spec.name) is not spec:
            return draw(spec, formats, graphics=graphics)
        key, layer_key = (
            _key("render", spec.name, tuple(formats), mutation),
            _key("graphics", spec.name, mutation),
        )
        kept = _load(folder, key)
        if kept is None:
            _drawn(folder, "render", spec.name, mutation)
            rendered = draw(spec, formats, graphics=False)
            kept = {"files": rendered.files, "data": rendered.data}
            _store(folder, key, kept)
            if rendered.graphics is not None:  # a 3-D figure's layer comes with its render
                _store(folder, layer_key, rendered.graphics)
            elif rendered.draw_graphics is not None:
                lazy = rendered.draw_graphics

                def draw_and_keep() -> bytes:
                    _drawn(folder, "graphics", spec.name, mutation)
                    layer = lazy()
                    _store(folder, layer_key, layer)
                    return layer

                rendered.draw_graphics = draw_and_keep
            if graphics:
                rendered.graphics_layer()
            return rendered
        subject = figures.subject_of(spec)
        result = Rendered(subject, kept["files"], None, kept["data"], lambda: graphics_of(spec))
        if graphics:
            result.graphics_layer()
        return result

    figures.render = render
