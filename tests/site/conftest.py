"""The site tests' shared page: one explorer on a page of a small Sphinx project built with
the real extension and the furo theme (a module that needs another page defines its own
``site``), and a fresh page of the shared headless Chromium on it that must end with no
console error, failed load or request leaving the site."""

from __future__ import annotations

from pathlib import Path

import pytest
from helpers import EXPLORER_PAGE, open_page, shared_site


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    return shared_site(tmp_path_factory, EXPLORER_PAGE, conf='html_theme = "furo"\n')


@pytest.fixture
def page(browser, site):
    ctx, page, problems = open_page(browser, (site / "index.html").as_uri())
    yield page
    assert problems == [], problems
    ctx.close()
