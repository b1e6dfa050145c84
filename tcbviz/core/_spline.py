r"""The Kochanek–Bartels (TCB) spline: validation, tangents, Hermite segments, evaluation."""

from __future__ import annotations

import inspect
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tcbviz.core import _validate
from tcbviz.core._ends import END_CONDITIONS, apply_end_condition, neighbours
from tcbviz.core._hermite_spline import HermiteSpline, _frozen, _overflow
from tcbviz.core._tangents import RULES, match_speed, tcb_weights

FloatArray = NDArray[np.float64]
Ends = str | tuple[ArrayLike, ArrayLike]


class TCBSpline(HermiteSpline):
    r"""A Kochanek–Bartels (tension, continuity, bias) cubic spline through key frames.

    Parameters
    ----------
    points : array_like, shape (n, d)
        Key positions :math:`P_i`: ``n >= 2`` keys of ``d >= 1`` coordinates.
    times : array_like, shape (n,), optional
        Key times :math:`t_i`, strictly increasing; default ``0, 1, ..., n-1``. With
        ``ends="closed"`` shape ``(n + 1,)``: the last entry is when the loop returns to
        ``points[0]``; default ``0, 1, ..., n``.
    tension, continuity, bias : float or array_like, shape (n,)
        τ, γ and β, one value for all keys or one per key, each in [-1, 1]. Default 0
        (Catmull–Rom).
    rule : {"eberly", "kochanek-bartels", "span", "barry-goldman"}
        How tangents account for non-uniform key times (see :data:`tcbviz.RULES`). All
        four agree when the steps are equal: they give the note's eqs (6)–(7) for unit steps,
        and those divided by the step Δ for a step Δ.
    match_speed : bool
        Rescale each key's incoming and outgoing tangents to a common length, eqs (12)–(13).
    ends : {"natural", "duplicate", "reflect", "closed"} or (start_tangent, end_tangent)
        End condition (see :data:`tcbviz.END_CONDITIONS`), or the outgoing tangent at the first key and
        the incoming tangent at the last key, each of shape ``(d,)``, in time units.

    Attributes
    ----------
    points : ndarray, shape (n, d)
    times : ndarray, shape (n,) or (n + 1,)
    tension, continuity, bias : ndarray, shape (n,)
        Read-only, one value per key.
    rule : str
        The rule the tangents were computed with (a key of :data:`tcbviz.RULES`).
    ends : str
        The end condition: ``"natural"``, ``"duplicate"``, ``"reflect"``, ``"closed"``, or
        ``"tangents"`` where the end tangents were given.
    match_speed : bool
        Whether eqs (12)–(13) rescaled the tangents.
    incoming, outgoing : ndarray, shape (n, d)
        :math:`T^I_i` and :math:`T^O_i` in time units (dX/dt), exactly as they enter eq (1).
        On an open curve ``incoming[0]`` and ``outgoing[-1]`` are not used.
    coefficients : ndarray, shape (4, m, d)
        :math:`A, B, C, D` of eq (1) for each of the ``m`` segments (``n - 1``, or ``n``
        when closed), in powers of the local parameter :math:`s = (t - t_i)/\Delta_i`.

    Raises
    ------
    TypeError
        If an input is of the wrong kind (not real numbers, ``rule`` not a string, ...).
    ValueError
        If an input has the wrong shape, is not finite, has times that do not increase
        strictly, has a parameter outside [-1, 1] or names an unknown rule or end condition.

    See Also
    --------
    tcbviz.RULES : the four rules and eqs (12)–(13).
    scipy.interpolate.CubicHermiteSpline : a Hermite spline with one tangent per key.

    Notes
    -----
    The tangents at key ``i`` combine the chords to its neighbours with the weights of
    eqs (6)–(7); ``rule`` says how the time steps enter (eqs 8–11). Segment ``i`` is the
    cubic Hermite curve of eq (1) from :math:`(P_i, T^O_i)` to :math:`(P_{i+1}, T^I_{i+1})`.
    Segments are half-open, :math:`[t_i, t_{i+1})`, the last one closed, so the derivative
    at an interior key is the outgoing one.

    Examples
    --------
    >>> import numpy as np
    >>> from tcbviz import TCBSpline
    >>> spline = TCBSpline([[0, 0], [1, 1], [3, 0]], times=[0, 1, 4])
    >>> spline.outgoing[1].round(4).tolist()
    [0.8333, 0.3333]
    >>> bool(np.allclose(spline([0.0, 1.0, 4.0]), [[0, 0], [1, 1], [3, 0]]))
    True
    >>> spline.derivative(1.0).round(4).tolist()
    [0.8333, 0.3333]
    """

    def __init__(
        self,
        points: ArrayLike,
        times: ArrayLike | None = None,
        *,
        tension: ArrayLike = 0.0,
        continuity: ArrayLike = 0.0,
        bias: ArrayLike = 0.0,
        rule: str = "eberly",
        match_speed: bool = False,
        ends: Ends = "natural",
    ) -> None:
        self._assemble(*self._keys(points, times, tension, continuity, bias, rule, match_speed, ends))

    def _keys(
        self,
        points: ArrayLike,
        times: ArrayLike | None,
        tension: ArrayLike,
        continuity: ArrayLike,
        bias: ArrayLike,
        rule: str,
        match_speed: bool,
        ends: Ends,
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
        """Validate the keys and dials, choose the scales and compute the tangents: the
        arguments of :meth:`_assemble`, which builds eq (1)'s segments from them."""
        self.rule = _validate.as_choice(rule, "rule", tuple(RULES))
        self.match_speed = _validate.as_flag(match_speed, "match_speed")
        points_ = _validate.as_points(points)
        n, dim = points_.shape
        self.ends, end_tangents = _validate.as_ends(ends, END_CONDITIONS, dim)
        closed = self.ends == "closed"
        times_ = _validate.as_times(
            times, n + 1 if closed else n, hint=" (n + 1 entries for a closed curve)" * closed
        )
        self.tension = _frozen(_validate.as_parameter(tension, "tension", n))
        self.continuity = _frozen(_validate.as_parameter(continuity, "continuity", n))
        self.bias = _frozen(_validate.as_parameter(bias, "bias", n))

        # Work on points scaled by 2**-exponent and times by 2**-time_exponent (both exact), so
        # that nothing overflows or underflows where the curve itself is representable.
        unit = self._prepare(points_, times_, end_tangents)
        with np.errstate(over="ignore", invalid="ignore", divide="ignore", under="ignore"):
            incoming, outgoing = self._tangents(unit, times_, end_tangents, self._exponent)
        return points_, times_, unit, incoming, outgoing

    def _tangents(
        self,
        points: FloatArray,
        times: FloatArray,
        end_tangents: tuple[FloatArray, FloatArray] | None,
        exponent: int = 0,
    ) -> tuple[FloatArray, FloatArray]:
        """Tangents at every key: the rule, then eqs (12)–(13), then the end condition.

        ``points`` are the key positions divided by ``2**exponent``; so are the tangents
        returned, and given end tangents are scaled alike.
        """
        around = neighbours(points, times, self.ends)
        weights = tcb_weights(self.tension, self.continuity, self.bias)
        incoming, outgoing = RULES[self.rule](around, weights)
        if self.match_speed:
            incoming, outgoing = match_speed(incoming, outgoing)
        given = None if end_tangents is None else tuple(np.ldexp(v, -exponent) for v in end_tangents)
        return apply_end_condition(incoming, outgoing, points, times, self.ends, given)

    def __repr__(self) -> str:
        n, d = self.points.shape
        return (
            f"TCBSpline(<{n} keys in {d}-D over [{self.times[0]:g}, {self.times[-1]:g}]>, "
            f"rule={self.rule!r}, ends={self.ends!r}, match_speed={self.match_speed})"
        )


#: TCBSpline's arguments, with their defaults: tangents_first takes the same.
_ARGUMENTS = inspect.signature(TCBSpline.__init__)


def tangents_first(*args: Any, **options: Any) -> tuple[FloatArray, FloatArray, Callable[[], TCBSpline]]:
    """:class:`TCBSpline` in two steps, for a caller that may need only the tangents:
    ``(incoming, outgoing, build)``, the spline's tangents to the bit, and a function that
    builds the spline itself (eq 1's segments) when called. The arguments are TCBSpline's.

    Raises ValueError where the spline would for its keys or dials, or tangents that
    overflow float64; ``build()`` raises it where the segments overflow.
    """
    bound = _ARGUMENTS.bind(None, *args, **options)  # TypeError for an unknown argument
    bound.apply_defaults()
    _, *arguments = bound.arguments.values()  # self, then _keys's parameters in its order
    spline = TCBSpline.__new__(TCBSpline)
    keys = spline._keys(*arguments)
    with np.errstate(over="ignore"):  # scaled back as _assemble scales them
        incoming, outgoing = (np.ldexp(x, spline._exponent) for x in keys[3:])
    if not (np.isfinite(incoming).all() and np.isfinite(outgoing).all()):
        raise _overflow("tangents", keys[0], np.diff(keys[1]))

    def build() -> TCBSpline:
        spline._assemble(*keys)
        return spline

    return incoming, outgoing, build
