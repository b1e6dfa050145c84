"""``tcbviz list`` and ``tcbviz figures``: the registry listed, and its figures rendered into
their baselines (in parallel, atomically, only what changed; ``--accept`` and
``--accept-stack``)."""

from __future__ import annotations

import argparse
import multiprocessing
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Any

from tcbviz._advice import DEFAULT_BASELINES
from tcbviz.cli._common import _error, _os_error, _positive
from tcbviz.rendering._mpl import FORMATS as _RENDER_FORMATS

FORMATS = tuple(_RENDER_FORMATS)


def add_list(commands: Any) -> None:
    commands.add_parser(
        "list",
        help="list every figure: name, part of the note, caption",
        description="List every figure with its name, the part of the note it shows and its caption.",
    )


def add_figures(commands: Any) -> None:
    figures = commands.add_parser(
        "figures",
        help="regenerate figures into figures/ (or DIR)",
        description="Regenerate all figures, or those named, with their regression layers "
        "(graphics/NAME.png, data/NAME.json) and MANIFEST.json. Files are written atomically "
        "and only when their bytes change.",
    )
    figures.add_argument("names", nargs="*", metavar="NAME", help="figures to make (default: all)")
    figures.add_argument(
        "--out",
        type=Path,
        default=DEFAULT_BASELINES,
        metavar="DIR",
        help=f"output folder (default: {DEFAULT_BASELINES})",
    )
    figures.add_argument(
        "--format",
        dest="formats",
        action="append",
        choices=FORMATS,
        metavar="FORMAT",
        help="png (always made), svg or pdf; repeat for several",
    )
    figures.add_argument(
        "--jobs",
        "-j",
        type=_positive,
        default=min(2, os.cpu_count() or 1),
        metavar="N",
        help="figures rendered in parallel (default: 2 or cores)",
    )
    figures.add_argument(
        "--accept",
        action="store_true",
        help="write only the figures whose regression check fails or that have "
        "no baseline yet; leave every other baseline as it is",
    )
    figures.add_argument(
        "--accept-stack",
        action="store_true",
        help="re-render every baseline on this software stack and record it, when the "
        "baselines were rendered with another (matplotlib, FreeType, VTK, ...); --accept "
        "refuses then, so that the baselines never mix stacks",
    )
    figures.add_argument("--quiet", "-q", action="store_true", help="print only the summary")


def _list(args: argparse.Namespace) -> int:
    from tcbviz.figures import REGISTRY

    width = max(map(len, REGISTRY))
    for spec in REGISTRY.values():
        print(f"{spec.name:<{width}}  [{spec.kind}] {spec.source}")
        print(f"{'':<{width}}  {spec.caption}")
    return 0


def _render_job(name: str, formats: tuple[str, ...]) -> Any:
    from tcbviz.figures import REGISTRY, render

    return render(REGISTRY[name], formats)


class _Progress:
    """One status line on a terminal; nothing when not a terminal or when quiet."""

    def __init__(self, total: int, quiet: bool) -> None:
        self.total, self.done = total, 0
        self.live = sys.stderr.isatty() and not quiet

    def step(self, name: str) -> None:
        self.done += 1
        if self.live:
            sys.stderr.write(f"\r\033[K[{self.done:>2}/{self.total}] {name}")
            sys.stderr.flush()

    def close(self) -> None:
        if self.live:
            sys.stderr.write("\r\033[K")
            sys.stderr.flush()


def _figures(args: argparse.Namespace) -> int:
    try:
        return _figures_into(args)
    except OSError as exc:  # read-only, full, a file where a folder should be, ...
        _error(_os_error(exc, args.out), sys.stderr)
        return 1


def _figures_into(args: argparse.Namespace) -> int:
    from tcbviz.figures import UnknownFigureError, select

    try:
        specs = select(args.names)
    except UnknownFigureError as exc:
        _error(str(exc), sys.stderr)
        return 2
    refused = _refuse_accept(args, specs)
    if refused is not None:
        return refused
    formats = tuple(dict.fromkeys(["png", *(args.formats or [])]))
    started = time.perf_counter()
    # 3-D figures take longest: start them first so the 2-D ones fill the other workers
    order = sorted(specs, key=lambda s: s.kind != "3d")
    progress = _Progress(len(order), args.quiet)
    counts = {"new": 0, "changed": 0, "unchanged": 0, "kept": 0}
    jobs = min(args.jobs, len(order)) or 1
    failures = _render_all(order, formats, jobs, lambda result: _store(args, result, progress, counts))
    progress.close()
    _report_failures(failures)
    elapsed = time.perf_counter() - started
    parts = [f"{counts[k]} {k}" for k in ("new", "changed", "unchanged") if counts[k]]
    if args.accept:
        parts.append(f"{counts['kept']} kept (pass their regression check)")
    if failures:
        parts.append(f"{len(failures)} failed")
    print(
        f"tcbviz: {len(order)} figure{'s' * (len(order) != 1)} in {elapsed:.1f} s with "
        f"{jobs} job{'s' * (jobs != 1)} into {args.out}/: {', '.join(parts)}"
    )
    return 1 if failures else 0


