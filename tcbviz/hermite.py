"""Moved to :mod:`tcbviz.core.hermite`; this name keeps working.

Importing it gives the very same module object, so code that imports or patches
``tcbviz.hermite`` sees what ``tcbviz.core.hermite`` does.
"""

import sys

from tcbviz.core import hermite as _module

sys.modules[__name__] = _module
