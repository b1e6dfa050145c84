"""tcbviz: reference evaluator, figures and image-regression tests for Kochanek–Bartels splines."""

from tcbviz.ends import END_CONDITIONS
from tcbviz.spline import TCBSpline
from tcbviz.tangents import RULES

__version__ = "0.1.0"

__all__ = ["END_CONDITIONS", "RULES", "TCBSpline", "__version__"]
