"""Moved to :mod:`tcbviz.core.ends`; this name keeps working.

Importing it gives the very same module object, so code that imports or patches
``tcbviz.ends`` sees what ``tcbviz.core.ends`` does.
"""

import sys

from tcbviz.core import ends as _module

sys.modules[__name__] = _module
