"""tcbviz: reference evaluator, figures and image-regression tests for Kochanek–Bartels splines.

:class:`TCBSpline` and :class:`HermiteSpline` are imported when first used (PEP 562): they
need scipy, which the regression engine and the pytest plugin (loaded by every pytest run
of a project that installs tcbviz) do not.
"""

from typing import Any

from tcbviz.core.ends import END_CONDITIONS
from tcbviz.core.tangents import RULES
from tcbviz.errors import TCBVizError

__version__ = "0.1.0"

__all__ = ["END_CONDITIONS", "RULES", "HermiteSpline", "TCBSpline", "TCBVizError", "__version__"]

_LAZY = {"TCBSpline": "tcbviz.core.spline", "HermiteSpline": "tcbviz.core.hermite_spline"}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value  # once imported, an ordinary attribute
        return value
    raise AttributeError(f"module 'tcbviz' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted([*globals(), *_LAZY])
