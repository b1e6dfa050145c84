"""The documentation site's parts: the Sphinx extension (:mod:`~tcbviz.site.sphinxext`) and
the explorer's browser code (``tcbviz/site/explorer/``: tcb.js, export.js, explorer.js)."""
