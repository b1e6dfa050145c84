"""pytest plugin for figure regression tests (registered through the ``pytest11`` entry point).

Provides the ``figure_regression`` fixture, the ``figures`` marker, the ``--tcbviz-strict``
option and three ini options (``tcbviz_baselines``, ``tcbviz_results``, ``tcbviz_strict``).
At the end of a session it prints a summary that compares the running software stack with
the baselines', writes an offline review page for every figure that failed or whose image
drifted, retires the results of figures that now pass, and reports baselines no figure owns.

Under pytest-xdist every worker records each verdict in its test report
(``user_properties``); the controller merges them, so the summary and the review page
cover the whole run.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pytest

from tcbviz.advice import DEFAULT_BASELINES

__all__ = ["FigureRegression"]

_RECORD = "tcbviz_figure"


@dataclass
class _Session:
    baselines: Path
    results: Path
    strict: bool
    root: Path
    records: list[dict[str, Any]] = field(default_factory=list)


_SESSION = pytest.StashKey[_Session]()


def pytest_addoption(parser: pytest.Parser) -> None:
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
        "tcbviz_strict",
        "fail on the full-image layer even when the rasterising stack differs from the baselines'",
        type="bool",
        default=False,
    )
    parser.getgroup("tcbviz").addoption(
        "--tcbviz-strict",
        action="store_true",
        default=False,
        help="fail figure checks on full-image drift even when matplotlib, FreeType, VTK or "
        "the OpenGL renderer differ from the baselines' (default: report it)",
    )


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line(
        "markers", "figures: a figure regression check (re-render, compare data and image)"
    )
    root = Path(config.rootpath)
    state = _Session(
        baselines=root / config.getini("tcbviz_baselines"),
        results=root / config.getini("tcbviz_results"),
        strict=bool(config.getoption("tcbviz_strict") or config.getini("tcbviz_strict")),
        root=root,
    )
    config.stash[_SESSION] = state
    if not hasattr(config, "workerinput"):  # the controller, or a run without xdist
        config.pluginmanager.register(_Report(state), "tcbviz-figure-report")


def _approve_command(state: _Session, names: list[str]) -> str:
    """The command that approves ``names``, as it runs here, with ``--out`` when needed."""
    from tcbviz.advice import approve_command

    return approve_command(names, state.baselines)


def _file_writers(differences: dict[str, Any], kinds: set[str]) -> dict[str, Any]:
    """The differences that can change baseline files of figures of ``kinds``."""
    from tcbviz.stacks import FILE_WRITERS

    keys = {k for kind in kinds for k in FILE_WRITERS.get(kind, ())}
    return {k: v for k, v in differences.items() if k in keys}


def _stack_approval(state: _Session, names: list[str], writers: dict[str, Any]) -> str:
    """What to do to approve when the stack that writes the files differs from the baselines'."""
    from tcbviz import advice, stacks

    return (
        f"the stack differs from the baselines' ({stacks.describe(writers)}), so approve on "
        f"their stack ({advice.stack_advice(writers)}; then {_approve_command(state, names)}), "
        f"or re-render every baseline on this stack with: {advice.accept_stack_command(state.baselines)}"
    )


def _stack_line(state: _Session, kinds: set[str], differences: dict[str, Any]) -> str:
    """'baselines rendered with ...; this run ...; differences: ...' for the compared entries."""
    from tcbviz import baseline, stacks
    from tcbviz.figures import REGISTRY

    recorded: dict[str, set[str]] = {}
    for name, entry in baseline.read_manifest(state.baselines)["figures"].items():
        if name in REGISTRY and REGISTRY[name].kind in kinds and isinstance(entry.get("stack"), dict):
            for key in stacks.COMPARED:
                if key in entry["stack"]:
                    recorded.setdefault(key, set()).add(str(entry["stack"][key]))
    current = stacks.stack(with_3d="3d" in kinds)
    keys = [k for k in stacks.COMPARED if k in recorded or k in current]
    then = ", ".join(f"{k} {'/'.join(sorted(recorded[k]))}" for k in keys if k in recorded) or "(no record)"
    now = ", ".join(f"{k} {current[k]}" for k in keys if k in current)
    found = {k: tuple(v) for k, v in differences.items()}
    return f"baselines rendered with {then}; this run {now}; differences: {stacks.describe(found)}"


