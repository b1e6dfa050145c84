"""A package's public names, imported from their private modules when first used (PEP 562).

tcbviz's pytest plugin is loaded by every pytest run of every project that installs tcbviz,
and it imports ``tcbviz`` and ``tcbviz.regression``: their surfaces must cost nothing until
a name is used. Each package says where its names live; :func:`attach` gives it the module
``__getattr__`` and ``__dir__`` that import them on first use.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from typing import Any


def attach(package: str, homes: Mapping[str, str]) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """``__getattr__`` and ``__dir__`` for ``package``, whose public names live in ``homes``.

    Parameters
    ----------
    package : str
        The package's dotted name (its ``__name__``).
    homes : mapping
        Each public name, mapped to the module that defines it (relative, ``"._spline"``).
    """
    namespace = importlib.import_module(package).__dict__

    def __getattr__(name: str) -> Any:
        if name in homes:
            value = getattr(importlib.import_module(homes[name], package), name)
            namespace[name] = value  # once imported, an ordinary attribute
            return value
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    def __dir__() -> list[str]:
        return sorted({*namespace, *homes})

    return __getattr__, __dir__
