"""pytest plugin for figure regression tests (registered through the ``pytest11`` entry point).

Provides the ``figure_regression`` fixture, the ``figures`` marker, two ini options
(``tcbviz_baselines``, ``tcbviz_results``), and at the end of a session an offline review
page for every figure that failed, plus a report of baselines no figure owns.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pytest

__all__ = ["FigureRegression"]


@dataclass
class _Session:
    baselines: Path
    results: Path
    checked: list[str] = field(default_factory=list)
    failed: list[Any] = field(default_factory=list)


_SESSION = pytest.StashKey[_Session]()


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addini(
        "tcbviz_baselines", "folder of the committed figure baselines", type="string", default="figures"
    )
    parser.addini(
        "tcbviz_results",
        "folder for failed figures' results and the review page",
        type="string",
        default=".tcbviz-results",
    )


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line(
        "markers", "figures: a figure regression check (re-render, compare data and image)"
    )
    root = Path(config.rootpath)
    config.stash[_SESSION] = _Session(
        baselines=root / config.getini("tcbviz_baselines"),
        results=root / config.getini("tcbviz_results"),
    )


class FigureRegression:
    """Checks registry figures against their baselines; what the fixture returns."""

    def __init__(self, session: _Session) -> None:
        self._session = session

    @property
    def baselines(self) -> Path:
        return self._session.baselines

    def check(self, name: str) -> Any:
        """Re-render figure ``name`` and compare it with its baseline.

        Returns
        -------
        tcbviz.compare.FigureCheck
            When the figure passes.

        Raises
        ------
        tcbviz.compare.FigureMismatch
            When it does not, or when its baseline is missing: the message gives the numbers,
            where the results and the review page are, and the command that approves it.
        """
        from tcbviz.compare import FigureMismatch, check_figure
        from tcbviz.figures import get, render
        from tcbviz.review import write_failure

        spec = get(name)
        outcome = check_figure(self.baselines, render(spec, graphics=False))
        self._session.checked.append(name)
        if outcome.passed:
            return outcome
        self._session.failed.append(outcome)
        folder = write_failure(self._session.results, self.baselines, outcome)
        if outcome.missing:
            raise FigureMismatch(
                f"figure {name!r} has no baseline ({', '.join(map(str, outcome.missing))}); "
                f"create it with: tcbviz figures --accept {name}"
            )
        raise FigureMismatch(
            f"figure {name!r} differs from its baseline:\n  "
            + "\n  ".join(outcome.reasons)
            + f"\nresults and diff: {folder}\nreview page: {self._session.results / 'index.html'}"
            + f"\nif the change is intended, approve it with: tcbviz figures --accept {name}"
        )


@pytest.fixture
def figure_regression(request: pytest.FixtureRequest) -> FigureRegression:
    """Compare registry figures with the committed baselines: ``figure_regression.check(name)``."""
    return FigureRegression(request.config.stash[_SESSION])


def pytest_sessionfinish(session: pytest.Session, exitstatus: int) -> None:
    state = session.config.stash.get(_SESSION, None)
    if state is not None and state.failed:
        from tcbviz.review import write_review

        write_review(state.results, state.baselines, state.failed)


def pytest_terminal_summary(terminalreporter: Any, exitstatus: int, config: pytest.Config) -> None:
    state = config.stash.get(_SESSION, None)
    if state is None or not state.checked:
        return
    write = terminalreporter.write_line
    terminalreporter.section("tcbviz figure regression")
    write(f"{len(state.checked)} figures checked against {state.baselines}, {len(state.failed)} failed")
    if state.failed:
        names = " ".join(outcome.name for outcome in state.failed)
        write(f"review page: {state.results / 'index.html'}")
        write(f"approve the changes (only these baselines are rewritten): tcbviz figures --accept {names}")
    from tcbviz.baseline import orphans

    for orphan in orphans(state.baselines):
        write(f"baseline without a figure: {orphan}")
