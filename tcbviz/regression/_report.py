"""The figure regression session's report: the summary at the end of a run, the review
page, the approve commands, and stale baselines (found after a full run, pruned on request).

Part of the pytest plugin (``_plugin.py`` registers :class:`Report` in the controller); it
reads the verdicts the checks recorded in their test reports, so under pytest-xdist it
covers every worker.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from tcbviz.regression._plugin import RECORD, UNCOMPARED


def shared_name(name: str, first: str, second: str) -> str:
    return (
        f"figure {name!r} is checked by two tests, {first} and {second}: their baselines would "
        "overwrite each other; give each test's figure its own name"
    )


def _client_command(approve_with: str, names: list[str], baselines: Path, *, stack: bool = False) -> str:
    """The command a figure's client gives for re-recording ``names`` (see ``Subject.approve_with``)."""
    import importlib

    module, _, function = approve_with.partition(":")
    return getattr(importlib.import_module(module), function)(names, baselines, stack=stack)


def file_writers(differences: dict[str, Any], kinds: set[str]) -> dict[str, Any]:
    """The differences that can change baseline files of figures of ``kinds``."""
    from tcbviz._stacks import FILE_WRITERS

    keys = {k for kind in kinds for k in FILE_WRITERS.get(kind, ())}
    return {k: v for k, v in differences.items() if k in keys}


def stack_approval(state: Any, failed: list[dict[str, Any]], writers: dict[str, Any]) -> str:
    """What to do to approve ``failed`` (records) when the stack that writes the files differs."""
    from tcbviz import _advice as advice
    from tcbviz import _stacks as stacks

    return (
        f"the stack differs from the baselines' ({stacks.describe(writers)}), so approve on "
        f"their stack ({advice.stack_advice(writers)}; then {approve_all(state, failed)}), "
        f"or re-record them on this stack with: {approve_all(state, failed, stack=True)}"
    )


def _stack_line(state: Any, kinds: set[str], differences: dict[str, Any]) -> str:
    """'baselines rendered with ...; this run ...; differences: ...' for the compared entries."""
    from tcbviz import _stacks as stacks
    from tcbviz.regression import _baseline as baseline

    recorded: dict[str, set[str]] = {}
    folders = {Path(r.get("baselines") or state.baselines) for r in state.records} or {state.baselines}
    entries = [e for f in sorted(folders) for e in baseline.Baselines(f).read_manifest()["figures"].values()]
    for entry in entries:
        if entry.get("kind") in kinds and isinstance(entry.get("stack"), dict):
            for key in stacks.COMPARED:
                if key in entry["stack"]:
                    recorded.setdefault(key, set()).add(str(entry["stack"][key]))
    current = stacks.stack(with_3d="3d" in kinds)
    keys = [k for k in stacks.COMPARED if k in recorded or k in current]
    then = ", ".join(f"{k} {'/'.join(sorted(recorded[k]))}" for k in keys if k in recorded) or "(no record)"
    now = ", ".join(f"{k} {current[k]}" for k in keys if k in current)
    found = {k: tuple(v) for k, v in differences.items()}
    return f"baselines rendered with {then}; this run {now}; differences: {stacks.describe(found)}"


def _partial_run(config: pytest.Config, deselected: int) -> str:
    """Why this run is not a full one (empty when it is): tests deselected, chosen by
    keyword, marker, path or earlier failures. Conservative: an ini option that narrows
    every run (addopts = -m ...) makes every run partial."""
    option = config.option
    if deselected:
        return f"{deselected} test(s) were deselected"
    for flag, what in (("keyword", "-k"), ("markexpr", "-m"), ("deselect", "--deselect"),
                       ("ignore", "--ignore"), ("ignore_glob", "--ignore-glob"),
                       ("lf", "--lf"), ("stepwise", "--sw"), ("exitfirst", "-x")):  # fmt: skip
        if getattr(option, flag, None):
            return f"the run was narrowed ({what})"
    if config.args_source == pytest.Config.ArgsSource.ARGS:
        root = Path(config.rootpath).resolve()
        paths = {root / p for p in config.getini("testpaths")} or {root}
        given = {(Path(config.invocation_params.dir) / a).resolve() for a in config.args}
        if not given <= ({root} | {p.resolve() for p in paths}) or "::" in " ".join(config.args):
            return "the run was given tests or paths narrower than the project's"
    return ""


