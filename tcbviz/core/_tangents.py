r"""Tangent rules of Kochanek–Bartels splines, one small vectorised function each.

Every rule takes one :class:`~tcbviz.core.Neighbours` value, which holds for each key
``i`` the chords to its neighbours ``chord_prev = P[i] - P[i-1]`` and
``chord_next = P[i+1] - P[i]`` and the time steps ``delta_prev = t[i] - t[i-1]`` and
``delta_next = t[i+1] - t[i]`` (:func:`tcbviz.core.neighbours` builds it under an end
condition), and the keys' TCB weights (:func:`tcb_weights`), and returns the
``(incoming, outgoing)`` tangents in time units (dX/dt), the quantities that enter the note's
eq (1).

With uniform unit time steps every rule reduces to the note's eqs (6)–(7).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from tcbviz.core._ends import Neighbours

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
    >>> from tcbviz.core._tangents import tcb_weights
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


def _velocities(nb: Neighbours) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    r"""One-sided velocities and each step's share of the span, free of spurious overflow.

    Returns :math:`v_{i-1} = (P_i - P_{i-1})/\Delta_{i-1}`, :math:`v_i = (P_{i+1} - P_i)/\Delta_i`
    and the shares :math:`\Delta_{i-1}/(\Delta_{i-1} + \Delta_i)` and
    :math:`\Delta_i/(\Delta_{i-1} + \Delta_i)`, shaped ``(n, 1)``. The shares are formed from
    the ratio of the steps, never from their sum, and lie in [0, 1], so every rule below is
    a sum of velocities times factors of at most 1: no intermediate overflows or underflows
    where the tangent itself is representable.
    """
    v_prev = nb.chord_prev / nb.delta_prev[:, None]
    v_next = nb.chord_next / nb.delta_next[:, None]
    share_prev = (1.0 / (1.0 + nb.delta_next / nb.delta_prev))[:, None]
    share_next = (1.0 / (1.0 + nb.delta_prev / nb.delta_next))[:, None]
    return v_prev, v_next, share_prev, share_next


def eberly(nb: Neighbours, w: TCBWeights) -> Tangents:
    r"""The note's own rule, eqs (10)–(11): each chord divided by its own time step.

    .. math::

        T^I_i = \tfrac12\left(c\,\frac{P_i - P_{i-1}}{\Delta_{i-1}}
                             + d\,\frac{P_{i+1} - P_i}{\Delta_i}\right),\qquad
        T^O_i = \tfrac12\left(a\,\frac{P_i - P_{i-1}}{\Delta_{i-1}}
                             + b\,\frac{P_{i+1} - P_i}{\Delta_i}\right)

    The mean of the two one-sided velocities. The speed is continuous at every key where
    γ = 0. Used by the Geometric Tools Library (``GTL/Mathematics/Curves/TCBSplineCurve.h``,
    version 0.0.2025.01.28).
    """
    v_prev = nb.chord_prev / nb.delta_prev[:, None]
    v_next = nb.chord_next / nb.delta_next[:, None]
    return 0.5 * (w.c * v_prev + w.d * v_next), 0.5 * (w.a * v_prev + w.b * v_next)


def kochanek_bartels(nb: Neighbours, w: TCBWeights) -> Tangents:
    r"""The note's eqs (8)–(9) in the per-segment reading, with inbetweens ``N`` ∝ Δ.

    Read as Kochanek and Bartels built their curves, the tangents are per unit of a local
    parameter running 0…1 over each segment; dividing each by the length of the segment it
    is used on gives time units:

    .. math::

        T^I_i = \frac{\Delta_i}{\Delta_{i-1}}\,\frac{c\,(P_i - P_{i-1}) + d\,(P_{i+1} - P_i)}
                {\Delta_{i-1} + \Delta_i},\qquad
        T^O_i = \frac{\Delta_{i-1}}{\Delta_i}\,\frac{a\,(P_i - P_{i-1}) + b\,(P_{i+1} - P_i)}
                {\Delta_{i-1} + \Delta_i}

    With γ = 0 the outgoing speed is :math:`(\Delta_{i-1}/\Delta_i)^2` times the incoming
    one, so the speed jumps wherever the steps differ. (Read as time derivatives, the note's
    own convention, the same equations give the ratio :math:`\Delta_{i-1}/\Delta_i`.) No
    shipping tool we know of uses this rule; :func:`span` is the same adjustment with its
    two factors assigned the other way round.
    """
    v_prev, v_next, share_prev, share_next = _velocities(nb)
    ratio = (nb.delta_next / nb.delta_prev)[:, None]
    incoming = share_next * (w.c * v_prev + w.d * ratio * v_next)
    outgoing = share_prev * (w.a * v_prev / ratio + w.b * v_next)
    return incoming, outgoing


def span(nb: Neighbours, w: TCBWeights) -> Tangents:
    r"""The inbetween adjustment of eqs (8)–(9) with the two factors swapped, as shipped.

    .. math::

        T^I_i = \frac{c\,(P_i - P_{i-1}) + d\,(P_{i+1} - P_i)}{\Delta_{i-1} + \Delta_i},\qquad
        T^O_i = \frac{a\,(P_i - P_{i-1}) + b\,(P_{i+1} - P_i)}{\Delta_{i-1} + \Delta_i}

    The chords are divided by the whole span ``t[i+1] - t[i-1]``: with τ = γ = β = 0, the
    slope of the secant over both steps. Used by VTK's ``vtkKochanekSpline`` (matched by the
    oracle tests), the LightWave SDK's ``envelope.c``, Doom 3's ``idCurve_KochanekBartelsSpline``
    and Geometric Tools Engine 6.0.2022.
    """
    v_prev, v_next, share_prev, share_next = _velocities(nb)
    return (
        w.c * share_prev * v_prev + w.d * share_next * v_next,
        w.a * share_prev * v_prev + w.b * share_next * v_next,
    )


def barry_goldman(nb: Neighbours, w: TCBWeights) -> Tangents:
    r"""Each one-sided velocity weighted by the other side's time step.

    .. math::

        T^I_i = \frac{c\,\Delta_i\,v_{i-1} + d\,\Delta_{i-1}\,v_i}{\Delta_{i-1} + \Delta_i},
        \qquad
        T^O_i = \frac{a\,\Delta_i\,v_{i-1} + b\,\Delta_{i-1}\,v_i}{\Delta_{i-1} + \Delta_i},
        \qquad v_{i-1} = \frac{P_i - P_{i-1}}{\Delta_{i-1}},\; v_i = \frac{P_{i+1} - P_i}{\Delta_i}

    With τ = γ = β = 0 this is the velocity at :math:`t_i` of the parabola through the three
    keys, the tangent that the Barry–Goldman pyramid gives a non-uniform Catmull–Rom
    spline. Used by the ``splines`` package (matched by the oracle tests).
    """
    v_prev, v_next, share_prev, share_next = _velocities(nb)
    return (
        w.c * share_next * v_prev + w.d * share_prev * v_next,
        w.a * share_next * v_prev + w.b * share_prev * v_next,
    )


def unadjusted(nb: Neighbours, w: TCBWeights) -> Tangents:
    r"""Eqs (6)–(7) applied to uneven times unchanged: the baseline no rule should be.

    .. math::

        T^I_i = \tfrac12\,(c\,(P_i - P_{i-1}) + d\,(P_{i+1} - P_i)),\qquad
        T^O_i = \tfrac12\,(a\,(P_i - P_{i-1}) + b\,(P_{i+1} - P_i))

    per unit of time, whatever the time steps. It does not even reproduce a constant
    velocity at uneven times (see the docs' motion table), and it is not one of
    :data:`tcbviz.RULES`: it is here to show what the four rules correct.
    """
    return 0.5 * (w.c * nb.chord_prev + w.d * nb.chord_next), 0.5 * (
        w.a * nb.chord_prev + w.b * nb.chord_next
    )


Rule = Callable[[Neighbours, TCBWeights], Tangents]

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
    len_in, len_out = lengths(incoming), lengths(outgoing)
    longest = np.maximum(len_in, len_out)
    scale = np.where(longest > 0.0, longest, 1.0)  # a pair of zero vectors stays zero
    rel_in, rel_out = len_in / scale, len_out / scale  # in [0, 1]: the sum cannot overflow
    total = np.where(longest > 0.0, rel_in + rel_out, 2.0)
    return 2.0 * rel_out / total * incoming, 2.0 * rel_in / total * outgoing


def lengths(vectors: FloatArray) -> FloatArray:
    """Euclidean length of each row, shape ``(n, 1)``, exact to rounding across the float range.

    ``np.linalg.norm`` squares the components, so rows near 1e-170 underflow to length 0 and
    rows near 1e155 overflow to inf. Dividing each row by its largest component first keeps
    the squares in [0, d] (the scaled norm of LAPACK's ``dnrm2``).
    """
    largest = np.abs(vectors).max(axis=1, keepdims=True)
    safe = np.where(largest > 0.0, largest, 1.0)
    return largest * np.sqrt(np.sum((vectors / safe) ** 2, axis=1, keepdims=True))
