"""Conformance vectors for TCB splines, a harness to run them, and ``identify``.

- :mod:`~tcbviz.conformance.vectors`: the cases and their exact expected outputs (the file
  ``tcbviz vectors`` writes);
- :mod:`~tcbviz.conformance.harness`: run any implementation against them;
- :mod:`~tcbviz.conformance.identify`: which rule, ends and dials reproduce a tool's output.
"""