def _refuse_accept(args: argparse.Namespace, specs: list[Any]) -> int | None:
    """The exit code when ``--accept``/``--accept-stack`` must not run as asked, else None."""
    if args.accept_stack and args.names:
        _error("--accept-stack re-renders every baseline; name no figures", sys.stderr)
        return 2
    if args.accept and not args.accept_stack:
        refusal = _stack_refusal(args.out, specs)
        if refusal:
            _error(refusal, sys.stderr)
            return 1
    return None


def _store(args: argparse.Namespace, result: Any, progress: _Progress, counts: dict[str, int]) -> None:
    """Write one rendered figure's baselines (with ``--accept``, only if it fails its check)."""
    from tcbviz.regression import _baseline as baseline
    from tcbviz.regression._compare import check_figure

    if args.accept and check_figure(args.out, result).passed:  # leave passing baselines alone
        counts["kept"] += 1
        # but make the other formats asked for (not baselines: no manifest entry)
        for path, state in baseline.Baselines(args.out).write_formats(result).items():
            if state != "unchanged" and not args.quiet:
                progress.close()
                print(f"{state:>9}  {path}")
        progress.step(result.subject.name)
        return
    statuses = baseline.Baselines(args.out).write(result, restamp=args.accept_stack)
    # a figure is new if its PNG is, changed if any of its files is
    status = max(statuses.values(), key=("unchanged", "changed", "new").index)
    counts[status] += 1
    if status != "unchanged" and not args.quiet:
        touched = [str(path) for path, state in statuses.items() if state != "unchanged"]
        progress.close()
        print(f"{status:>9}  {', '.join(touched)}")
    progress.step(result.subject.name)


def _render_all(
    order: list[Any], formats: tuple[str, ...], jobs: int, finish: Any
) -> list[tuple[str, Exception]]:
    """Render every figure (in ``jobs`` processes) and ``finish`` each; the figures that
    failed, with why. An output that cannot be written stops the run (OSError)."""
    failures: list[tuple[str, Exception]] = []

    def done(name: str, get: Any) -> None:
        try:
            finish(get())
        except OSError:  # the output cannot be written: no use going on
            raise
        except Exception as exc:  # report and go on with the other figures
            failures.append((name, exc))

    if jobs == 1:
        for spec in order:
            done(spec.name, lambda spec=spec: _render_job(spec.name, formats))
        return failures
    context = multiprocessing.get_context(_start_method())
    with ProcessPoolExecutor(jobs, mp_context=context) as pool:
        futures = {pool.submit(_render_job, s.name, formats): s.name for s in order}
        try:
            for future in as_completed(futures):
                done(futures[future], future.result)
        except BaseException:
            for future in futures:
                future.cancel()
            raise
    return failures


def _report_failures(failures: list[tuple[str, Exception]]) -> None:
    from tcbviz._advice import missing_extra

    for name, exc in failures:
        install = missing_extra(exc.name or "") if isinstance(exc, ModuleNotFoundError) else None
        if install:
            _error(f"figure {name!r} needs {exc.name}, an optional dependency: {install}", sys.stderr)
        else:
            _error(f"figure {name!r} failed: {type(exc).__name__}: {exc}", sys.stderr)


def _stack_refusal(root: Path, specs: list[Any]) -> str:
    """Why ``--accept`` must not write here, or "" when no package that writes the files differs.

    Only a difference that can change the bytes of the files it would rewrite refuses
    (:data:`tcbviz._stacks.FILE_WRITERS`): another numpy or scipy changes no baseline file.
    """
    from tcbviz import _advice as advice
    from tcbviz import _stacks as stacks
    from tcbviz.regression import _baseline as baseline

    found: dict[str, tuple[Any, Any]] = {}
    for spec in specs:
        recorded = baseline.Baselines(root).figure_stack(spec.name)
        if recorded:
            current = stacks.for_kind(spec.kind)
            found.update(stacks.differences(recorded, current, stacks.FILE_WRITERS[spec.kind]))
    if not found:
        return ""
    return (
        f"refusing to --accept: the baselines in {root}/ were rendered with another software "
        f"stack ({stacks.describe(found)}); approving here would mix stacks. Get the baselines' "
        f"stack ({advice.stack_advice(found)}) and approve there, or re-render every baseline "
        f"on this stack with: {advice.accept_stack_command(root)}"
    )


def _start_method() -> str:
    """How to start the render workers: fork where it is safe and fast, else forkserver.

    A fork copies the calling thread only; in a process that runs others (a test runner's
    HTTP server, a browser driver) the copy may hold locks that no thread of it will ever
    release, which Python's documentation warns of. There a clean server process is used.
    """
    import threading

    if sys.platform != "linux":
        return "spawn"
    return "fork" if threading.active_count() == 1 else "forkserver"
