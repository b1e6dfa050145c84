"""Moved to :mod:`tcbviz.regression.stacks`, with the rest of the regression engine.

This name keeps working: importing it gives the very same module object, so code that
imports or patches ``tcbviz.stacks`` sees what ``tcbviz.regression.stacks`` does.
"""

import sys

from tcbviz.regression import stacks as _module

sys.modules[__name__] = _module
