"""Moved to :mod:`tcbviz.core.along`; this name keeps working.

Importing it gives the very same module object, so code that imports or patches
``tcbviz.along`` sees what ``tcbviz.core.along`` does.
"""

import sys

from tcbviz.core import along as _module

sys.modules[__name__] = _module
