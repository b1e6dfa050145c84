"""The code base passes its own linter and formatter (ruff, configured in pyproject.toml)."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from helpers import ROOT


def ruff() -> str:
    found = shutil.which("ruff", path=str(Path(sys.executable).parent)) or shutil.which("ruff")
    if found is None:
        pytest.fail('ruff is a test dependency: pip install "tcbviz[test]"')
    return found


@pytest.mark.parametrize("command", [["check"], ["format", "--check"]])
def test_ruff(command):
    done = subprocess.run([ruff(), *command, "."], cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr


def test_no_function_is_graded_worse_than_c():
    """radon's cyclomatic complexity: every function and method of the package grades A to C
    (at most 20 paths); a D or worse is a function to split. Oracle: radon's own grading."""
    from radon.complexity import cc_rank, cc_visit

    worse = []
    for path in sorted((ROOT / "tcbviz").rglob("*.py")):
        for block in cc_visit(path.read_text(encoding="utf-8")):
            if cc_rank(block.complexity) not in "ABC":
                worse.append(f"{path.relative_to(ROOT)}:{block.lineno} {block.name} {block.complexity}")
    assert worse == []


# ---- the JavaScript ----------------------------------------------------------------------------

ESLINT = ROOT / ".ci" / "node" / "node_modules" / ".bin" / "eslint"
EXPLORER = ROOT / "tcbviz" / "site" / "explorer"
#: The JavaScript ESLint checks (its rules: .ci/node/eslint.config.js).
JAVASCRIPT = [
    "tcbviz/site/explorer",
    "tcbviz/conformance/run_vectors.js",
    "tests/site/js",
    "tests/conformance/js",
    ".ci/node/eslint.config.js",
]


def test_the_javascript_passes_eslint():
    """ESLint (pinned in .ci/node) with its recommended rules, no undefined or implicit global,
    strict mode: the scripts reach each other through window.tcbviz only."""
    from helpers import require

    require(ESLINT.exists(), "ESLint (npm ci in .ci/node)")
    done = subprocess.run(
        [str(ESLINT), "--config", ".ci/node/eslint.config.js", "--max-warnings", "0", *JAVASCRIPT],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stdout + done.stderr


def test_no_script_is_over_700_lines_and_each_uses_the_one_namespace():
    """Each browser script stays small enough to read, and none defines a global but
    ``tcbviz`` (node's module.exports aside)."""
    long = {p.name: n for p in EXPLORER.glob("*.js") if (n := p.read_text().count("\n")) > 700}
    assert long == {}
    for path in EXPLORER.glob("*.js"):
        text = path.read_text()
        assert re.findall(r"\bwindow\.(?!tcbviz\b)\w+\s*=(?!=)", text) == [], path.name
        assert "globalThis" in text, path.name


def test_no_python_module_is_over_600_lines():
    """The house rule for the package: a module one concern small enough to read whole."""
    package = Path(__file__).resolve().parent.parent / "tcbviz"
    long = {
        str(p.relative_to(package)): n
        for p in package.rglob("*.py")
        if (n := p.read_text().count("\n")) > 600
    }
    assert long == {}


def test_the_explorers_modules_pass_their_node_unit_tests():
    """state.js, keyio.js and export.js under node's own test runner (tests/site/js/)."""
    node = shutil.which("node")
    if node is None:
        pytest.fail(
            "node is needed to test the explorer's scripts (it is on every machine of this project's kind)"
        )
    done = subprocess.run([node, "--test", "tests/site/js/"], cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 0, done.stdout[-4000:] + done.stderr
    assert re.search(r"^# pass (\d+)$", done.stdout, re.M) and "# fail 0" in done.stdout
