"""What ``tcbviz identify`` works on: a tool's keys, as a key table gave them or as fitted to
dense samples of its curve (one cubic per segment, to the samples' own precision)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tcbviz.errors import TCBVizError

FloatArray = NDArray[np.float64]
_EPS64 = float(np.finfo(np.float64).eps)
_EPS32 = float(np.finfo(np.float32).eps)


class IdentifyError(TCBVizError):
    """The input cannot be identified; the message says what is missing."""


@dataclass(frozen=True)
class ObservedKeys:
    """Key times, values and one-sided tangents (dX/dt), as a tool's key table holds them.

    ``incoming[0]`` and ``outgoing[-1]`` of an open curve are not used (NaN is fine).
    ``tangent_noise`` is the uncertainty of each tangent, shape ``(n,)``, when known (keys
    recovered from samples); otherwise it follows from the values' float precision.
    """

    times: FloatArray
    values: FloatArray
    incoming: FloatArray
    outgoing: FloatArray
    closed: bool = False
    tangent_noise: FloatArray | None = None
    source: str = "key table"
    #: Per segment, how far the samples lie from the fitted cubic, over the curve's size.
    fit_residual: FloatArray | None = None
    #: The float precision of the data the keys came from (default: judged from the values).
    input_precision: float | None = None
    #: Per segment, whether the samples' misses from the fitted cubic look like noise (no
    #: pattern along the segment: see :func:`_patternless`) rather than a wrong cubic.
    fit_patternless: NDArray[np.bool_] | None = None
    #: The samples' noise (the fits' RMS miss over the curve's size) where it is above what
    #: their printed digits explain; None when the samples are exact to their digits.
    sample_noise: float | None = None

    @classmethod
    def of(
        cls,
        times: ArrayLike,
        values: ArrayLike,
        incoming: ArrayLike,
        outgoing: ArrayLike,
        *,
        closed: bool = False,
        tangent_noise: ArrayLike | None = None,
        source: str = "key table",
        fit_residual: ArrayLike | None = None,
        input_precision: float | None = None,
        fit_patternless: ArrayLike | None = None,
        sample_noise: float | None = None,
    ) -> ObservedKeys:
        """Validated keys: shapes agree, times increase, every used number is finite."""
        t = np.asarray(times, dtype=np.float64)
        x = np.asarray(values, dtype=np.float64)
        if x.ndim == 1:
            x = x[:, None]
        tin = np.asarray(incoming, dtype=np.float64).reshape(x.shape)
        tout = np.asarray(outgoing, dtype=np.float64).reshape(x.shape)
        n = len(x)
        if n < 3:
            raise IdentifyError(f"identify needs at least 3 keys (one interior key); got {n}")
        if x.shape[1] > 3:
            raise IdentifyError(f"identify takes 1-, 2- or 3-D keys; these have {x.shape[1]} coordinates")
        if t.shape != (n + closed,):
            raise IdentifyError(
                f"times must have {n + closed} entries for {n} keys"
                + (" of a closed curve (the last is the return to the first key)" if closed else "")
                + f"; got {t.size}"
            )
        steps = np.diff(t)
        if not np.all(np.isfinite(t)) or np.any(steps <= 0):
            bad = int(np.argmax(~(steps > 0))) if np.any(~(steps > 0)) else 0
            raise IdentifyError(
                f"times must be finite and strictly increasing; times[{bad + 1}]={float(t[bad + 1])!r} "
                f"follows times[{bad}]={float(t[bad])!r}"
            )
        used_in = tin if closed else tin[1:]
        used_out = tout if closed else tout[:-1]
        for name, array in (("values", x), ("incoming", used_in), ("outgoing", used_out)):
            if not np.all(np.isfinite(array)):
                row = int(np.argwhere(~np.isfinite(array))[0][0]) + (name == "incoming" and not closed)
                raise IdentifyError(f"{name}[{row}] is not finite")
        noise = None if tangent_noise is None else np.asarray(tangent_noise, dtype=np.float64)
        fit = None if fit_residual is None else np.asarray(fit_residual, dtype=np.float64)
        patternless = None if fit_patternless is None else np.asarray(fit_patternless, dtype=bool)
        return cls(t, x, tin, tout, closed, noise, source, fit, input_precision, patternless, sample_noise)

    @property
    def precision(self) -> float:
        """The float precision the values carry: float32's when they all fit in float32."""
        if self.input_precision is not None:
            return self.input_precision
        used = np.concatenate([self.values.ravel(), self.times])
        return _EPS32 if np.array_equal(used.astype(np.float32).astype(np.float64), used) else _EPS64


