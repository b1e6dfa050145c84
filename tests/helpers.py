"""Shared test helpers: where the repository's files are, and baselines with a stack of choice.

A test that depends on which software stack rendered the baselines fakes that stack in a
copy of the manifest, instead of depending on what this machine has installed: the copy
records the running stack (so it is "the baselines' own"), with ``overrides`` on top (so
it is another, in exactly the entries named).
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path
from typing import Any

from tcbviz.stacks import for_kind

ROOT = Path(__file__).resolve().parent.parent
FIGURES = ROOT / "figures"


def copy_baselines(target: Path, kinds: tuple[str, ...] = ("2d", "3d"), **overrides: Any) -> Path:
    """Copy the committed baselines to ``target`` with the running stack recorded in the manifest.

    ``overrides`` (e.g. ``matplotlib="3.10.9"``) replace entries of the recorded stack of the
    figures of ``kinds``, faking baselines rendered on another stack.
    """
    if not target.exists():
        shutil.copytree(FIGURES, target)
    restamp(target, kinds, **overrides)
    return target


def restamp(root: Path, kinds: tuple[str, ...] = ("2d", "3d"), **overrides: Any) -> None:
    """Record the running stack (with ``overrides`` for ``kinds``) for every figure under ``root``."""
    manifest = json.loads((root / "MANIFEST.json").read_text())
    for entry in manifest["figures"].values():
        entry["stack"] = for_kind(entry["kind"])
        if entry["kind"] in kinds:
            entry["stack"].update(overrides)
    (root / "MANIFEST.json").write_text(json.dumps(manifest, indent=1) + "\n")
