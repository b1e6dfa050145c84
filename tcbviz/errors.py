"""The one base of tcbviz's own errors.

Every error tcbviz raises about a file, a figure or a format (a key file it cannot read, an
unknown figure, a baseline that is not an image, ...) is a :class:`TCBVizError`, and so also
a :class:`ValueError`: ``except TCBVizError`` catches what tcbviz reports and nothing else.
The evaluator's own checks (:class:`tcbviz.TCBSpline`) raise plain ``ValueError`` and
``TypeError``, as numpy and scipy do, and it imports nothing from the rest of tcbviz.
"""

from __future__ import annotations


class TCBVizError(ValueError):
    """Base of tcbviz's errors about files, figures and formats."""
