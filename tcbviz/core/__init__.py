"""The evaluator: the note's equations and nothing else (no figures, no files, no plotting).

Its public names, each in a private module of one concern:

- :class:`TCBSpline` (``_spline``): the tangents of eqs (6)–(13) on
- :class:`HermiteSpline` and :class:`HermiteKeys` (``_hermite_spline``): eq (1)'s segments,
  evaluation and the conversions to key tables and Bézier points;
- the rules (``_tangents``: :func:`tcb_weights`, :func:`eberly`, :func:`kochanek_bartels`,
  :func:`span`, :func:`barry_goldman`, :func:`unadjusted`, :func:`match_speed`,
  :data:`RULES`), the end conditions (``_ends``: :data:`END_CONDITIONS`,
  :class:`Neighbours`, :func:`neighbours`, :func:`natural_start`, :func:`natural_end`) and
  the Hermite basis (``_hermite``: :func:`hermite_basis`, :func:`hermite_coefficients`,
  :func:`power_coefficients`), one small function each;
- :class:`Motion` (``_motion``, on ``_along`` and ``_arclength``): speed, arc length and
  motion at a chosen speed;
- ``_validate``: every input checked once, at the door.
"""

from tcbviz._lazy import attach

_HOMES = {
    "TCBSpline": "._spline",
    "HermiteSpline": "._hermite_spline",
    "HermiteKeys": "._hermite_spline",
    "Motion": "._motion",
    "RULES": "._tangents",
    "TCBWeights": "._tangents",
    "tcb_weights": "._tangents",
    "eberly": "._tangents",
    "kochanek_bartels": "._tangents",
    "span": "._tangents",
    "barry_goldman": "._tangents",
    "unadjusted": "._tangents",
    "match_speed": "._tangents",
    "END_CONDITIONS": "._ends",
    "Neighbours": "._ends",
    "neighbours": "._ends",
    "natural_start": "._ends",
    "natural_end": "._ends",
    "hermite_basis": "._hermite",
    "hermite_coefficients": "._hermite",
    "power_coefficients": "._hermite",
}
__all__ = sorted(_HOMES)
__getattr__, __dir__ = attach(__name__, _HOMES)
