"""pytest-mpl's marker run by tcbviz's engine: ``pytest --tcbviz-mpl``.

A project with a pytest-mpl suite switches by adding one flag: every test marked
``@pytest.mark.mpl_image_compare`` is run as pytest-mpl runs it (the figure drawn inside its
style, ``classic`` by default, and backend; ``remove_text`` applied to the figure it returns),
and the figure it returns is checked through tcbviz's three layers in the folder pytest-mpl
would use (``baseline_dir`` relative to the test's file, ``baseline/`` by default, or
``--mpl-baseline-path``), under the name pytest-mpl would give its PNG. The figure is closed
afterwards. Modelled on pytest-mpl 0.19's ``plugin.py`` (its ``pytest_runtest_call``,
``get_baseline_directory``, ``generate_filename`` and ``pathify``), in tcbviz's own words.

The keywords: ``baseline_dir``, ``filename``, ``style``, ``backend``, ``remove_text`` and
``savefig_kwargs`` (for the saving, except ``format``: the layers are PNG) act as in
pytest-mpl; ``tolerance`` (an RMS of the image) and ``deterministic`` have no counterpart
(the layers have their own tolerances; tcbviz's saves hold no timestamp) and are taken and
not used; ``hash_library``, ``results_always`` and ``extension`` likewise.

pytest-mpl's options, where they have a meaning (:func:`configure`): ``--mpl-baseline-path``
(with ``--mpl-baseline-relative``), ``--mpl-use-full-test-name``, ``--mpl-default-style``
and ``--mpl-default-backend`` as above; ``--mpl-generate-path=DIR`` accepts every figure
into ``DIR`` (one folder for all, as pytest-mpl writes it); ``--mpl-results-path=DIR`` is
where failed figures' results and the review page go; ``--mpl-generate-summary`` takes
pytest-mpl's formats: ``json`` writes ``results.json`` there (every figure's verdict, keyed
by test, with pytest-mpl's keys where they have a meaning), ``html`` and ``basic-html`` are
tcbviz's review page, written whenever a figure fails or drifts. Where pytest-mpl is not
installed tcbviz defines these options and pytest-mpl's ini names itself
(:func:`add_options`), so that a project that removed it keeps its flags and configuration.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import pytest

#: pytest-mpl's command-line options that tcbviz reads, and how they store (its own, 0.19).
OPTIONS = {
    "mpl-baseline-path": "store", "mpl-baseline-relative": "store_true", "mpl-generate-path": "store",
    "mpl-results-path": "store", "mpl-generate-summary": "store", "mpl-use-full-test-name": "store_true",
    "mpl-default-style": "store", "mpl-default-backend": "store",
}  # fmt: skip
#: pytest-mpl's ini names and their types: those tcbviz reads, and those it takes unused.
INI = {
    "mpl-baseline-path": "string", "mpl-results-path": "string", "mpl-generate-summary": "string",
    "mpl-use-full-test-name": "bool", "mpl-default-style": "string", "mpl-default-backend": "string",
    "mpl-default-tolerance": "string", "mpl-results-always": "string", "mpl-hash-library": "string",
    "mpl-deterministic": "bool",
}  # fmt: skip
SUMMARIES = ("html", "json", "basic-html")
_RECORDED = ("name", "status", "reasons", "drift", "numbers", "stack", "baselines")  # in results.json
KEYWORDS = frozenset(
    {"baseline_dir", "filename", "tolerance", "style", "savefig_kwargs", "remove_text", "deterministic",
     "backend", "extension", "hash_library", "results_always"}
)  # fmt: skip
ORIGINAL = pytest.StashKey[Any]()


def peer_option(config: pytest.Config, name: str) -> Any:
    """An option of pytest-mpl's or pytest-pyvista's, or None where no plugin defines it
    (the plugin not installed, and tcbviz not defining it either)."""
    try:
        return config.getoption(name)
    except ValueError:
        return None


def _setting(config: pytest.Config, name: str) -> Any:
    """pytest-mpl's setting ``name``: its option ``--name``, else its ini value ``name``."""
    option = peer_option(config, f"--{name}")
    if option:
        return option
    try:
        return config.getini(name)
    except ValueError:
        return None


def add_options(parser: pytest.Parser) -> None:
    """pytest-mpl's options and ini names, for a run without pytest-mpl installed."""
    group = parser.getgroup("tcbviz", "figure regression tests (tcbviz)")
    for name, action in OPTIONS.items():
        group.addoption(
            f"--{name}", action=action, default=None, help=f"pytest-mpl's {name}, read under --tcbviz-mpl"
        )
    for name, kind in INI.items():
        parser.addini(name, f"pytest-mpl's {name} (--tcbviz-mpl)", type=kind, default=None)  # type: ignore[arg-type]


def configure(config: pytest.Config, state: Any) -> None:
    """Read pytest-mpl's options into the session (``state``) for ``--tcbviz-mpl``.

    Paths given on the command line are relative to where pytest runs, as pytest-mpl has
    them; ``--mpl-generate-path`` turns accepting on, into that folder.
    """
    if peer_option(config, "--mpl"):
        raise pytest.UsageError("--tcbviz-mpl and pytest-mpl's --mpl both compare the figures: choose one")
    here = Path(config.invocation_params.dir)
    generate = peer_option(config, "--mpl-generate-path")
    if generate:
        state.accept, state.generated = True, here / generate
    results = _setting(config, "mpl-results-path")
    if results:
        state.results = here / results
    summary = _setting(config, "mpl-generate-summary")
    if summary:
        formats = {part.strip().lower() for part in str(summary).split(",") if part.strip()}
        unknown = sorted(formats - set(SUMMARIES))
        if unknown:
            raise pytest.UsageError(
                f"--mpl-generate-summary: {unknown[0]!r} is not one of {', '.join(SUMMARIES)} "
                f"(got {summary!r})"
            )
        state.summaries = frozenset(formats)
    config.addinivalue_line("markers", "mpl_image_compare: pytest-mpl's marker, run by tcbviz (--tcbviz-mpl)")


