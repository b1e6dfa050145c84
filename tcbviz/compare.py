"""Moved to :mod:`tcbviz.regression.compare`, with the rest of the regression engine.

This name keeps working: importing it gives the very same module object, so code that
imports or patches ``tcbviz.compare`` sees what ``tcbviz.regression.compare`` does.
"""

import sys

from tcbviz.regression import compare as _module

sys.modules[__name__] = _module
