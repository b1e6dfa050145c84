"""Moved to :mod:`tcbviz.regression.testing`, with the rest of the regression engine.

This name keeps working: importing it gives the very same module object, so code that
imports or patches ``tcbviz.testing`` sees what ``tcbviz.regression.testing`` does.
"""

import sys

from tcbviz.regression import testing as _module

sys.modules[__name__] = _module
