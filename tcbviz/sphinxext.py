"""Moved to :mod:`tcbviz.site.sphinxext`; this name keeps working.

Importing it gives the very same module object, so code that imports or patches
``tcbviz.sphinxext`` sees what ``tcbviz.site.sphinxext`` does.
"""

import sys

from tcbviz.site import sphinxext as _module

sys.modules[__name__] = _module
