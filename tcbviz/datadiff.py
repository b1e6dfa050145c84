"""Moved to :mod:`tcbviz.regression.datadiff`, with the rest of the regression engine.

This name keeps working: importing it gives the very same module object, so code that
imports or patches ``tcbviz.datadiff`` sees what ``tcbviz.regression.datadiff`` does.
"""

import sys

from tcbviz.regression import datadiff as _module

sys.modules[__name__] = _module
