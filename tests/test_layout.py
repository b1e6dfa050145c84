"""The package's layout: the README's "What is where" names every module, the top level holds
only the package's surface and the CLI, and the old flat layout's names are gone everywhere."""

from __future__ import annotations

import importlib
import re

import pytest
from helpers import ROOT

PACKAGE = ROOT / "tcbviz"


#: The old flat layout's module names, gone with no alias (there has been no release): each
#: is now only the name of a folder's module.
OLD_FLAT = (
    "spline", "hermite_spline", "tangents", "ends", "hermite", "along", "arclength", "motion",
    "_validate", "compare", "datadiff", "baseline", "atomic", "stacks", "review", "testing",
    "pytest_plugin", "sphinxext", "render", "render3d",
)  # fmt: skip
#: What the top level holds: the package's surface, the CLI and its few helpers.
TOP_LEVEL = {
    "__init__", "__main__", "_advice", "_atomic", "_files", "_lazy", "_stacks", "errors", "keyfile", "plot",
}  # fmt: skip
#: The packages whose ``__init__`` is a public surface with ``__all__``.
SURFACES = ("core", "conformance", "export", "figures", "regression", "rendering")
#: Modules that must be public by name: Sphinx loads the extension by its dotted path.
PUBLIC_BY_NAME = {"site/sphinxext.py"}


def test_the_readme_names_every_module():
    readme = (ROOT / "README.md").read_text()
    section = readme.split("## What is where", 1)[1].split("\n## ", 1)[0]
    missing = []
    for path in sorted(PACKAGE.rglob("*.py")):
        relative = path.relative_to(PACKAGE)
        if path.name == "__init__.py" and len(relative.parts) > 1:
            named = f"tcbviz/{relative.parent}/" in section
        else:
            named = re.search(rf"(?<![\w.]){re.escape(path.name)}\b", section) is not None
        if not named:
            missing.append(str(relative))
    assert missing == []


def test_the_top_level_holds_no_alias_of_a_moved_module():
    assert {p.stem for p in PACKAGE.glob("*.py")} == TOP_LEVEL


@pytest.mark.parametrize("name", OLD_FLAT)
def test_an_old_flat_name_no_longer_imports(name):
    with pytest.raises(ModuleNotFoundError):
        importlib.import_module(f"tcbviz.{name}")


def test_nothing_in_the_repository_imports_an_old_flat_name():
    """Code, tests, benchmarks and docs all use each module's real home."""
    pattern = re.compile(
        rf"\btcbviz\.({'|'.join(OLD_FLAT)})\b(?!/)|\bfrom tcbviz import ({'|'.join(OLD_FLAT)})\b"
    )
    found = []
    for folder in ("tcbviz", "tests", "benchmarks", "docs"):
        for path in (ROOT / folder).rglob("*"):
            if (
                path.suffix in (".py", ".rst")
                and "_build" not in path.parts
                and path.name != "test_layout.py"
            ):
                for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
                    if pattern.search(line):
                        found.append(f"{path.relative_to(ROOT)}:{number}: {line.strip()}")
    assert found == []


#: What the regression engine (and the rendering it shares) may import from tcbviz: its own
#: modules and the shared helpers, never the evaluator, the figures or any other client.
ENGINE_MAY_IMPORT = (
    "tcbviz.regression",
    "tcbviz.rendering",
    "tcbviz._files",
    "tcbviz._advice",
    "tcbviz._atomic",
    "tcbviz._lazy",
    "tcbviz._stacks",
    "tcbviz.errors",
)


def _tcbviz_imports(path) -> set[str]:
    import ast

    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            found.update(f"{node.module}.{alias.name}" for alias in node.names)
    return {name for name in found if name == "tcbviz" or name.startswith("tcbviz.")}


@pytest.mark.parametrize("folder", ["regression", "rendering"])
def test_the_regression_engine_knows_nothing_of_tcb(folder):
    """The engine stands on its own: tcbviz's figures are one client of it, as a project's are."""
    strays = {
        f"{path.name}: {name}"
        for path in sorted((PACKAGE / folder).glob("*.py"))
        for name in _tcbviz_imports(path)
        if not name.startswith(ENGINE_MAY_IMPORT)
    }
    assert strays == set()


def test_implementation_modules_are_private():
    """Inside the packages, every module but ``__init__`` (the surface) is ``_name.py``."""
    public = {
        str(path.relative_to(PACKAGE))
        for path in PACKAGE.glob("*/*.py")
        if path.name != "__init__.py" and not path.name.startswith("_")
    }
    assert public == PUBLIC_BY_NAME


@pytest.mark.parametrize("package", SURFACES)
def test_each_surface_is_its_all_and_the_api_page_lists_it(package):
    """Every name of a surface's ``__all__`` imports, is defined in the package (not a
    private module's leftover), and appears on the API page; the page names no private module."""
    module = importlib.import_module(f"tcbviz.{package}")
    assert module.__all__ and len(set(module.__all__)) == len(module.__all__)
    for name in module.__all__:
        assert getattr(module, name) is not None
        assert name in dir(module)
    api = (ROOT / "docs" / "usage" / "api.rst").read_text()
    top = importlib.import_module("tcbviz")
    unlisted = [
        name
        for name in module.__all__
        if f"tcbviz.{package}.{name}" not in api and not (name in top.__all__ and f"tcbviz.{name}" in api)
    ]
    assert unlisted == []
    assert re.findall(r"tcbviz(?:\.\w+)*\._\w+", api) == []
