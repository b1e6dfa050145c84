"""Moved to :mod:`tcbviz.core.hermite_spline`; this name keeps working.

Importing it gives the very same module object, so code that imports or patches
``tcbviz.hermite_spline`` sees what ``tcbviz.core.hermite_spline`` does.
"""

import sys

from tcbviz.core import hermite_spline as _module

sys.modules[__name__] = _module
