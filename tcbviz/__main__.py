"""``python -m tcbviz``: the same as the ``tcbviz`` console script."""

from tcbviz.cli import main

raise SystemExit(main())
