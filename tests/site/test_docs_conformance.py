"""The worked examples of docs/usage/conformance.rst print what the page says they print.

Oracle: the page's own text. Its Python blocks (VTK's and the splines package's curves fed to
``identify``) are run, and their output compared line by line with the output blocks under
them, so the page cannot drift from the program.
"""

from __future__ import annotations

import contextlib
import io
import re
import textwrap

import pytest
from helpers import ROOT

PAGE = (ROOT / "docs" / "usage" / "conformance.rst").read_text()


def _block(name: str) -> str:
    pattern = rf"\.\. code-block:: \w+\n   :name: {re.escape(name)}\n\n((?:   .*\n|\n)+)"
    match = re.search(pattern, PAGE)
    assert match, f"no code block named {name} in the page"
    return textwrap.dedent(match.group(1)).strip("\n")


@pytest.mark.parametrize("example", ["identify-vtk", "identify-splines"])
def test_the_worked_example_prints_what_the_page_shows(example):
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        exec(compile(_block(example), f"<{example}>", "exec"), {})
    assert printed.getvalue().strip("\n").splitlines() == _block(f"{example}-output").splitlines()


def test_the_page_quotes_the_counts_the_vectors_give():
    from tcbviz.conformance import _harness as harness
    from tcbviz.conformance import _peers as peers

    report = harness.run(peers.vtk_kochanek_spline)
    head = report.summary().splitlines()
    assert f"   $ tcbviz vectors --run vtk\n   {head[0]}\n   {head[1]}\n" in PAGE  # the diagnosis, the counts
    for line in head[4:13]:  # the rules, and the failures grouped
        assert f"   {line}\n" in PAGE
