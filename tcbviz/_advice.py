"""What a user is told to run: the one place for approve commands and set-up advice.

A message that names a command must name one that works where it is read: ``tcbviz`` when
the console script on ``PATH`` is this installation's, else the script by its path (a
virtual environment's ``.venv/bin/tcbviz``), else ``python -m tcbviz`` with this
interpreter. Advice about a software stack names the versions to install with pip, and
mentions ``bash .ci/setup`` only inside a clone of tcbviz, where that script exists.
"""

from __future__ import annotations

import os
import shlex
import shutil
import sys
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

#: The baseline folder when none is named (``tcbviz figures --out`` and the pytest plugin).
DEFAULT_BASELINES = Path("figures")

#: Stack entries that pip can install at a recorded version, by their distribution names.
_PIP_NAMES = {"numpy": "numpy", "scipy": "scipy", "matplotlib": "matplotlib", "pillow": "pillow",
              "vtk": "vtk", "pyvista": "pyvista"}  # fmt: skip


def _shown(path: Path) -> str:
    """``path`` relative to the working folder when inside it, else absolute; shell-quoted."""
    try:
        text = os.path.relpath(path)
    except ValueError:  # another drive
        text = str(path)
    if text.startswith(".."):
        text = str(path)
    return shlex.quote(text)


def tcbviz_command() -> str:
    """The command that runs this installation's tcbviz from the working folder."""
    here = Path(sys.executable).parent
    found = shutil.which("tcbviz")
    if found and Path(found).parent.absolute() == here.absolute():
        return "tcbviz"
    script = here / "tcbviz"
    if script.exists():
        return _shown(script)
    return f"{_shown(Path(sys.executable))} -m tcbviz"


def approve_command(names: Iterable[str], baselines: Path | str | None = None, *, stack: bool = False) -> str:
    """The command that approves figures ``names`` (all of them when empty) into ``baselines``;
    with ``stack``, the one that re-renders every baseline on this stack.

    The ``approve_with`` of tcbviz's own figures for the regression engine
    (:class:`tcbviz.regression.Subject`).
    """
    if stack:
        return accept_stack_command(baselines)
    out = ""
    if baselines is not None and Path(baselines).absolute() != DEFAULT_BASELINES.absolute():
        out = f" --out {_shown(Path(baselines).absolute())}"
    named = " ".join(shlex.quote(n) for n in names)
    return f"{tcbviz_command()} figures --accept{out}{(' ' + named) if named else ''}"


def pytest_accept_command(
    nodeids: Iterable[str], baselines: Path | str | None = None, *, stack: bool = False, mpl: bool = False
) -> str:
    """The pytest command that approves a project's own figures (their tests re-draw them);
    ``mpl``: pytest-mpl's tests run by tcbviz (their folders are the markers')."""
    out = _where_options(baselines, mpl)
    option = "--tcbviz-accept-stack" if stack else "--tcbviz-accept"
    named = " ".join(shlex.quote(n) for n in nodeids)
    return f"{_shown(Path(sys.executable))} -m pytest {option}{out}{(' ' + named) if named else ''}"


def pytest_prune_command(baselines: Path | str | None = None, *, mpl: bool = False) -> str:
    """The pytest command that removes a project's stale baselines (after a full, green run)."""
    return f"{_shown(Path(sys.executable))} -m pytest --tcbviz-prune{_where_options(baselines, mpl)}"


def _where_options(baselines: Path | str | None, mpl: bool) -> str:
    """The options that point a pytest run at its baselines: ``--tcbviz-mpl`` (each test's
    pytest-mpl folder), else ``--tcbviz-baselines DIR`` unless it is the default folder."""
    if mpl:
        return " --tcbviz-mpl"
    if baselines is not None and Path(baselines).absolute() != DEFAULT_BASELINES.absolute():
        return f" --tcbviz-baselines {_shown(Path(baselines).absolute())}"
    return ""


def accept_stack_command(baselines: Path | str | None = None) -> str:
    """The command that re-renders every baseline on this stack and records it."""
    out = ""
    if baselines is not None and Path(baselines).absolute() != DEFAULT_BASELINES.absolute():
        out = f" --out {_shown(Path(baselines).absolute())}"
    return f"{tcbviz_command()} figures --accept-stack{out}"


def in_tcbviz_clone() -> bool:
    """Whether the working folder is a clone of tcbviz (it has ``.ci/setup`` beside ``tcbviz/``)."""
    return Path(".ci/setup").is_file() and Path("tcbviz/__init__.py").is_file()


def stack_advice(differences: Mapping[str, tuple[Any, Any]]) -> str:
    """How to get the baselines' stack back: pip pins for what pip installs, and the clone's setup."""
    pins = [
        f"{_PIP_NAMES[key]}=={recorded}"
        for key, (recorded, _) in differences.items()
        if key in _PIP_NAMES and recorded not in (None, "not installed")
    ]
    others = [key for key in differences if key not in _PIP_NAMES]
    parts = []
    if pins:
        parts.append("pip install " + " ".join(shlex.quote(p) for p in pins))
    if others:
        parts.append(f"the baselines' {', '.join(others)} (system libraries, not pip)")
    if in_tcbviz_clone():
        parts.append("in this clone, bash .ci/setup installs the pinned stack")
    return "; ".join(parts) if parts else "install the versions the manifest records"


def missing_extra(module: str) -> str | None:
    """The pip command that installs the optional dependency ``module``, or None if not ours."""
    top = module.split(".")[0]
    extra = {"matplotlib": "plot", "PIL": "plot", "pyvista": "3d", "vtk": "3d", "vtkmodules": "3d",
             "sphinx": "docs", "docutils": "docs"}.get(top)  # fmt: skip
    if extra is None:
        return None
    return f'pip install "tcbviz[{extra}]"'
