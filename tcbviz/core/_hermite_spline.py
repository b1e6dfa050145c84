r"""Piecewise cubic Hermite curves, eq (1): segments from keys and one-sided tangents, evaluation.

:class:`HermiteSpline` is a curve through key frames with the incoming and outgoing tangent
of every key given; :class:`~tcbviz.TCBSpline` is the one whose tangents follow from the
neighbouring keys by the note's eqs (6)–(13). Both evaluate the same way, through scipy's
compiled ``PPoly``, and both convert exactly to what other tools store: Hermite key tables
(:meth:`HermiteSpline.hermite_keys`, glTF's ``CUBICSPLINE``, Unity's and Unreal's keys) and
cubic Bézier control points (:meth:`HermiteSpline.bezier`, SVG paths, Blender F-curves).
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tcbviz.core import _validate
from tcbviz.core._along import AlongTheCurve
from tcbviz.core._hermite import hermite_coefficients, power_coefficients

FloatArray = NDArray[np.float64]


def _frozen(array: FloatArray) -> FloatArray:
    array.setflags(write=False)
    return array


#: Points whose largest magnitude lies within 2**±256, and time steps within 2**±64, are used
#: as given; others are first scaled by a power of two (exact), so that no chord, tangent or
#: power coefficient (D/Δ³ with Δ up to 1e300 underflowed to 0, and gave NaN) leaves float64.
_POINT_LIMIT = 256
_STEP_LIMIT = 64
#: The largest finite float64: what an infinite derivative bound counts as (``np.nan_to_num``).
_LARGEST = float(np.finfo(np.float64).max)


def _ppoly_class() -> Any:
    """scipy's PPoly, imported when the first spline is built: importing tcbviz (as every
    pytest run with the plugin does) then costs no scipy."""
    from scipy.interpolate import PPoly

    return PPoly


def _kernel() -> Any:
    """PPoly's compiled kernel, called directly by derivative() for large t (None where
    another scipy lays its modules out otherwise: PPoly.__call__ then does it all)."""
    try:
        from scipy.interpolate._ppoly import evaluate
    except ImportError:  # pragma: no cover
        return None
    return evaluate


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
    # Each order's largest bound, as np.nan_to_num(bound, nan=inf).max() gives it (an inf
    # bound counts as the largest finite float, a NaN as inf), in one reduction for all four.
    largest = np.stack(bounds).reshape(4, -1).max(axis=1)
    return np.where(np.isnan(largest), np.inf, np.where(np.isinf(largest), _LARGEST, largest))


def _overflow(what: str, points: FloatArray, delta: FloatArray) -> ValueError:
    """The error for tangents or segment coefficients that overflow float64."""
    return ValueError(
        f"the {what} overflow float64: points up to {np.abs(points).max():.3g} over "
        f"time steps from {delta.min():.3g} to {delta.max():.3g}; rescale the points or the times"
    )


class HermiteKeys(NamedTuple):
    """A curve as a key table: one row per key, as glTF, Unity and Unreal store it.

    ``times`` (shape ``(k,)``), ``values``, ``incoming``, ``outgoing`` (shape ``(k, d)``), the
    velocities in dX/dt per unit of time. A closed curve has ``k = n + 1`` rows: the last is
    the return to the first key (its value and incoming tangent are key 0's). The first row's
    incoming and the last row's outgoing tangent are never used and are zero (glTF's rule).
    """

    times: FloatArray
    values: FloatArray
    incoming: FloatArray
    outgoing: FloatArray


class HermiteSpline(AlongTheCurve):
    r"""A piecewise cubic Hermite curve, eq (1), through keys with given one-sided tangents.

    Parameters
    ----------
    points : array_like, shape (n, d)
        Key positions :math:`P_i`, ``n >= 2``.
    times : array_like, shape (n,), or (n + 1,) when closed
        Key times, strictly increasing; a closed curve's last time is its return to
        ``points[0]``. Default ``0, 1, ...``.
    incoming, outgoing : array_like, shape (n, d)
        :math:`T^I_i` and :math:`T^O_i` in dX/dt. On an open curve ``incoming[0]`` and
        ``outgoing[-1]`` are not used.
    closed : bool
        Whether a last segment runs from ``points[-1]`` back to ``points[0]``.

    Attributes
    ----------
    points, times, incoming, outgoing
        As given (``times`` filled in), read-only.
    coefficients : ndarray, shape (4, m, d)
        :math:`A, B, C, D` of eq (1) per segment, in powers of :math:`s = (t - t_i)/\Delta_i`.
    ends : str
        ``"closed"``, or ``"given"`` (the end tangents are as given).
    rule : None
        No tangent rule: :class:`~tcbviz.TCBSpline` sets its own.

    Examples
    --------
    >>> from tcbviz import HermiteSpline
    >>> curve = HermiteSpline([[0, 0], [1, 1]], [0, 2], incoming=[[1, 0], [0, 1]], outgoing=[[1, 0], [0, 1]])
    >>> curve(1.0).tolist()
    [0.75, 0.25]
    """

    rule: str | None = None

    def __init__(
        self,
        points: ArrayLike,
        times: ArrayLike | None = None,
        *,
        incoming: ArrayLike,
        outgoing: ArrayLike,
        closed: bool = False,
    ) -> None:
        closed = _validate.as_flag(closed, "closed")
        points_ = _validate.as_points(points)
        n, dim = points_.shape
        self.ends = "closed" if closed else "given"
        times_ = _validate.as_times(
            times, n + 1 if closed else n, hint=" (n + 1 entries for a closed curve)" * closed
        )
        tangents = [
            _validate.as_tangents(value, name, (n, dim))
            for name, value in (("incoming", incoming), ("outgoing", outgoing))
        ]
        unit = self._prepare(points_, times_, tangents)
        self._assemble(points_, times_, unit, *(np.ldexp(x, -self._exponent) for x in tangents))

    def _prepare(self, points: FloatArray, times: FloatArray, tangents: Any = None) -> FloatArray:
        """Choose the power-of-two scales; return the points divided by ``2**_exponent``.

        Points and time steps far beyond 2**±256 and 2**±64 are scaled by a power of two
        (exact), so that nothing overflows or underflows where the curve itself is
        representable; the tangents and coefficients reported are scaled back. Given
        ``tangents`` (end tangents, or a Hermite curve's) bound the scale too: their reach
        over the longest step, scaled, stays within ``2**_POINT_LIMIT`` like the points, so
        that no coefficient of eq (1) overflows (points near 1e-308 with a tangent of 3 did).
        The scale moves only as far as that needs; it is unchanged for ordinary keys.
        """
        self._exponent = _binary_exponent(points, _POINT_LIMIT)
        if tangents is not None:
            with np.errstate(over="ignore", invalid="ignore"):
                reach = max(float(np.abs(np.asarray(v)).max()) for v in tangents) * float(
                    np.diff(times).max()
                )
            if np.isfinite(reach) and reach > 0.0:  # the scale that keeps the reach within 2**limit
                self._exponent = max(self._exponent, int(np.frexp(reach)[1]) - _POINT_LIMIT)
        self._time_exponent = _binary_exponent(np.diff(times), _STEP_LIMIT)
        return np.ldexp(points, -self._exponent)

    def _assemble(
        self,
        points: FloatArray,
        times: FloatArray,
        unit: FloatArray,
        incoming: FloatArray,
        outgoing: FloatArray,
    ) -> None:
        """Eq (1)'s segments from the (scaled) keys and tangents; the evaluator behind them."""
        closed = self.ends == "closed"
        delta = np.diff(times)
        with np.errstate(over="ignore", invalid="ignore", divide="ignore", under="ignore"):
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
                raise _overflow(what, points, delta)
        self.points = _frozen(points)
        self.times = _frozen(times)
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
        self._ppoly = _ppoly_class()(power, np.ldexp(times, -self._time_exponent), extrapolate=False)
        self._arc_table: Any = None  # the arc-length table, built on first use

    def _scale(self, order: int) -> int:
        """The power of two that maps the internal PPoly's derivative of ``order`` to ours."""
        return self._exponent - self._time_exponent * order

    @property
    def domain(self) -> tuple[float, float]:
        """The time range ``(times[0], times[-1])`` over which the curve is defined."""
        return float(self.times[0]), float(self.times[-1])

    @property
    def dim(self) -> int:
        """The number of coordinates ``d`` of each point."""
        return int(self.points.shape[1])

    def __call__(self, t: ArrayLike, nu: int = 0) -> FloatArray:
        """Position at times ``t``, or (scipy's convention) its derivative of order ``nu``.

        Parameters
        ----------
        t : array_like
            Times within :attr:`~tcbviz.TCBSpline.domain`, any shape.
        nu : {0, 1, 2, 3}
            0 for the position; 1, 2, 3 as :meth:`~tcbviz.TCBSpline.derivative` ``(t, order=nu)``, as
            ``scipy.interpolate.PPoly.__call__(x, nu)`` takes it.

        Returns
        -------
        ndarray, shape t.shape + (d,)

        Raises
        ------
        ValueError
            If a time is not finite or lies outside :attr:`~tcbviz.TCBSpline.domain`, or ``nu`` is not 0-3.
        TypeError
            If ``t`` is not real numbers or ``nu`` is not an integer.
        """
        return self.derivative(t, order=nu)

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
        elif t_.size > _DIRECT and _kernel() is not None:
            # PPoly's compiled kernel without PPoly.__call__'s copies and reshapes (t_ is a
            # checked float64 array: the range check above is the only pass over it)
            ppoly = self._ppoly
            coefficients = ppoly.c.reshape(ppoly.c.shape[0], ppoly.c.shape[1], -1)
            out = np.empty((t_.size, coefficients.shape[2]))
            _kernel()(coefficients, ppoly.x, np.ascontiguousarray(t_).reshape(-1), int(order), False, out)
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

    # -- conversions: the same curve in the terms other tools store ------------------------
    def steps_around(self) -> tuple[FloatArray, FloatArray]:
        """Per key, the duration of the segment arriving at it and of the one leaving it.

        An end key of an open curve gets its only segment's step on both sides; on a closed
        curve key 0's arriving segment is the closing one. Bézier handles sit a third of these
        from their key in time (:func:`tcbviz.plot.handle_segments`).
        """
        n = len(self.points)
        steps = np.diff(self.times)
        if self.ends == "closed":
            return np.roll(steps, 1)[:n], steps[:n]
        return np.concatenate([steps[:1], steps]), np.concatenate([steps, steps[-1:]])

    def hermite_keys(self) -> HermiteKeys:
        """The curve as a key table: time, value, incoming and outgoing velocity per key.

        Exactly the curve (it is eq (1) itself): a reader that evaluates the cubic Hermite
        segment :math:`(P_i, \\Delta_i T^O_i) \to (P_{i+1}, \\Delta_i T^I_{i+1})`, as glTF's
        ``CUBICSPLINE`` interpolation does (glTF 2.0, Appendix C), gets :meth:`~tcbviz.HermiteSpline.__call__`
        back to its float precision. A closed curve gets a closing row (key 0 again, at the
        last time); the unused first incoming and last outgoing velocity are zero.

        Returns
        -------
        HermiteKeys
        """
        values, incoming, outgoing = self.points.copy(), self.incoming.copy(), self.outgoing.copy()
        if self.ends == "closed":
            values = np.vstack([values, values[:1]])
            incoming = np.vstack([incoming, incoming[:1]])
            outgoing = np.vstack([outgoing, np.zeros_like(outgoing[:1])])
        incoming[0] = 0.0
        outgoing[-1] = 0.0
        return HermiteKeys(self.times.copy(), values, incoming, outgoing)

    def bezier(self) -> FloatArray:
        r"""Cubic Bézier control points of every segment, shape ``(m, 4, d)``.

        Segment :math:`i` is the Bézier curve with control points :math:`P_i`,
        :math:`P_i + \tfrac{\Delta_i}{3} T^O_i`, :math:`P_{i+1} - \tfrac{\Delta_i}{3} T^I_{i+1}`,
        :math:`P_{i+1}` in its local parameter :math:`u = (t - t_i)/\Delta_i`: the Hermite
        form of eq (1) rewritten in the Bernstein basis, so the same curve exactly. SVG's
        ``C`` command and Blender's F-curve handles store these. A handle of a curve near
        float64's limit can pass it where the curve does not: it is then ``inf``.
        """
        n = len(self.points)
        m = len(self.times) - 1
        start = self.points[:m]
        stop = self.points[(np.arange(m) + 1) % n]
        third = (np.diff(self.times) / 3.0)[:, None]
        with np.errstate(over="ignore", invalid="ignore"):
            leave = start + third * self.outgoing[:m]
            arrive = stop - third * self.incoming[(np.arange(m) + 1) % n]
        return np.stack([start, leave, arrive, stop], axis=1)

    def __repr__(self) -> str:
        n, d = self.points.shape
        return (
            f"{type(self).__name__}(<{n} keys in {d}-D over [{self.times[0]:g}, {self.times[-1]:g}]>, "
            f"ends={self.ends!r})"
        )
