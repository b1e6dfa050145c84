"""The ``tcbviz`` command line: one module per command (``_figures``: list and figures;
``_plot``, ``_export``, ``_vectors``, ``_identify``), the curve options of plot and export
defined once (``_curve``), and what every command shares (``_common``: argument types, the one
``tcbviz: error:`` line, safe outputs).

Exit codes: 0 success, 1 a figure or file failed, 2 bad usage (as argparse gives).
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
from collections.abc import Sequence
from typing import Any

from tcbviz import __version__
from tcbviz.cli._common import _error
from tcbviz.cli._export import _export, add_export
from tcbviz.cli._figures import _figures, _list, add_figures, add_list
from tcbviz.cli._identify import _identify, add_identify
from tcbviz.cli._plot import _plot, add_plot
from tcbviz.cli._vectors import _vectors, add_vectors

__all__ = ["build_parser", "main"]


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``tcbviz`` (also documented in the docs from this function)."""
    parser = argparse.ArgumentParser(
        prog="tcbviz",
        description="Kochanek–Bartels (TCB) splines: regenerate the reconstructions of the note's "
        "figures (and the figures it lacks), plot your own keys.",
    )
    parser.add_argument("--version", action="version", version=f"tcbviz {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    for add in (add_list, add_figures, add_plot, add_vectors, add_export, add_identify):
        add(commands)
    return parser


def _terminate(signum: int, frame: Any) -> None:
    """Turn SIGTERM into an exception so that atomic writes clean up their temporary files."""
    raise SystemExit(128 + signum)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code (0 ok, 1 failure, 2 usage)."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse: --help and --version exit 0, usage errors 2
        return int(exc.code or 0)
    previous = signal.signal(signal.SIGTERM, _terminate)
    try:
        commands = {
            "list": _list,
            "figures": _figures,
            "plot": _plot,
            "vectors": _vectors,
            "identify": _identify,
            "export": _export,
        }
        return commands[args.command](args)
    except ModuleNotFoundError as exc:  # an optional dependency of a base install
        from tcbviz._advice import missing_extra

        install = missing_extra(exc.name or "")
        if install is None:
            raise
        _error(f"tcbviz {args.command} needs {exc.name}, an optional dependency: {install}", sys.stderr)
        return 1
    except KeyboardInterrupt:
        _error("interrupted; every file already written is whole", sys.stderr)
        return 130
    except BrokenPipeError:  # `tcbviz list | head`: the reader left; stop quietly
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
    finally:
        signal.signal(signal.SIGTERM, previous)
