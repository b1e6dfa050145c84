"""What the property tests draw: key frames, dials, the rules; and the derivative at a key
from the segment that ends there. Imported by name (``from strategies import ...``)."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

RULE_NAMES = ("eberly", "kochanek-bartels", "span", "barry-goldman")
#: Rules whose speed is continuous at a key where continuity is 0.
C1_RULES = ("eberly", "span", "barry-goldman")
coordinate = st.floats(-100, 100, allow_nan=False, allow_infinity=False)
parameter = st.floats(-1, 1, allow_nan=False)


@st.composite
def key_frames(draw, min_keys: int = 2, max_keys: int = 8, uniform: bool = False):
    """Draw ``(points, times)``: well separated points and strictly increasing times."""
    n = draw(st.integers(min_keys, max_keys))
    d = draw(st.integers(1, 3))
    points = draw(arrays(np.float64, (n, d), elements=coordinate))
    if uniform:
        times = np.arange(n, dtype=np.float64)
    else:
        steps = draw(arrays(np.float64, (n - 1,), elements=st.floats(0.1, 10)))
        start = draw(st.floats(-50, 50))
        times = start + np.concatenate([[0.0], np.cumsum(steps)])
    return points, times


def parameters(n: int):
    """One value per key in [-1, 1]."""
    return arrays(np.float64, (n,), elements=parameter)


def left_derivative(spline, i: int, order: int = 1):
    """Derivative at key ``i`` from the segment that ends there (eq 1 differentiated)."""
    a, b, c, d = spline.coefficients[:, i - 1]
    delta = spline.times[i] - spline.times[i - 1]
    by_order = {0: a + b + c + d, 1: (b + 2 * c + 3 * d) / delta, 2: (2 * c + 6 * d) / delta**2}
    return by_order[order]
