"""Moved to :mod:`tcbviz.regression.atomic`, with the rest of the regression engine.

This name keeps working: importing it gives the very same module object, so code that
imports or patches ``tcbviz.atomic`` sees what ``tcbviz.regression.atomic`` does.
"""

import sys

from tcbviz.regression import atomic as _module

sys.modules[__name__] = _module
