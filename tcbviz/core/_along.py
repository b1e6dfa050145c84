"""Speed, arc length and motion along a TCB spline: the methods :class:`~tcbviz.TCBSpline`
inherits from :class:`AlongTheCurve` (the numerics are in ``tcbviz.core._arclength``)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tcbviz.core import _validate

FloatArray = NDArray[np.float64]


class AlongTheCurve:
    """Speed and arc length of a spline; mixed into :class:`~tcbviz.TCBSpline`, whose
    ``derivative``, ``coefficients``, ``times``, ``domain``, ``dim`` and power-of-two
    ``_exponent`` it uses."""

    _arc_table: Any = None
    _exponent: int
    times: FloatArray
    coefficients: FloatArray

    def speed(self, t: ArrayLike) -> FloatArray:
        """Speed :math:`|d\\mathbf{X}/dt|` at times ``t``.

        Parameters
        ----------
        t : array_like
            Times within :attr:`domain`, any shape.

        Returns
        -------
        ndarray, shape t.shape
            At an interior key the outgoing speed, as :meth:`derivative` gives it.
        """
        from tcbviz.core._tangents import lengths

        velocity = self.derivative(t, 1)
        flat = velocity.reshape(-1, self.dim)
        return lengths(flat)[:, 0].reshape(velocity.shape[:-1])

    @property
    def _arc(self) -> Any:
        if self._arc_table is None:
            from tcbviz.core._arclength import ArcLength

            self._arc_table = ArcLength(np.ldexp(self.coefficients, -self._exponent), self._exponent)
        return self._arc_table

    @property
    def length(self) -> float:
        """The curve's whole arc length (:meth:`arc_length` at the last time)."""
        return self._arc.total

    def arc_length(self, t: ArrayLike) -> FloatArray:
        r"""Arc length :math:`s(t) = \int_{t_0}^{t} |d\mathbf{X}/dt|\,dt` from the start.

        Computed per segment by Gauss–Legendre quadrature on pieces cut at the minima and
        maxima of the speed and graded towards near-zeros of it (see ``tcbviz.core._arclength``),
        to float64 rounding. ``arc_length(spline.times)`` is the cumulative table at the keys.

        Parameters
        ----------
        t : array_like
            Times within :attr:`domain`, any shape.

        Returns
        -------
        ndarray, shape t.shape

        Raises
        ------
        ValueError, TypeError
            As :meth:`derivative` for bad times.

        Examples
        --------
        >>> from tcbviz import TCBSpline
        >>> line = TCBSpline([[0, 0], [3, 4]])
        >>> float(line.length), line.arc_length([0.0, 0.5]).tolist()
        (5.0, [0.0, 2.5])
        """
        start, stop = self.domain
        t_ = _validate.as_query_times(t, start, stop)
        segment, u = self._locate(t_.reshape(-1))
        return self._arc.at(segment, u).reshape(t_.shape)

    def time_at_length(self, s: ArrayLike) -> FloatArray:
        """The time at which the arc length from the start is ``s``: the inverse of
        :meth:`arc_length`, monotone in ``s``.

        Parameters
        ----------
        s : array_like
            Lengths within ``[0, length]``, any shape. A length within four roundings of
            ``length`` beyond an end (``4 * np.spacing(length)``) is that end: arithmetic on
            the length, such as ``length * k / (n - 1)`` for the last of ``n`` beads, lands
            there.

        Returns
        -------
        ndarray, shape s.shape

        Raises
        ------
        ValueError
            If a length is not finite or further outside ``[0, length]``, or the curve has
            length 0.
        TypeError
            If ``s`` is not real numbers.
        """
        s_ = self._lengths(s)
        segment, u = self._arc.time_at(s_.reshape(-1))
        times = self.times[segment] + u * (self.times[segment + 1] - self.times[segment])
        return np.minimum(times, self.times[-1]).reshape(s_.shape)

    def at_length(self, s: ArrayLike, order: int = 0) -> FloatArray:
        r"""Position, unit tangent or curvature vector at arc length ``s``.

        Parameters
        ----------
        s : array_like
            Lengths within ``[0, length]``, any shape.
        order : {0, 1, 2}
            0: the position; 1: :math:`d\mathbf{X}/ds`, the unit tangent; 2:
            :math:`d^2\mathbf{X}/ds^2`, the curvature vector (towards the centre of curvature,
            of length the curvature).

        Returns
        -------
        ndarray, shape s.shape + (d,)

        Raises
        ------
        ValueError
            As :meth:`time_at_length`; for order 2 also where the speed is zero (the
            curvature is not defined there). At a point of zero speed the unit tangent is the
            direction of the acceleration, the limit of the tangent from after it.
        """
        order = _validate.as_order(order, 2, " for at_length")
        t = self.time_at_length(s)
        if order == 0:
            return self(t)
        from tcbviz.core._tangents import lengths

        v = self.derivative(t, 1)
        flat_v = v.reshape(-1, self.dim)
        speed = lengths(flat_v)
        still = speed[:, 0] == 0
        if order == 1:
            direction = flat_v.copy()
            if still.any():  # the acceleration only where it is needed: at zero speed
                direction[still] = self.derivative(t.reshape(-1)[still], 2)
            return (direction / lengths(direction)).reshape(v.shape)
        if still.any():
            where = float(np.asarray(s, dtype=float).reshape(-1)[int(np.flatnonzero(still)[0])])
            raise ValueError(f"the curvature is not defined where the speed is zero (s={where!r})")
        flat_a = self.derivative(t, 2).reshape(-1, self.dim)
        tangent = flat_v / speed
        normal = flat_a - np.einsum("ij,ij->i", flat_a, tangent)[:, None] * tangent
        return (normal / speed**2).reshape(v.shape)

    def at_constant_speed(self, n: int) -> FloatArray:
        """The times of ``n`` points equally spaced in arc length, the first and last key
        included: where a bead lands when the curve is travelled at constant speed.

        Raises
        ------
        ValueError
            If ``n`` is below 2 or the curve has length 0.
        """
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 2:
            raise ValueError(f"n must be a whole number of at least 2; got {n!r}")
        return self.time_at_length(np.linspace(0.0, self.length, int(n)))

    def motion(self, speed: Any = None, *, duration: float | None = None) -> Any:
        """Travel the curve at a chosen speed: a :class:`~tcbviz.core.Motion`.

        Parameters
        ----------
        speed : float or (times, speeds), optional
            A constant speed (length per unit of the motion's time), or a table of speeds
            at increasing times of the motion, linear in between (Eberly's "moving along a
            curve with specified speed"); the motion lasts until the curve's length is
            covered.
        duration : float, optional
            With no ``speed``: travel the whole curve at constant speed in this time.

        Returns
        -------
        tcbviz.core.Motion
        """
        from tcbviz.core._motion import Motion

        return Motion(self, speed=speed, duration=duration)

    def _locate(self, t: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Segment index and local parameter u in [0, 1] of each (checked) time."""
        segment = np.clip(np.searchsorted(self.times, t, side="right") - 1, 0, len(self.times) - 2)
        u = (t - self.times[segment]) / (self.times[segment + 1] - self.times[segment])
        return segment, np.clip(u, 0.0, 1.0)

    def _lengths(self, s: ArrayLike) -> FloatArray:
        """Validate arc lengths: finite reals within [0, length], any shape."""
        total = self.length
        if total == 0.0:
            raise ValueError(
                "the curve has length 0 (every key at one point): no time corresponds to a length"
            )
        return _validate.as_lengths(s, total)
