"""Moved to :mod:`tcbviz.core.spline`; this name keeps working.

Importing it gives the very same module object, so code that imports or patches
``tcbviz.spline`` sees what ``tcbviz.core.spline`` does.
"""

import sys

from tcbviz.core import spline as _module

sys.modules[__name__] = _module
