r"""The Kochanek–Bartels (TCB) spline: validation, tangents, Hermite segments, evaluation."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import PPoly

try:  # PPoly's compiled kernel, called directly by TCBSpline.derivative for large t
    from scipy.interpolate._ppoly import evaluate as _evaluate
except ImportError:  # pragma: no cover - another scipy layout: PPoly.__call__ does it all
    _evaluate = None

from tcbviz import _validate
from tcbviz.along import AlongTheCurve
from tcbviz.ends import END_CONDITIONS, apply_end_condition, neighbours
from tcbviz.hermite import hermite_coefficients, power_coefficients
from tcbviz.tangents import RULES, match_speed, tcb_weights

__all__ = ["TCBSpline"]

FloatArray = NDArray[np.float64]
Ends = str | tuple[ArrayLike, ArrayLike]


def _frozen(array: FloatArray) -> FloatArray:
    array.setflags(write=False)
    return array


#: Points whose largest magnitude lies within 2**±256, and time steps within 2**±64, are used
#: as given; others are first scaled by a power of two (exact), so that no chord, tangent or
#: power coefficient (D/Δ³ with Δ up to 1e300 underflowed to 0, and gave NaN) leaves float64.
_POINT_LIMIT = 256
_STEP_LIMIT = 64
#: From this many evaluation times on, PPoly's compiled kernel is called directly.
_DIRECT = 256


def _binary_exponent(values: FloatArray, limit: int) -> int:
    """The power of two by which to divide ``values`` so that their largest magnitude is ~1.

    Zero when it already lies within ``2**±limit``: a power of two commutes exactly with
    every operation of the evaluator, so the result is the same to the last bit either way,
    but skipping it saves a multiplication on every evaluation.
    """
    largest = float(np.abs(values).max())
    exponent = int(np.frexp(largest)[1]) if largest > 0.0 else 0
    return exponent if abs(exponent) > limit else 0


def _derivative_bounds(power: FloatArray, delta: FloatArray) -> FloatArray:
    """For orders 0–3, an upper bound of |derivative| on every segment (any coordinate).

    Horner's partial sums are bounded by the same sums of absolute values, so an order whose
    bound is finite cannot overflow during evaluation either.
    """
    magnitude = np.abs(power)  # (4, m, d), highest power first: c3 x^3 + c2 x^2 + c1 x + c0
    h = delta[:, None]
    with np.errstate(over="ignore", invalid="ignore"):
        c3, c2, c1, c0 = magnitude
        bounds = [
            c0 + h * (c1 + h * (c2 + h * c3)),
            c1 + h * (2 * c2 + h * 3 * c3),
            2 * c2 + h * 6 * c3,
            6 * c3,
        ]
    return np.array([np.nan_to_num(b, nan=np.inf).max() for b in bounds])


class TCBSpline(AlongTheCurve):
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
        How tangents account for non-uniform key times (see :mod:`tcbviz.tangents`). All
        four give the note's eqs (6)–(7) when the times are uniform.
    match_speed : bool
        Rescale each key's incoming and outgoing tangents to a common length, eqs (12)–(13).
    ends : {"natural", "duplicate", "reflect", "closed"} or (start_tangent, end_tangent)
        End condition (see :mod:`tcbviz.ends`), or the outgoing tangent at the first key and
        the incoming tangent at the last key, each of shape ``(d,)``, in time units.

    Attributes
    ----------
    points : ndarray, shape (n, d)
    times : ndarray, shape (n,) or (n + 1,)
    tension, continuity, bias : ndarray, shape (n,)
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
    tcbviz.tangents : the four rules and eqs (12)–(13).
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

        delta = np.diff(times_)
        # Work on points scaled by 2**-exponent and times by 2**-time_exponent (both exact), so
        # that nothing overflows or underflows where the curve itself is representable; the
        # tangents and coefficients reported are scaled back.
        self._exponent = _binary_exponent(points_, _POINT_LIMIT)
        self._time_exponent = _binary_exponent(delta, _STEP_LIMIT)
        unit = np.ldexp(points_, -self._exponent)
        with np.errstate(over="ignore", invalid="ignore", divide="ignore", under="ignore"):
            incoming, outgoing = self._tangents(unit, times_, end_tangents, self._exponent)
            loop = np.vstack([unit, unit[:1]]) if closed else unit
            arriving = np.vstack([incoming, incoming[:1]]) if closed else incoming
            coefficients = hermite_coefficients(
                loop[:-1], loop[1:], outgoing[: len(delta)], arriving[1:], delta
            )
            unit_delta = np.ldexp(delta, -self._time_exponent)
            power = power_coefficients(coefficients, unit_delta)
            incoming, outgoing, coefficients = (
                np.ldexp(x, self._exponent) for x in (incoming, outgoing, coefficients)
            )
        for what, values in (
            ("tangents", np.concatenate([incoming, outgoing])),
            ("segment coefficients", np.concatenate([coefficients.ravel(), power.ravel()])),
        ):
            if not np.isfinite(values).all():  # finite input can still overflow float64
                raise ValueError(
                    f"the {what} overflow float64: points up to {np.abs(points_).max():.3g} over "
                    f"time steps from {delta.min():.3g} to {delta.max():.3g}; rescale the points "
                    "or the times"
                )
        self.points = _frozen(points_)
        self.times = _frozen(times_)
        self.incoming = _frozen(incoming)
        self.outgoing = _frozen(outgoing)
        self.coefficients = _frozen(coefficients)
        # Which derivative orders can overflow float64 on evaluation (checked only for those).
        with np.errstate(over="ignore"):
            self._may_overflow = tuple(
                bool(not np.isfinite(np.ldexp(bound, self._scale(order))))
                for order, bound in enumerate(_derivative_bounds(power, unit_delta))
            )
        # Two real coordinates per point in one PPoly: scipy finds each time's segment once
        # and runs its compiled loop over the columns (measured faster than complex packing).
        self._ppoly = PPoly(power, np.ldexp(times_, -self._time_exponent), extrapolate=False)
        self._arc_table: Any = None  # the arc-length table, built on first use

    def _scale(self, order: int) -> int:
        """The power of two that maps the internal PPoly's derivative of ``order`` to ours."""
        return self._exponent - self._time_exponent * order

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
        incoming, outgoing = RULES[self.rule](*around, weights)
        if self.match_speed:
            incoming, outgoing = match_speed(incoming, outgoing)
        given = None if end_tangents is None else tuple(np.ldexp(v, -exponent) for v in end_tangents)
        return apply_end_condition(incoming, outgoing, points, times, self.ends, given)

    @property
    def domain(self) -> tuple[float, float]:
        """The time range ``(times[0], times[-1])`` over which the curve is defined."""
        return float(self.times[0]), float(self.times[-1])

    @property
    def dim(self) -> int:
        """The number of coordinates ``d`` of each point."""
        return int(self.points.shape[1])

    def __call__(self, t: ArrayLike) -> FloatArray:
        """Position at times ``t``.

        Parameters
        ----------
        t : array_like
            Times within :attr:`domain`, any shape.

        Returns
        -------
        ndarray, shape t.shape + (d,)

        Raises
        ------
        ValueError
            If a time is not finite or lies outside :attr:`domain`.
        TypeError
            If ``t`` is not real numbers.
        """
        return self.derivative(t, order=0)

    def derivative(self, t: ArrayLike, order: int = 1) -> FloatArray:
        """Derivative of the given order with respect to time, at times ``t``.

        Parameters
        ----------
        t : array_like
            Times within :attr:`domain`, any shape.
        order : {1, 2, 3} or 0
            1 for velocity dX/dt, 2 for acceleration, 3 for jerk; 0 gives the position.

        Returns
        -------
        ndarray, shape t.shape + (d,)
            At an interior key the value of the segment that starts there (the outgoing
            side); at the last key the value of the last segment.

        Raises
        ------
        ValueError
            If ``order`` is not 0, 1, 2 or 3, a time is not finite or outside
            :attr:`domain`, or the derivative exceeds float64 there (finite input never
            gives ``inf``).
        TypeError
            If ``order`` is not an integer or ``t`` is not real numbers.
        """
        order = _validate.as_order(order, 3)
        start, stop = float(self.times[0]), float(self.times[-1])
        t_ = _validate.as_query_times(t, start, stop)
        if self._time_exponent:
            values = self._ppoly(np.ldexp(t_, -self._time_exponent), nu=int(order))
        elif _evaluate is not None and t_.size > _DIRECT:
            # PPoly's compiled kernel without PPoly.__call__'s copies and reshapes (t_ is a
            # checked float64 array: the range check above is the only pass over it)
            ppoly = self._ppoly
            coefficients = ppoly.c.reshape(ppoly.c.shape[0], ppoly.c.shape[1], -1)
            out = np.empty((t_.size, coefficients.shape[2]))
            _evaluate(coefficients, ppoly.x, np.ascontiguousarray(t_).reshape(-1), int(order), False, out)
            values = out.reshape((*t_.shape, coefficients.shape[2]))
        else:
            values = self._ppoly(t_, nu=int(order))
        if self._scale(order):
            with np.errstate(over="ignore"):
                values = np.ldexp(values, self._scale(order))
        if self._may_overflow[order] and not np.isfinite(values).all():
            what = ("position", "velocity", "acceleration", "jerk")[order]
            index = tuple(np.argwhere(~np.isfinite(values).all(axis=-1))[0]) if t_.ndim else ()
            at = f"t[{', '.join(map(str, index))}]" if index else "t"
            raise ValueError(
                f"the {what} (order {order}) overflows float64 at {at}={float(t_[index])!r}; "
                f"rescale the points or the times"
            )
        return values

    def __repr__(self) -> str:
        n, d = self.points.shape
        return (
            f"TCBSpline(<{n} keys in {d}-D over [{self.times[0]:g}, {self.times[-1]:g}]>, "
            f"rule={self.rule!r}, ends={self.ends!r}, match_speed={self.match_speed})"
        )
