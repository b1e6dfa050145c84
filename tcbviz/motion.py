"""Moved to :mod:`tcbviz.core.motion`; this name keeps working.

Importing it gives the very same module object, so code that imports or patches
``tcbviz.motion`` sees what ``tcbviz.core.motion`` does.
"""

import sys

from tcbviz.core import motion as _module

sys.modules[__name__] = _module
