"""The documentation site's parts: the Sphinx extension (:mod:`~tcbviz.site.sphinxext`) and
the explorer's browser code (``tcbviz/site/explorer/``: tcb.js and its parts, export.js, state.js,
keyio.js, and the view, joined by explorer.js)."""
