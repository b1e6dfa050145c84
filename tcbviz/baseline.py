"""Moved to :mod:`tcbviz.regression.baseline`, with the rest of the regression engine.

This name keeps working: importing it gives the very same module object, so code that
imports or patches ``tcbviz.baseline`` sees what ``tcbviz.regression.baseline`` does.
"""

import sys

from tcbviz.regression import baseline as _module

sys.modules[__name__] = _module
