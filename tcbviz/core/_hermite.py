r"""Cubic Hermite segments, the note's section 2 and eq (1).

Segment ``i`` runs over :math:`[t_i, t_{i+1}]` with local parameter
:math:`s = (t - t_i)/\Delta_i` and

.. math::

    X_i(t) = A_i + B_i s + C_i s^2 + D_i s^3
           = H_0(s) P_i + H_1(s) P_{i+1} + H_2(s)\,\Delta_i T^O_i + H_3(s)\,\Delta_i T^I_{i+1}.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]


def hermite_basis(s: ArrayLike) -> FloatArray:
    r"""The cubic Hermite basis of eq (1) at local parameters ``s``.

    Parameters
    ----------
    s : array_like
        Local parameters, usually in [0, 1].

    Returns
    -------
    ndarray, shape (4,) + s.shape
        :math:`H_0 = 2s^3 - 3s^2 + 1`, :math:`H_1 = -2s^3 + 3s^2`,
        :math:`H_2 = s^3 - 2s^2 + s`, :math:`H_3 = s^3 - s^2`.

    Examples
    --------
    >>> from tcbviz.core._hermite import hermite_basis
    >>> hermite_basis(0.5).tolist()
    [0.5, 0.5, 0.125, -0.125]
    """
    s = np.asarray(s, dtype=np.float64)
    s2, s3 = s * s, s * s * s
    return np.stack([2 * s3 - 3 * s2 + 1, -2 * s3 + 3 * s2, s3 - 2 * s2 + s, s3 - s2])


def hermite_coefficients(
    start: FloatArray,
    stop: FloatArray,
    outgoing: FloatArray,
    incoming: FloatArray,
    delta: FloatArray,
) -> FloatArray:
    r"""Coefficients :math:`A, B, C, D` of eq (1) for every segment.

    Solves the four conditions :math:`X_i(t_i) = P_i`, :math:`X_i(t_{i+1}) = P_{i+1}`,
    :math:`X_i'(t_i) = T^O_i`, :math:`X_i'(t_{i+1}) = T^I_{i+1}`:

    .. math::

        A_i = P_i,\quad B_i = \Delta_i T^O_i,\quad
        C_i = 3(P_{i+1} - P_i) - \Delta_i (2T^O_i + T^I_{i+1}),\quad
        D_i = -2(P_{i+1} - P_i) + \Delta_i (T^O_i + T^I_{i+1}).

    Parameters
    ----------
    start, stop : ndarray, shape (m, d)
        :math:`P_i` and :math:`P_{i+1}` for each of the ``m`` segments.
    outgoing, incoming : ndarray, shape (m, d)
        :math:`T^O_i` (leaving the start) and :math:`T^I_{i+1}` (arriving at the stop), in
        time units.
    delta : ndarray, shape (m,)
        :math:`\Delta_i = t_{i+1} - t_i`.

    Returns
    -------
    ndarray, shape (4, m, d)
        ``[A, B, C, D]``, in powers of ``s`` from the lowest.
    """
    chord = stop - start
    step_out = delta[:, None] * outgoing
    step_in = delta[:, None] * incoming
    return np.stack(
        [start, step_out, 3.0 * chord - 2.0 * step_out - step_in, -2.0 * chord + step_out + step_in]
    )


def power_coefficients(coefficients: FloatArray, delta: FloatArray) -> FloatArray:
    r"""Rewrite eq (1) in powers of :math:`x = t - t_i`, highest first (scipy ``PPoly``'s layout).

    :math:`X_i = D_i/\Delta_i^3\,x^3 + C_i/\Delta_i^2\,x^2 + B_i/\Delta_i\,x + A_i`.

    Parameters
    ----------
    coefficients : ndarray, shape (4, m, d)
        ``[A, B, C, D]`` from :func:`hermite_coefficients`.
    delta : ndarray, shape (m,)

    Returns
    -------
    ndarray, shape (4, m, d)
    """
    a, b, c, d = coefficients
    inv = (1.0 / delta)[:, None]
    # one division at a time: inv**3 alone overflows for steps below 1e-103 even where
    # D / Δ³ is representable
    return np.stack([d * inv * inv * inv, c * inv * inv, b * inv, a])
