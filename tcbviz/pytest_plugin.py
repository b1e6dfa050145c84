"""pytest plugin for figure regression tests (registered through the ``pytest11`` entry point)."""

from __future__ import annotations

import pytest


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line(
        "markers", "figures: a figure regression check (re-render, compare data and image)"
    )