class FigureRegression:
    """Checks registry figures against their baselines; what the fixture returns."""

    def __init__(self, session: _Session, node: pytest.Item, cache: Any = None) -> None:
        self._session = session
        self._node = node
        self._cache = cache

    @property
    def baselines(self) -> Path:
        return self._session.baselines

    def check(self, name: str) -> Any:
        """Re-render figure ``name`` and compare it with its baseline.

        Returns
        -------
        tcbviz.compare.FigureCheck
            When the figure passes (its ``drift`` lists image differences that were
            reported, not failed, because the rasterising stack differs from the baselines').

        Raises
        ------
        tcbviz.compare.FigureMismatch
            When it does not, or when its baseline is missing or unreadable: the message
            gives the numbers, the stack comparison, where the results and the review page
            are, and the command that approves it.
        """
        __tracebackhide__ = True  # a failure shows the test's line, not the plugin's source
        from tcbviz import stacks
        from tcbviz.compare import FigureMismatch, check_figure
        from tcbviz.figures import get, render
        from tcbviz.review import record, remove_results, write_failure

        spec = get(name)
        outcome = check_figure(
            self.baselines, render(spec, graphics=False), strict=self._session.strict, cache=self._cache
        )
        verdict = record(outcome)
        self._node.user_properties.append((_RECORD, verdict))
        if outcome.passed and not outcome.drift:
            remove_results(self._session.results, name)
            return outcome
        folder = write_failure(self._session.results, self.baselines, outcome)
        if outcome.passed:
            return outcome
        stack = (
            f"stack differs from the baselines': {stacks.describe(outcome.stack)}"
            if outcome.stack
            else "stack: the baselines' own"
        )
        if outcome.missing:
            raise FigureMismatch(
                f"figure {name!r} has no baseline ({', '.join(map(str, outcome.missing))}); "
                f"create it with: {_approve_command(self._session, [name])}"
            )
        writers = _file_writers(outcome.stack, {spec.kind})
        advice = (
            _stack_approval(self._session, [name], writers)
            if writers
            else f"if the change is intended, approve it with: {_approve_command(self._session, [name])}"
        )
        raise FigureMismatch(
            f"figure {name!r} differs from its baseline:\n  "
            + "\n  ".join(outcome.reasons)
            + f"\n{stack}\nresults and diff: {folder}\nreview page: {self._session.results / 'index.html'}"
            + f"\n{advice}"
        )


@pytest.fixture
def figure_regression(request: pytest.FixtureRequest) -> FigureRegression:
    """Compare registry figures with the committed baselines: ``figure_regression.check(name)``."""
    cache = getattr(request.config, "cache", None)  # None under -p no:cacheprovider
    return FigureRegression(
        request.config.stash[_SESSION], request.node, _PytestCache(cache) if cache else None
    )


class _PytestCache:
    """pytest's cache (``.pytest_cache``, shared by xdist workers) as a mapping."""

    def __init__(self, cache: Any) -> None:
        self._cache = cache

    def get(self, key: str, default: Any = None) -> Any:
        return self._cache.get(key, default)

    def __setitem__(self, key: str, value: Any) -> None:
        self._cache.set(key, value)


def _summary(state: _Session) -> tuple[list[str], list[str], dict[str, Any], set[str]]:
    from tcbviz.figures import REGISTRY

    failed = [r["name"] for r in state.records if r["status"] == "failed"]
    drifted = [r["name"] for r in state.records if r["status"] == "drift"]
    differences: dict[str, Any] = {}
    for r in state.records:
        differences.update(r["stack"])
    kinds = {REGISTRY[r["name"]].kind for r in state.records if r["name"] in REGISTRY}
    return failed, drifted, differences, kinds


class _Report:
    """The session's verdicts, gathered from test reports (local or from xdist workers)."""

    def __init__(self, state: _Session) -> None:
        self.state = state

    def pytest_runtest_logreport(self, report: pytest.TestReport) -> None:
        if report.when == "call":
            self.state.records.extend(value for key, value in report.user_properties if key == _RECORD)

    def pytest_sessionfinish(self, session: pytest.Session, exitstatus: int) -> None:
        state = self.state
        if not state.records:
            return
        from tcbviz.review import remove_results, write_review

        failed, drifted, differences, kinds = _summary(state)
        for r in state.records:
            if r["status"] == "passed":
                remove_results(state.results, r["name"])
        writers = _file_writers(differences, kinds)
        approve = (
            "To approve: " + _stack_approval(state, failed, writers) + "."
            if writers
            else f"To approve (rewrites only the failing baselines): {_approve_command(state, failed)}"
        )
        write_review(
            state.results, state.baselines, failed + drifted, _stack_line(state, kinds, differences), approve
        )

    def pytest_terminal_summary(self, terminalreporter: Any, exitstatus: int, config: pytest.Config) -> None:
        state = self.state
        if not state.records:
            return
        failed, drifted, differences, kinds = _summary(state)
        write = terminalreporter.write_line
        terminalreporter.section("tcbviz figure regression")
        write(_stack_line(state, kinds, differences))
        checked = len(state.records)
        write(
            f"{checked} figure{'s' * (checked != 1)} checked against {state.baselines}, {len(failed)} failed"
            + (
                f", {len(drifted)} with image drift reported, not failed (the stack differs)"
                if drifted
                else ""
            )
        )
        for r in state.records:
            for line in r["drift"]:
                write(f"  drift  {r['name']}: {line}")
        if failed or drifted:
            write(f"review page: {state.results / 'index.html'}")
        writers = _file_writers(differences, kinds)
        if failed and writers:
            write("approve: " + _stack_approval(state, failed, writers))
        elif failed:
            write(
                f"approve the changes (only these baselines are rewritten): {_approve_command(state, failed)}"
            )
        from tcbviz.baseline import orphans

        for orphan in orphans(state.baselines):
            write(f"baseline without a figure: {orphan}")
