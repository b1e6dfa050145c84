"""tcbviz: reference evaluator, figures and image-regression tests for Kochanek–Bartels splines."""

from tcbviz.core.ends import END_CONDITIONS
from tcbviz.core.hermite_spline import HermiteSpline
from tcbviz.core.spline import TCBSpline
from tcbviz.core.tangents import RULES
from tcbviz.errors import TCBVizError

__version__ = "0.1.0"

__all__ = ["END_CONDITIONS", "RULES", "HermiteSpline", "TCBSpline", "TCBVizError", "__version__"]
