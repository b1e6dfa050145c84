"""What a tool gave, recorded by the C or JavaScript harness, run back through the Python one.

The C and JavaScript harnesses cannot compute the diagnosis: the candidates are tcbviz's
curves. So they record what the tool gave, every tangent and sample of every case they ran,
as JSON (``--record FILE``), and ``tcbviz vectors --diagnose FILE`` replays the recording as
an implementation through :func:`tcbviz.conformance.run`: the same checks, the same
tolerances, the same report and diagnosis as a Python tool would get.

The recording::

    {"format": "tcbviz-conformance-recording", "version": 1, "precision": "float64",
     "vectors_version": 2,
     "cases": {"wave5/span/reflect/free/per-key": {
         "incoming": [null, [0.5, 1.25], ...],      one per key (null: not given)
         "outgoing": [[0.75, 1.0], ..., null],
         "samples": [[[x, y], [vx, vy], [ax, ay]], ...]}}}   the case's samples, in order,
                                                   each position, velocity, acceleration
                                                   (null where the tool gives none;
                                                   "Infinity", "-Infinity", "NaN" for
                                                   what JSON cannot write)

Cases the harness did not run (not applicable to what the tool declared) are absent; a case
whose build raised holds ``{"raised": "what it raised"}`` and fails.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from tcbviz.conformance._harness import PRECISIONS, CaseInputs, NotApplicable, Report, run

FORMAT = "tcbviz-conformance-recording"
MAX_BYTES = 256 << 20
#: JSON has no infinities or NaN: a tool's non-finite outputs are recorded as these strings.
_NON_FINITE = {"Infinity": math.inf, "-Infinity": -math.inf, "NaN": math.nan}


class RecordingError(ValueError):
    """A recording that cannot be replayed: the message says where and why."""


def _vector(value: Any, where: str, dim: int) -> np.ndarray | None:
    if value is None:
        return None
    if not isinstance(value, list) or len(value) != dim:
        raise RecordingError(f"{where} must be a list of {dim} numbers or null, got {str(value)[:60]}")
    numbers = []
    for k, x in enumerate(value):
        if isinstance(x, str) and x in _NON_FINITE:
            numbers.append(_NON_FINITE[x])
        elif isinstance(x, bool) or not isinstance(x, (int, float)):
            raise RecordingError(f"{where}[{k}] must be a number, got {x!r}")
        else:
            numbers.append(float(x))
    return np.array(numbers, dtype=np.float64)


class _Raised(Exception):
    """What the tool raised for a case, as the recording says (the case fails)."""


class _Replayed:
    """One case's recorded outputs, answering as a :class:`~tcbviz.conformance._harness.Built`."""

    def __init__(self, record: dict[str, Any], given: Any, where: str) -> None:
        if not isinstance(given, dict):
            raise RecordingError(f"{where} must be an object")
        self.raised = given.get("raised")
        if self.raised is not None:
            return
        n, dim = len(record["points"]), record["dim"]
        self.dim = dim
        self.sides: list[list | None] = []
        for side in ("incoming", "outgoing"):
            values = given.get(side)
            if values is None:
                self.sides.append(None)
                continue
            if not isinstance(values, list) or len(values) != n:
                raise RecordingError(f"{where}.{side} must be a list of {n} tangents (one per key)")
            self.sides.append([_vector(v, f"{where}.{side}[{i}]", dim) for i, v in enumerate(values)])
        samples = given.get("samples") or []
        if not isinstance(samples, list) or (samples and len(samples) != len(record["samples"])):
            raise RecordingError(f"{where}.samples must hold the case's {len(record['samples'])} samples")
        self.samples: dict[tuple[int, float], list] = {}
        for j, (sample, got) in enumerate(zip(record["samples"], samples)):
            if not isinstance(got, list) or len(got) != 3:
                raise RecordingError(f"{where}.samples[{j}] must be [position, velocity, acceleration]")
            key = (sample["segment"], float(sample["t"][0]))
            self.samples[key] = [_vector(v, f"{where}.samples[{j}][{k}]", dim) for k, v in enumerate(got)]

    def tangents(self) -> tuple[np.ndarray, np.ndarray] | None:
        if self.sides[0] is None or self.sides[1] is None:
            return None  # the tool gave no tangents
        unknown = np.full(self.dim, math.nan)  # a side not given is never compared where it counts
        incoming, outgoing = (np.array([unknown if v is None else v for v in side]) for side in self.sides)
        return incoming, outgoing

    def evaluate(self, segment: int, t: float, order: int) -> np.ndarray | None:
        got = self.samples.get((segment, t))
        return None if got is None else got[order]


def load(path: str | Path) -> dict[str, Any]:
    """A recording file, read safely (a regular file, at most 256 MiB) and checked."""
    from tcbviz._files import read_regular

    try:
        recording = json.loads(read_regular(path, MAX_BYTES, what="recording"))
    except json.JSONDecodeError as exc:
        raise RecordingError(f"{path}: not JSON ({exc.msg} at line {exc.lineno})") from None
    if not isinstance(recording, dict) or recording.get("format") != FORMAT:
        raise RecordingError(f"{path}: not a recording (its format must be {FORMAT!r})")
    if recording.get("precision", "float64") not in PRECISIONS:
        raise RecordingError(
            f"{path}: precision must be one of {', '.join(PRECISIONS)}, got {recording.get('precision')!r}"
        )
    if not isinstance(recording.get("cases"), dict):
        raise RecordingError(f"{path}: 'cases' must be an object of case ids")
    return recording


def replay(recording: dict[str, Any], document: dict[str, Any] | None = None) -> Report:
    """The report the Python harness gives for the outputs in ``recording``."""
    from tcbviz.conformance import _vectors

    document = _vectors.shipped() if document is None else document
    version = recording.get("vectors_version", document["version"])
    if version != document["version"]:
        raise RecordingError(
            f"the recording was made with vectors of version {version}; this tcbviz ships version "
            f"{document['version']} (write them with `tcbviz vectors --out vectors.json` and record again)"
        )
    unknown = sorted(set(recording["cases"]) - {case["id"] for case in document["cases"]})
    if unknown:
        raise RecordingError(f"the recording has cases the vectors do not: {', '.join(unknown[:3])}")

    records = {case["id"]: case for case in document["cases"]}
    replayed = {  # every case checked before any is run: a bad recording is one clear error
        cid: _Replayed(records[cid], given, f"cases[{cid!r}]") for cid, given in recording["cases"].items()
    }

    def implementation(inputs: CaseInputs) -> _Replayed:
        if inputs.id not in replayed:
            raise NotApplicable("not run by the harness that recorded the tool")
        if replayed[inputs.id].raised is not None:
            raise _Raised(str(replayed[inputs.id].raised))
        return replayed[inputs.id]

    return run(implementation, document, precision=recording.get("precision", "float64"))
