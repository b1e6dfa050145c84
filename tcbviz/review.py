"""Moved to :mod:`tcbviz.regression.review`, with the rest of the regression engine.

This name keeps working: importing it gives the very same module object, so code that
imports or patches ``tcbviz.review`` sees what ``tcbviz.regression.review`` does.
"""

import sys

from tcbviz.regression import review as _module

sys.modules[__name__] = _module
