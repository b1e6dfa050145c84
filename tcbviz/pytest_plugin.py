"""Moved to :mod:`tcbviz.regression.pytest_plugin`, with the rest of the regression engine.

This name keeps working: importing it gives the very same module object, so code that
imports or patches ``tcbviz.pytest_plugin`` sees what ``tcbviz.regression.pytest_plugin`` does.
"""

import sys

from tcbviz.regression import pytest_plugin as _module

sys.modules[__name__] = _module
