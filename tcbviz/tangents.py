r"""Tangent rules of Kochanek–Bartels splines, one small vectorised function each.

Every rule takes, for each key ``i``, the chords to its neighbours
``chord_prev = P[i] - P[i-1]`` and ``chord_next = P[i+1] - P[i]``, the time steps
``delta_prev = t[i] - t[i-1]`` and ``delta_next = t[i+1] - t[i]``, and the key's TCB
weights (:func:`tcb_weights`), and returns the ``(incoming, outgoing)`` tangents in time
units (dX/dt), the quantities that enter the note's eq (1).

With uniform unit time steps every rule reduces to the note's eqs (6)–(7).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "RULES",
    "TCBWeights",
    "barry_goldman",
    "eberly",
    "kochanek_bartels",
    "match_speed",
    "span",
    "tcb_weights",
]

FloatArray = NDArray[np.float64]
Tangents = tuple[FloatArray, FloatArray]


class TCBWeights(NamedTuple):
    r"""The four products of tension τ, continuity γ and bias β that weight the chords.

    ``a = (1-τ)(1+γ)(1+β)`` weights the previous chord in the outgoing tangent,
    ``b = (1-τ)(1-γ)(1-β)`` the next chord in the outgoing tangent,
    ``c = (1-τ)(1-γ)(1+β)`` the previous chord in the incoming tangent and
    ``d = (1-τ)(1+γ)(1-β)`` the next chord in the incoming tangent (eqs 6–7).
    Each has shape ``(n, 1)`` so that it broadcasts against chords of shape ``(n, d)``.
    """

    a: FloatArray
    b: FloatArray
    c: FloatArray
    d: FloatArray


def tcb_weights(tension: FloatArray, continuity: FloatArray, bias: FloatArray) -> TCBWeights:
    r"""Chord weights of the note's eqs (6) and (7).

    Parameters
    ----------
    tension, continuity, bias : ndarray, shape (n,)
        τ, γ and β per key, each in [-1, 1].

    Returns
    -------
    TCBWeights
        ``a, b, c, d``, each of shape ``(n, 1)``.

    Notes
    -----
    Eq (6), the incoming tangent, and eq (7), the outgoing tangent, with uniform times:

    .. math::

        T^I_i = \tfrac12\,(c\,(P_i - P_{i-1}) + d\,(P_{i+1} - P_i)), \qquad
        T^O_i = \tfrac12\,(a\,(P_i - P_{i-1}) + b\,(P_{i+1} - P_i)).

    Examples
    --------
    >>> import numpy as np
    >>> from tcbviz.tangents import tcb_weights
    >>> w = tcb_weights(np.array([0.0]), np.array([0.5]), np.array([0.0]))
    >>> float(w.a[0, 0]), float(w.b[0, 0]), float(w.c[0, 0]), float(w.d[0, 0])
    (1.5, 0.5, 0.5, 1.5)
    """
    slack = (1.0 - tension)[:, None]
    cont_plus, cont_minus = (1.0 + continuity)[:, None], (1.0 - continuity)[:, None]
    bias_plus, bias_minus = (1.0 + bias)[:, None], (1.0 - bias)[:, None]
    return TCBWeights(
        a=slack * cont_plus * bias_plus,
        b=slack * cont_minus * bias_minus,
        c=slack * cont_minus * bias_plus,
        d=slack * cont_plus * bias_minus,
    )


def eberly(
    chord_prev: FloatArray,
    chord_next: FloatArray,
    delta_prev: FloatArray,
    delta_next: FloatArray,
    w: TCBWeights,
) -> Tangents:
    r"""The note's own rule, eqs (10)–(11): each chord divided by its own time step.

    .. math::

        T^I_i = \tfrac12\left(c\,\frac{P_i - P_{i-1}}{\Delta_{i-1}}
                             + d\,\frac{P_{i+1} - P_i}{\Delta_i}\right),\qquad
        T^O_i = \tfrac12\left(a\,\frac{P_i - P_{i-1}}{\Delta_{i-1}}
                             + b\,\frac{P_{i+1} - P_i}{\Delta_i}\right)

    The speed is continuous at every key where γ = 0. Used by Geometric Tools.
    """
    v_prev = chord_prev / delta_prev[:, None]
    v_next = chord_next / delta_next[:, None]
    return 0.5 * (w.c * v_prev + w.d * v_next), 0.5 * (w.a * v_prev + w.b * v_next)


def kochanek_bartels(
    chord_prev: FloatArray,
    chord_next: FloatArray,
    delta_prev: FloatArray,
    delta_next: FloatArray,
    w: TCBWeights,
) -> Tangents:
    r"""Eqs (8)–(9) as printed, with the number of inbetweens ``N`` proportional to Δ.

    Kochanek and Bartels give per-segment tangents (a local parameter runs 0…1 over each
    segment); dividing each by the length of the segment it is used on gives time units:

    .. math::

        T^I_i = \frac{\Delta_i}{\Delta_{i-1}}\,\frac{c\,(P_i - P_{i-1}) + d\,(P_{i+1} - P_i)}
                {\Delta_{i-1} + \Delta_i},\qquad
        T^O_i = \frac{\Delta_{i-1}}{\Delta_i}\,\frac{a\,(P_i - P_{i-1}) + b\,(P_{i+1} - P_i)}
                {\Delta_{i-1} + \Delta_i}

    The note's objection holds: with γ = 0 the outgoing speed is :math:`(\Delta_{i-1} /
    \Delta_i)^2` times the incoming one, so the speed jumps wherever the steps differ.
    """
    span_ = (delta_prev + delta_next)[:, None]
    ratio = (delta_next / delta_prev)[:, None]
    incoming = ratio * (w.c * chord_prev + w.d * chord_next) / span_
    outgoing = (w.a * chord_prev + w.b * chord_next) / (ratio * span_)
    return incoming, outgoing


def span(
    chord_prev: FloatArray,
    chord_next: FloatArray,
    delta_prev: FloatArray,
    delta_next: FloatArray,
    w: TCBWeights,
) -> Tangents:
    r"""The inbetween adjustment of eqs (8)–(9) with the two factors swapped, as shipped.

    .. math::

        T^I_i = \frac{c\,(P_i - P_{i-1}) + d\,(P_{i+1} - P_i)}{\Delta_{i-1} + \Delta_i},\qquad
        T^O_i = \frac{a\,(P_i - P_{i-1}) + b\,(P_{i+1} - P_i)}{\Delta_{i-1} + \Delta_i}

    The chords are divided by the whole span ``t[i+1] - t[i-1]``. Used by the LightWave SDK,
    VTK's ``vtkKochanekSpline`` and Doom 3.
    """
    span_ = (delta_prev + delta_next)[:, None]
    return (
        (w.c * chord_prev + w.d * chord_next) / span_,
        (w.a * chord_prev + w.b * chord_next) / span_,
    )


def barry_goldman(
    chord_prev: FloatArray,
    chord_next: FloatArray,
    delta_prev: FloatArray,
    delta_next: FloatArray,
    w: TCBWeights,
) -> Tangents:
    r"""Each one-sided velocity weighted by the other side's time step.

    .. math::

        T^I_i = \frac{c\,\Delta_i\,v_{i-1} + d\,\Delta_{i-1}\,v_i}{\Delta_{i-1} + \Delta_i},
        \qquad
        T^O_i = \frac{a\,\Delta_i\,v_{i-1} + b\,\Delta_{i-1}\,v_i}{\Delta_{i-1} + \Delta_i},
        \qquad v_{i-1} = \frac{P_i - P_{i-1}}{\Delta_{i-1}},\; v_i = \frac{P_{i+1} - P_i}{\Delta_i}

    With τ = γ = β = 0 this is the tangent that the Barry–Goldman pyramid gives a
    non-uniform Catmull–Rom spline. Used by the ``splines`` package.
    """
    span_ = (delta_prev + delta_next)[:, None]
    weighted_prev = chord_prev * (delta_next / delta_prev)[:, None]
    weighted_next = chord_next * (delta_prev / delta_next)[:, None]
    return (
        (w.c * weighted_prev + w.d * weighted_next) / span_,
        (w.a * weighted_prev + w.b * weighted_next) / span_,
    )


Rule = Callable[[FloatArray, FloatArray, FloatArray, FloatArray, TCBWeights], Tangents]

#: The tangent rules by the name :class:`~tcbviz.TCBSpline` takes as ``rule``.
RULES: dict[str, Rule] = {
    "eberly": eberly,
    "kochanek-bartels": kochanek_bartels,
    "span": span,
    "barry-goldman": barry_goldman,
}


def match_speed(incoming: FloatArray, outgoing: FloatArray) -> Tangents:
    r"""Rescale each key's tangent pair to a common length, the note's eqs (12)–(13).

    .. math::

        V^I_i = \frac{2\,|T^O_i|}{|T^I_i| + |T^O_i|}\,T^I_i,\qquad
        V^O_i = \frac{2\,|T^I_i|}{|T^I_i| + |T^O_i|}\,T^O_i

    Both results have length :math:`2|T^I||T^O| / (|T^I| + |T^O|)`, the harmonic mean of the
    two lengths, so the speed is continuous at the key while the directions are kept. A pair
    of zero vectors stays zero.

    Parameters
    ----------
    incoming, outgoing : ndarray, shape (n, d)

    Returns
    -------
    (ndarray, ndarray)
        The matched ``(incoming, outgoing)``, shape ``(n, d)`` each.
    """
    len_in = np.linalg.norm(incoming, axis=1, keepdims=True)
    len_out = np.linalg.norm(outgoing, axis=1, keepdims=True)
    total = len_in + len_out
    safe = np.where(total > 0.0, total, 1.0)
    return 2.0 * len_out / safe * incoming, 2.0 * len_in / safe * outgoing
