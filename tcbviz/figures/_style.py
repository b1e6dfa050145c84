"""The drawing style every tcbviz figure shares, public for code that draws like them
(:func:`tcbviz.plot.plot_spline`): colours, and the sampling that puts every key on the
drawn curve."""

from __future__ import annotations

import numpy as np

INK = "#222222"
RED = "#d62728"
FAINT = "#b8b8b8"
CURVE = "#1f4e99"
INCOMING = "#e07b00"
OUTGOING = "#2a9d3f"
SAMPLES_PER_SEGMENT = 80


def sample_times(times: np.ndarray, per_segment: int = SAMPLES_PER_SEGMENT) -> np.ndarray:
    """``per_segment`` evenly spaced times on every segment, starting at its key; the last key too.

    Every key time is among them, so a curve drawn through the samples passes through
    every key exactly.
    """
    times = np.asarray(times, dtype=np.float64)
    # the arithmetic of np.linspace(a, b, per_segment, endpoint=False), for all segments at once
    inner = np.arange(per_segment) * (np.diff(times) / per_segment)[:, None] + times[:-1, None]
    return np.concatenate([inner.ravel(), times[-1:]])