def approve_all(state: Any, failed: list[dict[str, Any]], *, stack: bool = False) -> str:
    """The commands that approve the figures of records ``failed``: pytest's for figures that
    tests draw (they re-draw them), and each client's own for the figures it rendered."""
    from tcbviz._advice import pytest_accept_command

    clients: dict[str, list[str]] = {}
    for r in failed:
        if r.get("approve_with"):
            clients.setdefault(r["approve_with"], []).append(r["name"])
    tests = list(dict.fromkeys(r["test"] for r in failed if r.get("test") and not r.get("approve_with")))
    commands = [_client_command(c, names, state.baselines, stack=stack) for c, names in clients.items()]
    if tests:
        mpl = any(r.get("mpl") for r in failed)
        commands.append(pytest_accept_command(tests, state.baselines, stack=stack, mpl=mpl))
    return " and ".join(commands)


def _summary(state: Any) -> tuple[list[dict[str, Any]], list[str], dict[str, Any], set[str]]:
    failed = [r for r in state.records if r["status"] == "failed"]
    drifted = [r["name"] for r in state.records if r["status"] == "drift"]
    differences: dict[str, Any] = {}
    for r in state.records:
        differences.update(r["stack"])
    kinds = {r.get("kind") or "2d" for r in state.records}
    return failed, drifted, differences, kinds


