r"""Travel a TCB curve at a speed you choose, not the one its key times give.

A spline's own parametrisation moves at :math:`|d\mathbf{X}/dt|`, which sags and jumps
(see the speed plots). A *motion* is the same path with a new clock :math:`\tau`: choose the
speed :math:`\sigma(\tau)` along the path, so that the distance covered is
:math:`s(\tau) = \int_0^\tau \sigma`, and the spline time is :math:`t = s^{-1}`'s image
under the arc length, :math:`t(\tau) = \text{time\_at\_length}(s(\tau))`. This is the
construction of Eberly's "Moving Along a Curve with Specified Speed".

Here :math:`\sigma` is a constant, or a table of speeds at increasing motion times, linear in
between; :math:`s(\tau)` is then piecewise quadratic, integrated exactly.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tcbviz.core import _validate

FloatArray = NDArray[np.float64]


class Motion:
    """A path travelled at a chosen speed (see the module docstring).

    Made by :meth:`tcbviz.TCBSpline.motion`.

    Attributes
    ----------
    duration : float
        How long the motion takes to cover the whole curve.
    """

    def __init__(self, spline: Any, *, speed: Any = None, duration: float | None = None) -> None:
        self.spline = spline
        total = spline.length
        if total == 0.0:
            raise ValueError("the curve has length 0 (every key at one point): there is nothing to travel")
        if speed is None:
            if duration is None:
                raise TypeError("motion needs a speed or a duration")
            self.duration = _positive(duration, "duration")
            self._table = None
            self._constant = total / self.duration
            return
        if duration is not None:
            raise TypeError("give a speed or a duration, not both (the speed sets the duration)")
        if isinstance(speed, (int, float, np.floating, np.integer)) and not isinstance(speed, bool):
            self._constant = _positive(speed, "speed")
            self._table = None
            self.duration = total / self._constant
            return
        if not (isinstance(speed, (tuple, list)) and len(speed) == 2):
            raise TypeError("speed must be a number or a pair (times, speeds)")
        given = _validate._real_array(speed[0], "times")
        if given.ndim != 1 or len(given) < 2:
            raise ValueError(f"times must be a list of at least 2 increasing times; got shape {given.shape}")
        times = _validate.as_times(given, len(given))
        speeds = _validate._real_array(speed[1], "speeds")
        if speeds.shape != times.shape:
            raise ValueError(f"speeds must have one value per time, shape {times.shape}; got {speeds.shape}")
        _validate._check_finite(speeds, "speeds")
        if (speeds < 0).any():
            i = int(np.flatnonzero(speeds < 0)[0])
            raise ValueError(f"speeds must not be negative: speeds[{i}]={float(speeds[i])!r}")
        # distance at each table time: the trapezoid rule is exact for a linear speed
        covered = np.concatenate([[0.0], np.cumsum(np.diff(times) * (speeds[1:] + speeds[:-1]) / 2)])
        if covered[-1] < total:
            raise ValueError(
                f"the speed table covers {float(covered[-1])!r} of the curve's length {total!r}; "
                "extend it, or raise the speeds"
            )
        self._table = (times - times[0], speeds, covered)
        self._constant = None
        self.duration = float(self._end_time(total))

    def _end_time(self, total: float) -> float:
        tau, sigma, covered = self._table
        return float(self._inverse_distance(np.array([total]), tau, sigma, covered)[0])

    @staticmethod
    def _inverse_distance(
        s: FloatArray, tau: FloatArray, sigma: FloatArray, covered: FloatArray
    ) -> FloatArray:
        i = np.clip(np.searchsorted(covered, s, side="right") - 1, 0, len(tau) - 2)
        rest = s - covered[i]
        h = tau[i + 1] - tau[i]
        slope = (sigma[i + 1] - sigma[i]) / h
        # rest = σ_i x + slope x²/2, the root in [0, h]
        with np.errstate(divide="ignore", invalid="ignore"):
            root = np.sqrt(sigma[i] ** 2 + 2 * slope * rest)
            x = np.where(np.abs(slope) > 0, 2 * rest / (sigma[i] + root), rest / sigma[i])
        return tau[i] + np.clip(np.nan_to_num(x), 0.0, h)

    def distance(self, tau: ArrayLike) -> FloatArray:
        """The arc length covered at motion times ``tau`` (within ``[0, duration]``)."""
        t = _validate.as_query_times(tau, 0.0, self.duration)
        if self._table is None:
            return np.minimum(t * self._constant, self.spline.length)
        times, speeds, covered = self._table
        i = np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 2)
        x = t - times[i]
        slope = (speeds[i + 1] - speeds[i]) / (times[i + 1] - times[i])
        return np.minimum(covered[i] + speeds[i] * x + slope * x * x / 2, self.spline.length)

    def time(self, tau: ArrayLike) -> FloatArray:
        """The spline time reached at motion times ``tau``."""
        return self.spline.time_at_length(self.distance(tau))

    def __call__(self, tau: ArrayLike) -> FloatArray:
        """Positions at motion times ``tau``, shape ``tau.shape + (d,)``."""
        return self.spline(self.time(tau))

    def velocity(self, tau: ArrayLike) -> FloatArray:
        """dX/dτ: the chosen speed along the unit tangent."""
        s = self.distance(tau)
        if self._table is None:
            sigma = np.full(np.shape(s), self._constant)
        else:
            times, speeds, _ = self._table
            t = _validate.as_query_times(tau, 0.0, self.duration)
            sigma = np.interp(t, times, speeds)
        return self.spline.at_length(s, 1) * np.asarray(sigma)[..., None]

    def __repr__(self) -> str:
        kind = "constant speed" if self._table is None else "speed table"
        return f"Motion(<{kind}, duration {self.duration:g}, length {self.spline.length:g}>)"


def _positive(value: Any, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise TypeError(f"{name} must be a positive number; got {type(value).__name__} {value!r}")
    number = float(value)
    if not (np.isfinite(number) and number > 0):
        raise ValueError(f"{name} must be a positive finite number; got {number!r}")
    return number
