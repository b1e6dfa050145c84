"""Conformance vectors for TCB splines, a harness to run them, and ``identify``.

Its public names, each from a private module of one concern:

- :func:`load` (``_vectors``): the cases and their exact expected outputs (the file
  ``tcbviz vectors`` writes), computed by ``_exact`` in 200-bit arithmetic from the cases of
  ``_cases``;
- :func:`run`, :class:`CaseInputs`, :class:`Report`, :class:`CaseResult`, :class:`Failure`,
  :class:`NotApplicable`, :class:`Supports` (``_harness``): run any implementation against
  them, declaring what it supports (``_peers``: VTK's and the ``splines`` package's;
  ``_diagnose``: which known variant of TCB reproduces a tool that fails);
- :func:`identify` (``_identify``), :class:`ObservedKeys` and :func:`keys_from_samples`
  (``_observed``): which rule, ends and dials reproduce a tool's keys or samples (read by
  ``_inputs``).
"""

from tcbviz._lazy import attach

_HOMES = {
    "load": "._vectors",
    "run": "._harness",
    "CaseInputs": "._harness",
    "CaseResult": "._harness",
    "Report": "._harness",
    "NotApplicable": "._harness",
    "Supports": "._harness",
    "Failure": "._harness",
    "identify": "._identify",
    "Identification": "._identify",
    "ObservedKeys": "._observed",
    "IdentifyError": "._observed",
    "keys_from_samples": "._observed",
}
__all__ = sorted(_HOMES)
__getattr__, __dir__ = attach(__name__, _HOMES)
