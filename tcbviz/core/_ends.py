r"""End conditions: the neighbours an end key sees, and the tangents at the ends.

An open curve's first and last keys have one real neighbour each. ``"duplicate"`` and
``"reflect"`` invent the missing neighbour (a phantom key) and let the tangent rule treat the
end key like any other; ``"natural"`` and given end tangents replace the end tangent after
the rule has run; ``"closed"`` joins the last key to the first, so every key is interior.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

#: End conditions by the name :class:`~tcbviz.TCBSpline` takes as ``ends``
#: (or a pair of tangent vectors).
END_CONDITIONS: tuple[str, ...] = ("natural", "duplicate", "reflect", "closed")


class Neighbours(NamedTuple):
    """Chords and time steps from every key to its two neighbours.

    ``chord_prev[i] = P[i] - P[i-1]``, ``chord_next[i] = P[i+1] - P[i]`` (shape ``(n, d)``),
    ``delta_prev[i] = t[i] - t[i-1]``, ``delta_next[i] = t[i+1] - t[i]`` (shape ``(n,)``),
    with the end keys' missing neighbours supplied by the end condition.
    """

    chord_prev: FloatArray
    chord_next: FloatArray
    delta_prev: FloatArray
    delta_next: FloatArray


def neighbours(points: FloatArray, times: FloatArray, ends: str) -> Neighbours:
    """Chords and time steps around every key under an end condition.

    Parameters
    ----------
    points : ndarray, shape (n, d)
    times : ndarray, shape (n,), or (n + 1,) when ``ends == "closed"``
    ends : str
        ``"closed"``: key 0's previous neighbour is key ``n-1``, reached in
        ``times[n] - times[n-1]``. ``"duplicate"``: the phantom neighbour repeats the end
        point, one end step away in time. ``"reflect"``: the phantom neighbour is the end
        point's mirror image of the next point in, ``2 P[0] - P[1]``, one end step away.
        Any other value (``"natural"``, given tangents) gets the ``"reflect"`` phantoms as
        finite placeholders; those end tangents are replaced afterwards.

    Returns
    -------
    Neighbours
    """
    if ends == "closed":
        loop = np.vstack([points, points[:1]])
        chords = np.diff(loop, axis=0)  # chords[i] = P[i+1] - P[i], wrapping
        steps = np.diff(times)  # steps[i] = t[i+1] - t[i], n of them
        return Neighbours(
            chord_prev=np.roll(chords, 1, axis=0),
            chord_next=chords,
            delta_prev=np.roll(steps, 1),
            delta_next=steps,
        )
    chords = np.diff(points, axis=0)
    steps = np.diff(times)
    if ends == "duplicate":
        zero = np.zeros_like(points[:1])
        first_chord, last_chord = zero, zero
    else:  # "reflect", and placeholders for the ends replaced later
        first_chord, last_chord = chords[:1], chords[-1:]
    return Neighbours(
        chord_prev=np.vstack([first_chord, chords]),
        chord_next=np.vstack([chords, last_chord]),
        delta_prev=np.concatenate([steps[:1], steps]),
        delta_next=np.concatenate([steps, steps[-1:]]),
    )


def natural_start(p0: FloatArray, p1: FloatArray, delta: float, incoming1: FloatArray) -> FloatArray:
    r"""Outgoing tangent at the first key that makes the second derivative vanish there.

    From eq (1)'s coefficient :math:`C_0 = 3(P_1 - P_0) - \Delta_0(2T^O_0 + T^I_1) = 0`:

    .. math:: T^O_0 = \tfrac12\left(3\,\frac{P_1 - P_0}{\Delta_0} - T^I_1\right)
    """
    return 0.5 * (3.0 * (p1 - p0) / delta - incoming1)


def natural_end(
    p_prev: FloatArray, p_last: FloatArray, delta: float, outgoing_prev: FloatArray
) -> FloatArray:
    r"""Incoming tangent at the last key that makes the second derivative vanish there.

    From :math:`X''(t_{n-1}) \propto 2C + 6D = 0` on the last segment, the mirror image of
    :func:`natural_start`:

    .. math:: T^I_{n-1} = \tfrac12\left(3\,\frac{P_{n-1} - P_{n-2}}{\Delta_{n-2}}
              - T^O_{n-2}\right)
    """
    return 0.5 * (3.0 * (p_last - p_prev) / delta - outgoing_prev)


def apply_end_condition(
    incoming: FloatArray,
    outgoing: FloatArray,
    points: FloatArray,
    times: FloatArray,
    ends: str,
    given: tuple[FloatArray, FloatArray] | None = None,
) -> tuple[FloatArray, FloatArray]:
    """Set the end keys' tangents for ``ends`` (in place), after the rule and eqs (12)–(13).

    ``"natural"`` puts :func:`natural_start` and :func:`natural_end` on the two ends (with
    two keys, the straight segment's velocity on both); ``"tangents"`` puts the ``given``
    pair; the phantom-key conditions and ``"closed"`` need nothing more (:func:`neighbours`
    did their work). An end key's unused side gets its used side's tangent.
    """
    if ends == "natural":
        delta = np.diff(times)
        if len(points) == 2:  # both ends natural: the straight segment
            incoming[:] = outgoing[:] = (points[1] - points[0]) / delta[0]
        else:
            outgoing[0] = natural_start(points[0], points[1], delta[0], incoming[1])
            incoming[-1] = natural_end(points[-2], points[-1], delta[-1], outgoing[-2])
        incoming[0], outgoing[-1] = outgoing[0], incoming[-1]
    elif given is not None:
        incoming[0] = outgoing[0] = given[0]
        incoming[-1] = outgoing[-1] = given[1]
    return incoming, outgoing
