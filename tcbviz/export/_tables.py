r"""Key tables: a TCB curve as the keys other tools store, one row per TCB key.

Hermite keys (``keys-csv``, ``keys-json``)
    Per key its time, value and incoming and outgoing velocity per channel, in units per
    second: the convention of glTF's ``CUBICSPLINE`` (in-tangent, value, out-tangent), of
    Unity's ``Keyframe`` (``inTangent``, ``outTangent``) and of Unreal's cubic rich-curve keys
    (``ArriveTangent``, ``LeaveTangent``). The segment from key :math:`k` to :math:`k+1` is
    the cubic Hermite curve with end velocities ``out[k]`` and ``in[k+1]``; the first key's
    ``in`` and the last key's ``out`` are never used and are 0.
Bézier keys (``bezier-csv``, ``bezier-json``)
    Per key its time and value and the two handles around it, each a (time, value) pair per
    channel, as Blender's F-curves keep them (After Effects keeps a speed and an influence per
    key instead: a TCB key is speed = its tangent, influence = 33.33 %):
    :math:`(t_k - \Delta_{k-1}/3,\ P_k - \Delta_{k-1} T^I_k/3)` and
    :math:`(t_k + \Delta_k/3,\ P_k + \Delta_k T^O_k/3)`. The first key's left handle and the
    last key's right handle mirror the other one (they are not used).

A closed curve gets a closing row, key 0 again at the loop's last time. Every number is
written as the shortest decimal that reads back as the same float64.
"""

from __future__ import annotations

import json

import numpy as np

from tcbviz import __version__
from tcbviz.core._hermite_spline import HermiteSpline
from tcbviz.export import ExportError
from tcbviz.export._numbers import HANDLES_OVERFLOW, shortest

CHANNELS = ("x", "y", "z")
HERMITE_CONVENTION = (
    "time, value, incoming and outgoing velocity (units per second) per key and channel: "
    "glTF CUBICSPLINE in-tangent/out-tangent, Unity Keyframe inTangent/outTangent, Unreal "
    "ArriveTangent/LeaveTangent; segment k is the cubic Hermite curve from (value[k], out[k]) "
    "to (value[k+1], in[k+1]); the first in and the last out are unused (0)"
)
BEZIER_CONVENTION = (
    "time, value and the two Bezier handles (time, value) per key and channel, as Blender "
    "F-curves keep them: left = (t - dt_before/3, value - dt_before*in/3), "
    "right = (t + dt_after/3, value + dt_after*out/3)"
)


def _channels(spline: HermiteSpline) -> tuple[str, ...]:
    if spline.dim > 3:
        return tuple(f"c{k}" for k in range(spline.dim))
    return CHANNELS[: spline.dim]


def _about(spline: HermiteSpline) -> str:
    rule = f"rule {spline.rule}, " if spline.rule else ""
    closed = "closed (the last row is the first key again), " if spline.ends == "closed" else ""
    return f"tcbviz {__version__} TCB curve: {rule}ends {spline.ends}, {closed}{len(spline.points)} keys"


def bezier_keys(spline: HermiteSpline) -> dict[str, np.ndarray]:
    """Per row: time, value (k, d), and the left and right handle times (k,) and values (k, d)."""
    keys = spline.hermite_keys()
    steps = np.diff(keys.times)
    before = np.concatenate([steps[:1], steps])
    after = np.concatenate([steps, steps[-1:]])
    incoming, outgoing = keys.incoming.copy(), keys.outgoing.copy()
    incoming[0], outgoing[-1] = outgoing[0], incoming[-1]  # unused: mirror the used handle
    with np.errstate(over="ignore", invalid="ignore"):  # beyond float64: refused just below
        handles = {
            "t": keys.times,
            "value": keys.values,
            "left_t": keys.times - before / 3.0,
            "left": keys.values - (before / 3.0)[:, None] * incoming,
            "right_t": keys.times + after / 3.0,
            "right": keys.values + (after / 3.0)[:, None] * outgoing,
        }
    if not all(np.isfinite(v).all() for v in handles.values()):
        raise ExportError(HANDLES_OVERFLOW)
    return handles


def _csv(header: list[str], comment: list[str], rows: list[list[float]]) -> bytes:
    lines = [f"# {line}" for line in comment] + [",".join(header)]
    lines += [",".join(shortest(v) for v in row) for row in rows]
    return ("\n".join(lines) + "\n").encode()


def keys_csv(spline: HermiteSpline) -> bytes:
    """Hermite keys as CSV: ``t,x,y,in_x,in_y,out_x,out_y`` (``tcbviz identify`` reads it)."""
    keys = spline.hermite_keys()
    names = _channels(spline)
    header = ["t", *names, *(f"in_{c}" for c in names), *(f"out_{c}" for c in names)]
    rows = [
        [t, *value, *tin, *tout]
        for t, value, tin, tout in zip(keys.times, keys.values, keys.incoming, keys.outgoing)
    ]
    return _csv(header, [_about(spline), HERMITE_CONVENTION], rows)


def _json(document: dict) -> bytes:
    return (json.dumps(document, indent=1, ensure_ascii=False) + "\n").encode()


def _numbers(array: np.ndarray) -> list:
    """Floats that serialise as their shortest round-trip decimals (and -0.0 as 0.0)."""
    return (np.asarray(array, dtype=np.float64) + 0.0).tolist()


def keys_json(spline: HermiteSpline) -> bytes:
    """Hermite keys as JSON: ``{"times", "values", "incoming", "outgoing", "closed"}``."""
    keys = spline.hermite_keys()
    return _json(
        {
            "about": _about(spline),
            "convention": HERMITE_CONVENTION,
            "channels": list(_channels(spline)),
            "closed": spline.ends == "closed",
            "times": _numbers(keys.times),
            "values": _numbers(keys.values),
            "incoming": _numbers(keys.incoming),
            "outgoing": _numbers(keys.outgoing),
        }
    )


def bezier_csv(spline: HermiteSpline) -> bytes:
    """Bézier keys as CSV: ``t,x,y,left_t,left_x,left_y,right_t,right_x,right_y``."""
    keys = bezier_keys(spline)
    names = _channels(spline)
    header = ["t", *names, "left_t", *(f"left_{c}" for c in names), "right_t", *(f"right_{c}" for c in names)]
    rows = [
        [t, *value, lt, *left, rt, *right]
        for t, value, lt, left, rt, right in zip(
            keys["t"], keys["value"], keys["left_t"], keys["left"], keys["right_t"], keys["right"]
        )
    ]
    return _csv(header, [_about(spline), BEZIER_CONVENTION], rows)


def bezier_json(spline: HermiteSpline) -> bytes:
    """Bézier keys as JSON: times, values and both handles per key."""
    keys = bezier_keys(spline)
    return _json(
        {
            "about": _about(spline),
            "convention": BEZIER_CONVENTION,
            "channels": list(_channels(spline)),
            "closed": spline.ends == "closed",
            **{name: _numbers(values) for name, values in keys.items()},
        }
    )
