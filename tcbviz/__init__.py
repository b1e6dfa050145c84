"""tcbviz: reference evaluator, figures and image-regression tests for Kochanek–Bartels splines.

Every name but the version is imported when first used (PEP 562):
:class:`TCBSpline` and :class:`HermiteSpline` need scipy and the rule and end-condition
names numpy, which the pytest plugin (loaded by every pytest run of a project that installs
tcbviz) must not import until a figure is checked.
"""

from tcbviz._lazy import attach

__version__ = "0.1.0"

__all__ = ["END_CONDITIONS", "RULES", "HermiteSpline", "TCBSpline", "TCBVizError", "__version__"]

__getattr__, __dir__ = attach(
    __name__,
    {
        "TCBSpline": ".core._spline",
        "HermiteSpline": ".core._hermite_spline",
        "END_CONDITIONS": ".core._ends",
        "RULES": ".core._tangents",
        "TCBVizError": ".errors",
    },
)