class Report:
    """The session's verdicts, gathered from test reports (local or from xdist workers)."""

    def __init__(self, state: Any) -> None:
        self.state = state
        self.deselected = 0
        self.not_green = {"failed": 0, "skipped": 0}  # tests that did not pass (any phase)
        self.stale: list[str] = []
        self.stale_note = ""  # why stale baselines were not looked for, or not removed

    def pytest_deselected(self, items: list[Any]) -> None:
        self.deselected += len(items)

    @pytest.hookimpl(tryfirst=True)
    def pytest_runtest_logreport(self, report: pytest.TestReport) -> None:
        if report.failed:
            self.not_green["failed"] += 1
        elif report.skipped:
            self.not_green["skipped"] += 1
        if report.when != "call":
            return
        for key, value in report.user_properties:
            if key == UNCOMPARED:
                self.state.not_compared += 1
            if key != RECORD:
                continue
            self.state.records.append(value)
            test = value.get("test")
            if test is None or value.get("shared"):
                continue
            key = f"{value.get('baselines') or self.state.baselines}/{value['name']}"
            owner = self.state.owners.setdefault(key, test)
            if owner != test:  # two tests (on two xdist workers) share one name: fail the second
                report.outcome = "failed"
                report.longrepr = shared_name(value["name"], owner, test)

    def pytest_sessionfinish(self, session: pytest.Session, exitstatus: int) -> None:
        state = self.state
        self._stale(session.config)
        if not state.records:
            return
        from tcbviz.regression._review import remove_results, write_review

        failed, drifted, differences, kinds = _summary(state)
        for r in state.records:
            if r["status"] in ("passed", "approved"):
                remove_results(state.results, r["name"])
        writers = file_writers(differences, kinds)
        approve = (
            "To approve: " + stack_approval(state, failed, writers) + "."
            if writers
            else f"To approve (rewrites only the failing baselines): {approve_all(state, failed)}"
        )
        try:
            write_review(
                state.results,
                state.baselines,
                [r["name"] for r in failed] + drifted,
                _stack_line(state, kinds, differences),
                approve,
            )
        except OSError as exc:
            state.review_error = f"review page not written: {exc.filename}: {exc.strerror or exc}"
        if state.summaries:
            from tcbviz.regression._mpl_compat import write_summary

            try:
                state.summary_path = write_summary(state)
            except OSError as exc:
                state.review_error += f" results.json not written: {exc.filename}: {exc.strerror or exc}"

    def _stale(self, config: pytest.Config) -> None:
        """The baselines of figures drawn by tests that no test checked in this run, when the
        run was a full one (every test collected and none deselected); removed with
        --tcbviz-prune when, besides, every test passed."""
        state = self.state
        if not state.compare or not state.records:
            return
        from tcbviz.regression._baseline import Baselines

        stores: dict[Path, set[str]] = {}  # each folder this run checked in (pytest-mpl's: several)
        for r in state.records:
            stores.setdefault(Path(r.get("baselines") or state.baselines), set()).add(r["name"])
        stale = []
        for folder, checked in stores.items():
            entries = Baselines(folder).read_manifest()["figures"]
            stale += [
                (folder, n)
                for n, e in sorted(entries.items())
                if e.get("source") == "user figure" and n not in checked
            ]
        partial = _partial_run(config, self.deselected)
        if partial:
            if state.prune:
                self.stale_note = (
                    f"--tcbviz-prune removed nothing: {partial}, so no baseline can be called stale"
                )
            return
        self.stale = [n for _, n in stale]
        if not (state.prune and stale):
            return
        failed, skipped = self.not_green["failed"], self.not_green["skipped"]
        if failed or skipped:
            self.stale_note = (
                f"--tcbviz-prune removed nothing: {failed} test report(s) failed and {skipped} skipped, "
                "and a test that did not run to its check may own one of them"
            )
            return
        for folder, name in stale:
            Baselines(folder).remove(name)
        self.stale_note = f"removed (--tcbviz-prune): {len(stale)} stale baseline(s): {', '.join(self.stale)}"
        self.stale = []

    def _verdicts(self, write: Any, failed: list[dict[str, Any]], drifted: list[str]) -> None:
        """How many figures were checked where, how many failed or drifted, and the drift."""
        state = self.state
        checked = len(state.records)
        folders = (
            sorted({str(r.get("baselines")) for r in state.records}) if state.mpl else [str(state.baselines)]
        )
        drift = (
            f", {len(drifted)} with image drift reported, not failed (the stack differs)" if drifted else ""
        )
        write(
            f"{checked} figure{'s' * (checked != 1)} checked against {', '.join(folders)}, "
            f"{len(failed)} failed{drift}"
        )
        for r in state.records:
            for line in r["drift"]:
                write(f"  drift  {r['name']}: {line}")
        if state.review_error:
            write(state.review_error)
        elif failed or drifted:
            write(f"review page: {state.results / 'index.html'}")
        if state.summary_path is not None:
            write(f"a JSON report of every figure (--mpl-generate-summary=json): {state.summary_path}")

    def _approved(self, write: Any) -> None:
        """What --tcbviz-accept wrote, and what it did to image baselines it found unrecorded."""
        records = [r for r in self.state.records if r["status"] == "approved"]
        for r in records:
            if r.get("note"):
                write(f"  {r['note']}")
        if records:
            plural = "s" * (len(records) != 1)
            names = ", ".join(r["name"] for r in records)
            write(f"approved (--tcbviz-accept): {len(records)} figure{plural} written: {names}")

    def _leftovers(self, write: Any) -> None:
        """Baseline files no figure owns, and stale baselines (after a full run)."""
        from tcbviz.regression._baseline import Baselines

        state = self.state
        for orphan in Baselines(state.baselines).orphans({r["name"] for r in state.records}):
            write(f"baseline without a figure: {orphan}")
        if self.stale:
            from tcbviz._advice import pytest_prune_command

            write(
                f"stale baselines (no test checked them in this full run): {', '.join(self.stale)}; "
                f"remove them with: {pytest_prune_command(state.baselines, mpl=state.mpl)}"
            )

    def pytest_terminal_summary(self, terminalreporter: Any, exitstatus: int, config: pytest.Config) -> None:
        state = self.state
        write = terminalreporter.write_line
        if state.not_compared:
            terminalreporter.section("tcbviz figure regression")
            plural = "s" * (state.not_compared != 1)
            write(f"{state.not_compared} figure{plural} drawn and not compared (--tcbviz-no-compare)")
        if not state.records:
            return
        failed, drifted, differences, kinds = _summary(state)
        terminalreporter.section("tcbviz figure regression")
        write(_stack_line(state, kinds, differences))
        self._verdicts(write, failed, drifted)
        writers = file_writers(differences, kinds)
        if failed and writers:
            write("approve: " + stack_approval(state, failed, writers))
        elif failed:
            write(f"approve the changes (only these baselines are rewritten): {approve_all(state, failed)}")
        self._approved(write)
        self._leftovers(write)
        if self.stale_note:
            write(self.stale_note)
