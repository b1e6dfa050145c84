"""Moved to :mod:`tcbviz.core.arclength`; this name keeps working.

Importing it gives the very same module object, so code that imports or patches
``tcbviz.arclength`` sees what ``tcbviz.core.arclength`` does.
"""

import sys

from tcbviz.core import arclength as _module

sys.modules[__name__] = _module