def _checked_samples(
    t: ArrayLike, x: ArrayLike, key_times: ArrayLike
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Samples and key times as arrays, refused with a message when they cannot be fitted."""
    t = np.asarray(t, dtype=np.float64)
    x = np.asarray(x, dtype=np.float64)
    if x.ndim == 1:
        x = x[:, None]
    keys = np.asarray(key_times, dtype=np.float64)
    if t.ndim != 1 or len(t) != len(x):
        raise IdentifyError(f"samples: {t.size} times for {len(x)} values")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(x))):
        row = int(np.argwhere(~(np.isfinite(t) & np.isfinite(x).all(axis=1)))[0][0])
        raise IdentifyError(f"sample {row} is not finite")
    if np.any(np.diff(t) <= 0):
        row = int(np.argmax(np.diff(t) <= 0)) + 1
        raise IdentifyError(f"sample times must increase strictly; row {row} has t={float(t[row])!r}")
    if keys.ndim != 1 or len(keys) < 2 or np.any(np.diff(keys) <= 0):
        raise IdentifyError(f"key times must be at least 2 increasing times; got {keys.tolist()!r}")
    if t[0] < keys[0] or t[-1] > keys[-1]:
        outside = t[0] if t[0] < keys[0] else t[-1]
        raise IdentifyError(
            f"the samples run from t={float(t[0])!r} to t={float(t[-1])!r}, beyond the key times "
            f"({float(keys[0])!r} to {float(keys[-1])!r}; t={float(outside)!r} lies outside): "
            "give every key time"
        )
    for i, key in enumerate(keys):
        if not np.any(t == key):
            raise IdentifyError(f"key time {i} ({float(key)!r}) is not one of the sample times")
    return t, x, keys


def printed_precision(x: FloatArray) -> float:
    """Half a unit of the last printed digit of the largest value: the rounding of samples
    written with fewer digits than a float holds (``%f``'s 6 decimals, ``%g``'s 6 digits, a
    spreadsheet's format), or float64's half ulp when they use every digit.

    Each value's shortest round-trip repr (exact for a float) shows the digits it needs;
    ``D``, the most that any value needs, is what was printed. With ``k`` fixed decimals the
    largest value needs ``D = e + k + 1`` digits (``e`` its decade) and the bound is half of
    ``10**-k``; with ``D`` significant digits it is half of ``10**(e - D + 1)``: one formula,
    ``0.5 * 10**(e - D + 1)``, covers both. A value that needs 16 digits or more was printed
    in full.
    """
    finite = np.abs(x[np.isfinite(x)])
    largest = float(finite.max()) if finite.size else 0.0
    floor = 0.5 * _EPS64 * largest
    if largest == 0.0:
        return floor
    needed = 0
    for v in np.unique(finite[finite > 0.0]):
        mantissa = repr(float(v)).lower().split("e")[0].replace(".", "")
        needed = max(needed, len(mantissa.lstrip("0").rstrip("0")))
    if needed >= 16:
        return floor
    decade = math.floor(math.log10(largest))
    return max(0.5 * 10.0 ** (decade - needed + 1), floor)


def _patternless(residual: FloatArray) -> bool:
    """Whether a fit's misses look like noise: no run along the segment. The Durbin–Watson
    statistic (sum of squared steps over the sum of squares) is about 2 for independent
    misses and near 0 for a smooth one, which a wrong cubic (a key time off) leaves. Needs
    a dozen samples; with fewer, a miss is taken as a pattern."""
    if len(residual) < 12:
        return False
    total = float(np.sum(residual**2))
    if total == 0.0:
        return True
    steps = float(np.sum(np.diff(residual, axis=0) ** 2))
    return steps / total > 1.0


def keys_from_samples(
    t: ArrayLike, x: ArrayLike, key_times: ArrayLike, *, closed: bool = False
) -> ObservedKeys:
    """Fit one cubic per segment to dense samples and read off the keys' one-sided tangents.

    Parameters
    ----------
    t : array_like, shape (m,)
        Sample times, increasing.
    x : array_like, shape (m,) or (m, d)
        The curve at those times.
    key_times : array_like, shape (n,)
        The key times, each one of the sample times (for a closed curve, ``n + 1``: the
        last is the return to the first key).

    Returns
    -------
    ObservedKeys
        With ``tangent_noise`` from the least-squares fits (their residual and conditioning).

    Raises
    ------
    IdentifyError
        If a key time is not a sample time, or a segment has fewer than 5 samples (4 fix a
        cubic; the fifth shows whether it is one).
    """
    t, x, keys = _checked_samples(t, x, key_times)
    size = float(np.abs(x).max()) or 1.0
    n_points = len(keys) - closed
    dim = x.shape[1]
    values = np.empty((n_points, dim))
    incoming = np.full((n_points, dim), np.nan)
    outgoing = np.full((n_points, dim), np.nan)
    noise = np.zeros(n_points)
    fit = np.zeros(len(keys) - 1)
    patternless = np.zeros(len(keys) - 1, dtype=bool)
    rms = np.zeros(len(keys) - 1)
    precision = _EPS32 if np.array_equal(x.astype(np.float32).astype(np.float64), x) else _EPS64
    precision = max(precision, printed_precision(x) / size)  # digits lost in printing
    for i in range(len(keys) - 1):
        inside = (t >= keys[i]) & (t <= keys[i + 1])
        if inside.sum() < 5:
            raise IdentifyError(
                f"segment {i} (t = {float(keys[i])!r} to {float(keys[i + 1])!r}) has "
                f"{int(inside.sum())} samples; "
                "a cubic needs at least 5 to be fitted and checked"
            )
        delta = keys[i + 1] - keys[i]
        s = (t[inside] - keys[i]) / delta
        design = np.vander(s, 4, increasing=True)  # 1, s, s², s³
        coefficients, *_ = np.linalg.lstsq(design, x[inside], rcond=None)
        residual = design @ coefficients - x[inside]
        fit[i] = float(np.abs(residual).max()) / size
        patternless[i] = _patternless(residual)
        rms[i] = float(np.sqrt(np.mean(residual**2))) / size
        sigma = max(float(np.sqrt(np.mean(residual**2))), precision * size)
        covariance = np.linalg.inv(design.T @ design)
        start, stop = np.array([0, 1, 0, 0.0]), np.array([0, 1, 2, 3.0])
        spread = sigma * math.sqrt(max(start @ covariance @ start, stop @ covariance @ stop)) / delta
        A, B, C, D = coefficients
        j = (i + 1) % n_points
        values[i] = A
        if i == len(keys) - 2 and not closed:
            values[j] = A + B + C + D
        outgoing[i] = B / delta
        incoming[j] = (B + 2 * C + 3 * D) / delta
        noise[i] = max(noise[i], spread)
        noise[j] = max(noise[j], spread)
    source = f"samples fitted by {len(keys) - 1} cubics"
    # noise: misses without a pattern, above what the digits explain (a rounding to half a
    # unit is uniform, RMS 1/sqrt(3) of that half unit: twice the half unit is well above)
    noisy = patternless & (rms > 2.0 * precision)
    sample_noise = float(np.median(rms[patternless])) if noisy.any() else None
    return ObservedKeys.of(
        keys,
        values,
        incoming,
        outgoing,
        closed=closed,
        tangent_noise=noise,
        source=source,
        fit_residual=fit,
        input_precision=precision,
        fit_patternless=patternless,
        sample_noise=sample_noise,
    )