def write_summary(state: Any) -> Path | None:
    """``results.json`` for ``--mpl-generate-summary=json``: every figure's verdict keyed by
    its test, with pytest-mpl's keys (``status``, ``status_msg``, ``baseline_image``,
    ``result_image``, ``diff_image``, image paths relative to the results folder) and
    tcbviz's own (``tcbviz``: the layers' reasons, the drift, the numbers, the stack)."""
    import json

    from tcbviz._atomic import write_inside

    if "json" not in state.summaries:
        return None
    summary = {}
    for r in state.records:
        folder = Path(state.results) / r["name"]
        images = {
            f"{kind}_image": f"{r['name']}/{kind}.png"
            for kind in ("baseline", "result", "diff")
            if (folder / f"{kind}.png").is_file()
        }
        status = {"drift": "passed", "approved": "passed"}.get(r["status"], r["status"])
        summary[r.get("test") or r["name"]] = {
            "status": status,
            "status_msg": "; ".join(r["reasons"] or r["drift"]) or None,
            **images,
            "tcbviz": {k: r.get(k) for k in _RECORDED},
        }
    path = Path(state.results) / "results.json"
    Path(state.results).mkdir(parents=True, exist_ok=True)
    write_inside(state.results, path, json.dumps(summary, indent=2, sort_keys=True).encode())
    return path


def baseline_folder(item: pytest.Item) -> Path:
    """Where pytest-mpl keeps this test's baselines: the marker's ``baseline_dir`` relative to
    the test's file, else ``--mpl-baseline-path`` (relative to where pytest runs, or with
    ``--mpl-baseline-relative`` to the test's file), else ``baseline/`` beside the test."""
    marker = item.get_closest_marker("mpl_image_compare")
    here = Path(item.path).parent
    given = marker.kwargs.get("baseline_dir") if marker else None
    if given:
        return here / given
    path = _setting(item.config, "mpl-baseline-path")
    if path:
        relative = _setting(item.config, "mpl-baseline-relative")
        return here / path if relative else Path(item.config.invocation_params.dir) / path
    return here / "baseline"


def figure_name(item: pytest.Item) -> str:
    """The name pytest-mpl gives the test's PNG, without its extension: ``filename=``, else
    the test's name (``--mpl-use-full-test-name``: with its module and class), with ``[``,
    ``]`` and ``/`` made ``_`` as pytest-mpl does, and any other character a baseline name
    cannot hold made ``_``."""
    marker = item.get_closest_marker("mpl_image_compare")
    filename = marker.kwargs.get("filename") if marker else None
    if filename is None:
        if _setting(item.config, "mpl-use-full-test-name"):
            parts = [item.module.__name__, *([item.cls.__name__] if item.cls else []), item.name]
            filename = ".".join(parts)
        else:
            filename = item.name
    stem = re.sub(r"\.(png|svg|pdf|eps)$", "", str(filename))
    stem = stem.replace("[", "_").replace("]", "_").replace("/", "_").rstrip("_")
    return re.sub(r"[^A-Za-z0-9._-]", "_", stem).lstrip("._-") or "figure"


def default_style(config: pytest.Config) -> Any:
    return _setting(config, "mpl-default-style") or "classic"


def default_backend(config: pytest.Config) -> str:
    return _setting(config, "mpl-default-backend") or "agg"


@contextmanager
def drawing(style: Any, backend: str) -> Iterator[None]:
    """Inside the style (from matplotlib's defaults, as pytest-mpl draws) and the backend."""
    import matplotlib
    import matplotlib.pyplot as plt

    before = matplotlib.get_backend().lower()
    with plt.style.context(style, after_reset=True):
        if before != backend.lower():
            plt.switch_backend(backend)
        try:
            yield
        finally:
            if before != backend.lower():
                plt.switch_backend(before)


def run(item: pytest.Function, checker: Any) -> None:
    """Run a test marked ``mpl_image_compare`` and check the figure it returns."""
    __tracebackhide__ = True
    marker = item.get_closest_marker("mpl_image_compare")
    unknown = sorted(set(marker.kwargs) - KEYWORDS)
    if marker.args or unknown:
        raise TypeError(
            "mpl_image_compare takes pytest-mpl's keywords only (" + ", ".join(sorted(KEYWORDS)) + "); got "
            + (f"positional {marker.args!r}" if marker.args else f"{unknown[0]}=")
        )  # fmt: skip
    kwargs = marker.kwargs
    function = item.stash.get(ORIGINAL, item.obj)  # pytest-mpl's own wrapper keeps the figure
    arguments = {arg: item.funcargs[arg] for arg in item._fixtureinfo.argnames}
    savefig = {k: v for k, v in (kwargs.get("savefig_kwargs") or {}).items() if k != "format"}
    from tcbviz.regression._user import close

    with drawing(
        kwargs.get("style", default_style(item.config)), kwargs.get("backend", default_backend(item.config))
    ):
        figure = function(**arguments)
        if figure is None:
            raise TypeError(f"{item.name} is marked mpl_image_compare but returned None: return the figure")
        try:
            if kwargs.get("remove_text"):
                from matplotlib.testing.decorators import remove_ticks_and_titles

                remove_ticks_and_titles(figure)
            # a filename= that several tests give is one baseline they must all match, as in
            # pytest-mpl (mpl-scatter-density's two origins draw one picture): not a clash
            checker.shared = "filename" in kwargs
            checker.check(figure, figure_name(item), savefig=savefig or None)
        finally:
            close(figure)
