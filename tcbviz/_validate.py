"""Moved to :mod:`tcbviz.core._validate`; this name keeps working.

Importing it gives the very same module object, so code that imports or patches
``tcbviz._validate`` sees what ``tcbviz.core._validate`` does.
"""

import sys

from tcbviz.core import _validate as _module

sys.modules[__name__] = _module
