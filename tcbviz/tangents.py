"""Moved to :mod:`tcbviz.core.tangents`; this name keeps working.

Importing it gives the very same module object, so code that imports or patches
``tcbviz.tangents`` sees what ``tcbviz.core.tangents`` does.
"""

import sys

from tcbviz.core import tangents as _module

sys.modules[__name__] = _module
