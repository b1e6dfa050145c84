"""pytest plugin for figure regression tests (registered through the ``pytest11`` entry point).

Provides the ``figure_regression`` fixture (anyone's
matplotlib Figure or pyvista Plotter or mesh), the ``tcbviz_figure`` marker for tests that
return a figure, the options ``--tcbviz-strict``, ``--tcbviz-baselines``,
``--tcbviz-results``, ``--tcbviz-accept``, ``--tcbviz-accept-stack``, ``--tcbviz-no-compare``,
``--tcbviz-hash-only`` and ``--tcbviz-prune``, and five ini options (``tcbviz_baselines``,
``tcbviz_results``, ``tcbviz_strict``, ``tcbviz_compare``, ``tcbviz_hash_only``).
At the end of a session it prints a summary that compares the running software stack with
the baselines', writes an offline review page for every figure that failed or whose image
drifted, retires the results of figures that now pass, reports baselines no figure owns, and
after a full run lists (or with ``--tcbviz-prune`` removes) baselines no test checked.

Under pytest-xdist every worker records each verdict in its test report
(``user_properties``); the controller merges them, so the summary and the review page
cover the whole run.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pytest

from tcbviz._advice import DEFAULT_BASELINES

#: The keys under which a check records its verdict in its test report (_report.py reads them).
RECORD = "tcbviz_figure"
UNCOMPARED = "tcbviz_not_compared"


@dataclass
class _Session:
    baselines: Path
    results: Path
    strict: bool
    root: Path
    records: list[dict[str, Any]] = field(default_factory=list)
    owners: dict[str, str] = field(default_factory=dict)  # a figure's folder/name -> its test
    accept: bool = False  # write the baselines of failing and new figures (a project's own)
    accept_stack: bool = False  # ... even where the stack that writes the files differs
    compare: bool = True  # --tcbviz-no-compare: the tests run, no figure is compared
    hash_only: bool = False  # --tcbviz-hash-only: accepted images are kept as hashes, not PNGs
    mpl: bool = False  # --tcbviz-mpl: pytest-mpl's marker is run by tcbviz
    generated: Path | None = None  # --mpl-generate-path: every pytest-mpl figure accepted here
    summaries: frozenset[str] = frozenset()  # --mpl-generate-summary's formats
    summary_path: Path | None = None  # where results.json went
    prune: bool = False  # --tcbviz-prune: remove stale baselines after a full, green run
    not_compared: int = 0
    review_error: str = ""


_SESSION = pytest.StashKey[_Session]()


def pytest_addoption(parser: pytest.Parser, pluginmanager: pytest.PytestPluginManager) -> None:
    parser.addini(
        "tcbviz_baselines",
        "folder of the committed figure baselines",
        type="string",
        default=str(DEFAULT_BASELINES),
    )
    parser.addini(
        "tcbviz_results",
        "folder for failed figures' results and the review page",
        type="string",
        default=".tcbviz-results",
    )
    parser.addini(
        "tcbviz_compare",
        "compare figures with their baselines (false: the tests run, nothing is compared)",
        type="bool",
        default=True,
    )
    parser.addini(
        "tcbviz_hash_only",
        "keep accepted images as their SHA-256 in the manifest, not as PNG files",
        type="bool",
        default=False,
    )
    parser.addini(
        "tcbviz_strict",
        "fail on the full-image layer even when the rasterising stack differs from the baselines'",
        type="bool",
        default=False,
    )
    group = parser.getgroup("tcbviz", "figure regression tests (tcbviz)")
    group.addoption(
        "--tcbviz-baselines",
        metavar="DIR",
        default=None,
        help="folder of the figure baselines (default: the ini option tcbviz_baselines, figures/)",
    )
    group.addoption(
        "--tcbviz-results",
        metavar="DIR",
        default=None,
        help="folder for failed figures' results and the review page (default: .tcbviz-results)",
    )
    group.addoption(
        "--tcbviz-accept",
        action="store_true",
        default=False,
        help="write the baselines of the figures checked here that fail or are new (the others "
        "are left alone); refused where the stack that writes the files differs from theirs",
    )
    group.addoption(
        "--tcbviz-accept-stack",
        action="store_true",
        default=False,
        help="like --tcbviz-accept, and also where the stack differs: the baselines are "
        "re-rendered and recorded on this stack",
    )
    group.addoption(
        "--tcbviz-no-compare",
        action="store_true",
        default=False,
        help="run the tests but compare no figure with its baseline (pytest-mpl's default "
        "without --mpl); the ini option tcbviz_compare = false does the same",
    )
    group.addoption(
        "--tcbviz-mpl",
        action="store_true",
        default=False,
        help="run the tests marked mpl_image_compare (pytest-mpl's) and those using "
        "verify_image_cache (pytest-pyvista's) through tcbviz's three layers, with their "
        "keywords, in the folders those plugins would use",
    )
    group.addoption(
        "--tcbviz-hash-only",
        action="store_true",
        default=False,
        help="with --tcbviz-accept, keep the images as their SHA-256 in the manifest instead of "
        "PNG files (the data layer stays a file); turns PNG baselines of passing figures into "
        "hashes too; the ini option tcbviz_hash_only = true does the same",
    )
    group.addoption(
        "--tcbviz-prune",
        action="store_true",
        default=False,
        help="after a full run in which every test passed, remove the baselines no test "
        "checked (stale: their test was renamed or removed)",
    )
    group.addoption(
        "--tcbviz-strict",
        action="store_true",
        default=False,
        help="fail figure checks on full-image drift even when matplotlib, FreeType, VTK or "
        "the OpenGL renderer differ from the baselines' (default: report it)",
    )

    if not _loads(pluginmanager, "pytest_mpl", "pytest_mpl"):  # else pytest-mpl defines its own options
        from tcbviz.regression._mpl_compat import add_options

        add_options(parser)
    if not _loads(pluginmanager, "pytest_pyvista", "pyvista"):  # else pytest-pyvista defines its own
        from tcbviz.regression import _pyvista_compat

        _pyvista_compat.add_options(parser)


def _loads(pluginmanager: pytest.PytestPluginManager, module: str, plugin: str) -> bool:
    """Whether a plugin will define its options in this run: installed (its module can be
    found) and not blocked (``-p no:NAME``)."""
    from importlib.util import find_spec

    try:
        installed = find_spec(module) is not None
    except (ImportError, ValueError):  # a broken or blocked install: not there
        installed = False
    return installed and not pluginmanager.is_blocked(plugin)


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line(
        "markers",
        "tcbviz_figure(name=None, tolerance=None, style=None): the test returns a matplotlib "
        "Figure or a pyvista Plotter or mesh, checked against its baseline "
        "(name: the test's node id, made a file name)",
    )
    root = Path(config.rootpath)
    baselines = config.getoption("tcbviz_baselines") or config.getini("tcbviz_baselines")
    results = config.getoption("tcbviz_results") or config.getini("tcbviz_results")
    state = _Session(
        baselines=root / baselines,
        results=root / results,
        strict=bool(config.getoption("tcbviz_strict") or config.getini("tcbviz_strict")),
        root=root,
        accept=bool(config.getoption("tcbviz_accept") or config.getoption("tcbviz_accept_stack")),
        accept_stack=bool(config.getoption("tcbviz_accept_stack")),
        compare=not config.getoption("tcbviz_no_compare") and bool(config.getini("tcbviz_compare")),
        prune=bool(config.getoption("tcbviz_prune")),
        hash_only=bool(config.getoption("tcbviz_hash_only") or config.getini("tcbviz_hash_only")),
        mpl=bool(config.getoption("tcbviz_mpl")),
    )
    if state.mpl:
        from tcbviz.regression._mpl_compat import configure

        configure(config, state)
        from tcbviz.regression import _pyvista_compat

        _pyvista_compat.configure(config, state)
    if state.prune and not state.compare:
        raise pytest.UsageError("--tcbviz-prune needs the figures compared: drop --tcbviz-no-compare")
    config.stash[_SESSION] = state
    if not hasattr(config, "workerinput"):  # the controller, or a run without xdist
        from tcbviz.regression._report import Report

        config.pluginmanager.register(Report(state), "tcbviz-figure-report")


class FigureRegression:
    """What the ``figure_regression`` fixture returns: checks figures against their baselines.

    ``check(fig, name="damped")`` checks a figure as the test drew it (a matplotlib Figure, a
    pyvista Plotter or a pyvista mesh); ``check(rendered)`` one a client rendered itself (a
    :class:`tcbviz.regression.Rendered`); ``check_equal(a, b)`` compares two figures with
    no baseline.
    """

    def __init__(
        self, session: _Session, node: pytest.Item, cache: Any = None, *, baselines: Path | None = None
    ) -> None:
        self._session = session
        self._node = node
        self._cache = cache
        self._names: set[str] = set()
        self._folder = baselines  # a pytest-mpl test's own folder (--tcbviz-mpl)
        self.shared = False  # a pytest-mpl filename= several tests give: one baseline, on purpose
        self.accept_missing = False  # pytest-pyvista's --add_missing_images: record new ones

    @property
    def baselines(self) -> Path:
        return self._folder or self._session.baselines

    def check(
        self,
        figure: Any,
        name: str | None = None,
        *,
        tolerance: Mapping[str, float] | None = None,
        style: Any = None,
        savefig: Mapping[str, Any] | None = None,
    ) -> Any:
        """Compare a figure with its baseline.

        Parameters
        ----------
        figure : matplotlib Figure, pyvista Plotter, pyvista mesh or Rendered
            A figure drawn by the test, or one a client rendered
            (:class:`tcbviz.regression.Rendered`, with the name and tolerance of its
            :class:`~tcbviz.regression.Subject`; tcbviz's own figures come so, from
            ``tcbviz.figures.render``).
        name : str, optional
            The baseline's name for a figure drawn by the test (required then): letters,
            digits, ``.``, ``_``, ``-``; the files are ``NAME.png``, ``graphics/NAME.png``
            and ``data/NAME.json`` under the baseline folder.
        tolerance : mapping, optional
            Fields of :class:`tcbviz.regression.Tolerance` for this check.
        style : optional
            A matplotlib style for saving the figure; none by default (no style is forced
            on a project's figure).
        savefig : mapping, optional
            More keywords for ``Figure.savefig`` (pytest-mpl's ``savefig_kwargs``).

        Returns
        -------
        tcbviz.regression.FigureCheck
            When the figure passes (its ``drift`` lists image differences that were
            reported, not failed, because the rasterising stack differs from the baselines').

        Raises
        ------
        tcbviz.regression.FigureMismatch
            When it does not, or its baseline is missing (unless ``--tcbviz-accept``):
            the message gives the numbers, the stack comparison, where the results and the
            review page are, and the command that approves it.
        TypeError, ValueError
            For what is not a figure, a missing or bad name, or one name checked twice in
            one test.
        """
        __tracebackhide__ = True  # a failure shows the test's line, not the plugin's source
        from tcbviz.regression._compare import DEFAULT_TOLERANCE, check_figure
        from tcbviz.regression._rendered import Rendered

        if isinstance(figure, Rendered):
            if name is not None or style is not None:
                raise TypeError(
                    "check(rendered) takes a figure its client rendered, under its own name and "
                    "style: name= and style= are for a figure drawn by the test"
                )
            rendered = figure
            own = figure.subject.approve_with is None  # else its client re-records it
        else:
            from tcbviz.regression._user import check_name, kind_of
            from tcbviz.regression._user import rendered as user_rendered

            if name is None:
                raise TypeError(
                    "check(figure, name=...) needs the baseline's name for a figure drawn by the test"
                )
            if not self._session.compare:  # --tcbviz-no-compare: a figure, named, not rendered
                kind_of(figure)
                self._node.user_properties.append((UNCOMPARED, check_name(name)))
                return None
            rendered = user_rendered(figure, name, tolerance=tolerance, style=style, savefig=savefig)
            tolerance = None  # in the subject now
            own = True
        subject = rendered.subject
        if not self._session.compare:  # --tcbviz-no-compare: not compared
            self._node.user_properties.append((UNCOMPARED, subject.name))
            return None
        if subject.name in self._names:
            raise ValueError(
                f"figure {subject.name!r} is checked twice in this test: give each check its own name"
            )
        self._names.add(subject.name)
        if own and not self.shared:
            # one name in two folders (pytest-mpl's baseline_dir per module) is two baselines
            owner = self._session.owners.setdefault(f"{self.baselines}/{subject.name}", self._node.nodeid)
            if owner != self._node.nodeid:
                from tcbviz.regression._report import shared_name

                raise ValueError(shared_name(subject.name, owner, self._node.nodeid))
        chosen = None  # check_figure applies the subject's tolerance
        if tolerance is not None:
            from dataclasses import replace

            chosen = replace(DEFAULT_TOLERANCE, **{**dict(subject.tolerance), **dict(tolerance)})
        outcome = check_figure(
            self.baselines, rendered, chosen, strict=self._session.strict, cache=self._cache
        )
        return self._verdict(outcome, rendered, own)

    def _verdict(self, outcome: Any, rendered: Any, own: bool) -> Any:
        __tracebackhide__ = True
        from tcbviz import _stacks as stacks
        from tcbviz.regression._compare import FigureMismatch
        from tcbviz.regression._report import approve_all, file_writers, stack_approval
        from tcbviz.regression._review import record, remove_results, write_failure

        name, kind, client = rendered.subject.name, rendered.subject.kind, rendered.subject.approve_with
        if self._session.accept and (not outcome.passed or self._converts(name)):
            return self._accept(outcome, rendered)
        if self.accept_missing and outcome.missing:
            return self._accept(outcome, rendered)
        verdict = {**record(outcome), "kind": kind, "test": self._node.nodeid if own else None}
        verdict["approve_with"] = client
        verdict.update(self._where())
        self._node.user_properties.append((RECORD, verdict))
        if outcome.passed and not outcome.drift:
            remove_results(self._session.results, name)
            return outcome
        try:
            folder: Any = write_failure(self._session.results, self.baselines, outcome)
        except OSError as exc:
            folder = f"not written ({exc.filename}: {exc.strerror or exc})"
        if outcome.passed:
            return outcome
        stack = (
            f"stack differs from the baselines': {stacks.describe(outcome.stack)}"
            if outcome.stack
            else "stack: the baselines' own"
        )
        approve = approve_all(self._session, [verdict])
        if outcome.missing:
            image = self.baselines / f"{name}.png"
            earlier = (
                " (an image baseline is there, pytest-mpl's perhaps: accepting adopts it where this "
                "stack renders its pixels, and says so)"
                if image not in outcome.missing and image.is_file()
                else ""
            )
            raise FigureMismatch(
                f"figure {name!r} has no baseline ({', '.join(map(str, outcome.missing))}){earlier}; "
                f"create it with: {approve}"
            )
        writers = file_writers(outcome.stack, {kind})
        if writers:
            advice = stack_approval(self._session, [verdict], writers)
        else:
            advice = f"if the change is intended, approve it with: {approve}"
        raise FigureMismatch(
            f"figure {name!r} differs from its baseline:\n  "
            + "\n  ".join(outcome.reasons)
            + f"\n{stack}\nresults and diff: {folder}\nreview page: {self._session.results / 'index.html'}"
            + f"\n{advice}"
        )

    def _where(self) -> dict[str, Any]:
        """What a verdict records of where it was judged: the folder, whether pytest-mpl's
        marker chose it, and whether its name is a filename= several tests share."""
        return {"baselines": str(self.baselines), "mpl": self._folder is not None, "shared": self.shared}

    def _converts(self, name: str) -> bool:
        """Whether accepting in hash-only mode turns this figure's PNG baselines into hashes."""
        if not self._session.hash_only:
            return False
        from tcbviz.regression import _baseline as baseline

        entry = baseline.Baselines(self.baselines).read_manifest()["figures"].get(name)
        return not (isinstance(entry, dict) and entry.get("hash_only") is True)

    def _accept(self, outcome: Any, rendered: Any) -> Any:
        """``--tcbviz-accept``: write a failing or new figure's baselines (stack permitting)."""
        __tracebackhide__ = True
        from tcbviz import _stacks as stacks
        from tcbviz.regression import _baseline as baseline
        from tcbviz.regression._compare import FigureMismatch
        from tcbviz.regression._report import file_writers

        name, kind = rendered.subject.name, rendered.subject.kind
        writers = file_writers(outcome.stack, {kind})
        if writers and not self._session.accept_stack:
            raise FigureMismatch(
                f"figure {name!r}: --tcbviz-accept refuses, the stack that writes its files differs "
                f"from its baselines' ({stacks.describe(writers)}), and the folder would mix stacks; "
                f"approve on their stack, or re-record on this one with --tcbviz-accept-stack"
            )
        store = baseline.Baselines(self.baselines)
        note = _adopted(store, name, rendered)
        try:
            store.write(rendered, restamp=bool(writers), hash_only=self._session.hash_only)
        except OSError as exc:
            raise FigureMismatch(
                f"figure {name!r}: cannot write its baselines under {self.baselines}: "
                f"{exc.strerror or exc} ({exc.filename or self.baselines})"
            ) from None
        verdict = {
            "name": name, "kind": kind, "status": "approved", "reasons": list(outcome.reasons),
            "drift": [], "stack": {}, "numbers": [], "test": self._node.nodeid,
            "approve_with": rendered.subject.approve_with, "note": note, **self._where(),
        }  # fmt: skip
        self._node.user_properties.append((RECORD, verdict))
        return outcome

    def check_equal(
        self, test: Any, reference: Any, *, tolerance: Mapping[str, float] | None = None, style: Any = None
    ) -> Any:
        """Compare two figures with each other, no baseline (matplotlib's ``check_figures_equal``).

        Raises
        ------
        tcbviz.regression.FigureMismatch
            When a layer differs.
        """
        __tracebackhide__ = True
        from tcbviz.regression._compare import FigureMismatch
        from tcbviz.regression._equal import check_figures_equal

        verdict = check_figures_equal(test, reference, tolerance=tolerance, style=style)
        if not verdict.passed:
            raise FigureMismatch("the two figures differ:\n  " + "\n  ".join(verdict.reasons))
        return verdict


@pytest.fixture
def figure_regression(request: pytest.FixtureRequest) -> FigureRegression:
    """Compare figures with their baselines: ``figure_regression.check(name)`` for a registry
    figure, ``figure_regression.check(fig, name="damped")`` for your own."""
    return FigureRegression(request.config.stash[_SESSION], request.node, _cache_of(request.config))


def pytest_runtest_setup(item: pytest.Item) -> None:
    """Under --tcbviz-mpl, keep a pytest-mpl test's own function: pytest-mpl (installed, its
    --mpl off) wraps it in the call phase to take the figure it returns and close it."""
    if item.config.stash[_SESSION].mpl and item.get_closest_marker("mpl_image_compare") is not None:
        from tcbviz.regression._mpl_compat import ORIGINAL

        item.stash[ORIGINAL] = getattr(item, "obj", None)


@pytest.hookimpl(tryfirst=True)
def pytest_pyfunc_call(pyfuncitem: pytest.Function) -> bool | None:
    """Tests marked ``tcbviz_figure`` return a figure: call them, then check what they return.
    Under --tcbviz-mpl, so do tests marked ``mpl_image_compare``."""
    __tracebackhide__ = True
    state = pyfuncitem.config.stash[_SESSION]
    if state.mpl and pyfuncitem.get_closest_marker("mpl_image_compare") is not None:
        from tcbviz.regression import _mpl_compat as compat

        folder = state.generated or compat.baseline_folder(pyfuncitem)
        compat.run(
            pyfuncitem, FigureRegression(state, pyfuncitem, _cache_of(pyfuncitem.config), baselines=folder)
        )
        return True
    marker = pyfuncitem.get_closest_marker("tcbviz_figure")
    if marker is None:
        return None
    unknown = sorted(set(marker.kwargs) - {"name", "tolerance", "style"})
    if marker.args or unknown:
        raise TypeError(
            "tcbviz_figure takes the keywords name, tolerance and style only; got "
            + (f"positional {marker.args!r}" if marker.args else f"{unknown[0]}=")
        )
    arguments = {arg: pyfuncitem.funcargs[arg] for arg in pyfuncitem._fixtureinfo.argnames}
    figure = pyfuncitem.obj(**arguments)
    if figure is None:
        raise TypeError(f"{pyfuncitem.name} is marked tcbviz_figure but returned None: return the figure")
    name = marker.kwargs.get("name") or default_name(pyfuncitem.nodeid)
    checker = FigureRegression(pyfuncitem.config.stash[_SESSION], pyfuncitem, _cache_of(pyfuncitem.config))
    try:
        checker.check(
            figure, name, tolerance=marker.kwargs.get("tolerance"), style=marker.kwargs.get("style")
        )
    finally:
        from tcbviz.regression._user import close

        close(figure)
    return True


def _adopted(store: Any, name: str, rendered: Any) -> str:
    """What accepting does to an image baseline no manifest records (pytest-mpl's PNG of the
    same name): '' when there is none; else whether this stack renders its very pixels (it is
    adopted as the image layer) or not (re-recorded), and by how much."""
    from tcbviz.regression import _baseline as baseline
    from tcbviz.regression._images import ImageComparisonError, compare_images

    path = store.paths(name).png
    try:
        old = baseline.read_stored(store.root, path)
    except baseline.BaselineError:
        return ""
    if old is None or name in store.read_manifest()["figures"]:
        return ""
    try:
        diff = compare_images(old, rendered.files["png"])
    except ImageComparisonError as exc:
        return f"{path.name}: re-recorded, the earlier PNG cannot be compared ({exc})"
    if diff.differing == 0:
        return f"{path.name}: adopted as the image layer (this stack renders its pixels)"
    return (
        f"{path.name}: re-recorded, this stack renders it otherwise ({diff.differing} pixels differ, "
        f"RMS {diff.rms:.2f})"
    )


def default_name(nodeid: str) -> str:
    """The baseline name of a figure whose test gives none: its pytest node id, which no two
    tests of a run share, made a file name. ``tests/test_plots.py::TestA::test_damped[a/b c]``
    is ``tests.test_plots.TestA.test_damped-a_b_c``: the path's folders and the node's parts
    joined by ``.``, a parameter set after ``-``, and any other character ``_``. A name longer
    than a file name allows keeps its start and a hash of the whole id."""
    import hashlib
    import re

    from tcbviz.regression._user import MAX_NAME

    path, _, rest = nodeid.partition("::")
    parts = [*path.removesuffix(".py").split("/"), *rest.split("::")]
    name = ".".join(p for p in parts if p).replace("[", "-").replace("]", "")
    name = re.sub(r"[^A-Za-z0-9._-]", "_", name).lstrip("._-") or "figure"
    if len(name) > MAX_NAME:
        name = name[: MAX_NAME - 13] + "-" + hashlib.sha256(nodeid.encode()).hexdigest()[:12]
    return name


def _cache_of(config: pytest.Config) -> Any:
    cache = getattr(config, "cache", None)  # None under -p no:cacheprovider
    return _PytestCache(cache) if cache else None


class _PytestCache:
    """pytest's cache (``.pytest_cache``, shared by xdist workers) as a mapping."""

    def __init__(self, cache: Any) -> None:
        self._cache = cache

    def get(self, key: str, default: Any = None) -> Any:
        return self._cache.get(key, default)

    def __setitem__(self, key: str, value: Any) -> None:
        self._cache.set(key, value)
