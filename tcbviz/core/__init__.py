"""The evaluator: the note's equations and nothing else (no figures, no files, no plotting).

- :mod:`~tcbviz.core.spline`: :class:`~tcbviz.TCBSpline`, the tangents of eqs (6)–(13);
- :mod:`~tcbviz.core.hermite_spline`: :class:`~tcbviz.HermiteSpline`, eq (1)'s segments,
  evaluation and the conversions to key tables and Bézier points;
- :mod:`~tcbviz.core.tangents`, :mod:`~tcbviz.core.ends`, :mod:`~tcbviz.core.hermite`: the
  rules, the end conditions and the Hermite basis, one small function each;
- :mod:`~tcbviz.core.along`, :mod:`~tcbviz.core.arclength`, :mod:`~tcbviz.core.motion`:
  speed, arc length and motion at a chosen speed;
- :mod:`~tcbviz.core._validate`: every input checked once, at the door.
"""
