"""The package's layout: the README's "What is where" names every module, and every name of
the old flat layout still imports, as the module (or the functions) it moved to."""

from __future__ import annotations

import ast
import importlib
import re

import pytest
from helpers import ROOT

PACKAGE = ROOT / "tcbviz"


def _flat_modules() -> dict[str, ast.Module]:
    return {p.stem: ast.parse(p.read_text()) for p in sorted(PACKAGE.glob("*.py"))}


def _moved() -> list[str]:
    """The flat modules whose docstring says "Moved": the old layout's names."""
    return [
        name for name, tree in _flat_modules().items() if (ast.get_docstring(tree) or "").startswith("Moved")
    ]


def test_the_readme_names_every_module():
    readme = (ROOT / "README.md").read_text()
    section = readme.split("## What is where", 1)[1].split("\n## ", 1)[0]
    moved = set(_moved())
    missing = []
    for path in sorted(PACKAGE.rglob("*.py")):
        relative = path.relative_to(PACKAGE)
        if path.name == "__init__.py" and len(relative.parts) > 1:
            named = f"tcbviz/{relative.parent}/" in section
        elif len(relative.parts) == 1 and path.stem in moved:
            continue  # the row of the old flat layout speaks for them
        else:
            named = re.search(rf"(?<![\w.]){re.escape(path.name)}\b", section) is not None
        if not named:
            missing.append(str(relative))
    assert missing == []


@pytest.mark.parametrize("name", _moved())
def test_an_old_name_gives_the_module_or_the_functions_it_moved_to(name):
    """An alias is the very module (patches reach it); a split module re-exports every name it
    had, each the moved object itself."""
    old = importlib.import_module(f"tcbviz.{name}")
    if not hasattr(old, "__all__"):
        assert old.__name__ != f"tcbviz.{name}" and old is importlib.import_module(old.__name__)
        return
    assert old.__all__
    for attribute in old.__all__:
        moved = getattr(old, attribute)
        home = getattr(moved, "__module__", None)
        if home is not None and home.startswith("tcbviz."):
            assert getattr(importlib.import_module(home), attribute) is moved, attribute


def test_the_split_modules_keep_every_name_they_had():
    """What tcbviz.render and tcbviz.render3d defined before the split (0.1.0's public names)."""
    render = importlib.import_module("tcbviz.render")
    render3d = importlib.import_module("tcbviz.render3d")
    had = {
        render: [
            "STYLE",
            "FORMATS",
            "style",
            "new_figure",
            "save",
            "graphics_png",
            "figure_data",
            "embed_png",
        ],
        render3d: [
            "WINDOW_SIZE",
            "HeadlessRenderingError",
            "ensure_headless",
            "new_plotter",
            "screenshot_png",
            "graphics_png",
            "mesh_data",
            "renderer_info",
        ],
    }
    for module, names in had.items():
        assert [n for n in names if not hasattr(module, n)] == [], module.__name__
