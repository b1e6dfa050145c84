r"""The hypotheses :func:`~tcbviz.conformance._identify.identify` fits, as functions of the dials.

Each hypothesis gives a key's incoming and outgoing tangents from its two chords, its two
time steps and its τ, γ, β (eqs 6–11, and eqs 12–13 when the speeds are matched).
:func:`predict_tangents` is the rule itself; the solver works on :func:`linear_model`, the same
tangents written as :math:`T^O = a\,u^O + b\,v^O` and :math:`T^I = c\,u^I + d\,v^I` (equal
to the rule's to rounding, every hypothesis but ``blended``), which also gives the exact
Jacobian: the weights of eqs (6)–(7) are products of three linear factors.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from tcbviz.conformance._observed import ObservedKeys
from tcbviz.conformance._shipped import blended, stretched
from tcbviz.core._ends import Neighbours
from tcbviz.core._tangents import RULES, TCBWeights, tcb_weights
from tcbviz.core._tangents import match_speed as _match_speed

FloatArray = NDArray[np.float64]
#: The hypotheses: tcbviz's four rules, then two shipped readings (:mod:`._shipped`): the
#: uniform spline stretched over the key times (three.js's Catmull-Rom, Qt's easing curves)
#: and lib3ds's span factors blended toward 1 by |γ|. A reading is named only when no rule
#: fits (with γ = 0 blended is the span rule, and stretched + match_speed is too).
HYPOTHESES = {**RULES, "stretched": stretched, "blended": blended}


def chords_around(keys: ObservedKeys) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """Chords and steps around each key that has two real neighbours, and those keys' indices."""
    P, t = keys.values, keys.times
    n = len(P)
    if keys.closed:
        loop = np.vstack([P, P[:1]])
        chords, steps = np.diff(loop, axis=0), np.diff(t)
        return (np.roll(chords, 1, axis=0), chords, np.roll(steps, 1), steps, np.arange(n))
    chords, steps = np.diff(P, axis=0), np.diff(t)
    return chords[:-1], chords[1:], steps[:-1], steps[1:], np.arange(1, n - 1)


def predict_tangents(
    rule: str, matched: bool, dials: FloatArray, around: tuple[FloatArray, ...]
) -> tuple[FloatArray, FloatArray]:
    """The incoming and outgoing tangents (k, dim) that hypothesis ``rule`` gives the keys of
    ``around`` (:func:`chords_around`) with ``dials`` (k, 3), speeds matched by eqs (12)-(13)
    when ``matched``: the rule's own arithmetic, as tcbviz's evaluator does it."""
    weights = tcb_weights(dials[:, 0], dials[:, 1], dials[:, 2])
    nb = Neighbours(*around[:4])
    if rule == "blended":  # the only hypothesis whose chord factors depend on a dial
        incoming, outgoing = blended(nb, weights, dials[:, 1])
    else:
        incoming, outgoing = HYPOTHESES[rule](nb, weights)
    if matched:
        incoming, outgoing = _match_speed(incoming, outgoing)
    return incoming, outgoing


def basis(rule: str, around: tuple[FloatArray, ...]) -> tuple[FloatArray, ...]:
    """The vectors u, v with T^O = a u^O + b v^O and T^I = c u^I + d v^I (the rule with unit weights)."""
    nb = Neighbours(*around[:4])
    m = len(nb.delta_prev)
    one, zero = np.ones((m, 1)), np.zeros((m, 1))

    def part(w: TCBWeights) -> tuple[FloatArray, FloatArray]:  # blended starts from span (γ = 0)
        return HYPOTHESES["span" if rule == "blended" else rule](nb, w)

    u_in, u_out = part(TCBWeights(one, zero, one, zero))  # a = c = 1: the previous chord's share
    v_in, v_out = part(TCBWeights(zero, one, zero, one))  # b = d = 1: the next chord's share
    return u_out, v_out, u_in, v_in


def weight_derivatives(dials: FloatArray) -> FloatArray:
    """The derivatives of eqs (6)-(7)'s weights ``a, b, c, d`` by τ, γ, β, shape (k, 4, 3).

    With ``s = 1 - τ``: ``a = s(1+γ)(1+β)``, ``b = s(1-γ)(1-β)``, ``c = s(1-γ)(1+β)`` and
    ``d = s(1+γ)(1-β)``, each a product of three linear factors (:func:`tcb_weights`).
    """
    slack, cont, bias = 1.0 - dials[:, 0:1], dials[:, 1:2], dials[:, 2:3]
    signs = np.array([[1.0, 1.0], [-1.0, -1.0], [-1.0, 1.0], [1.0, -1.0]])  # (γ, β) signs of a, b, c, d
    cf, bf = 1.0 + signs[:, 0] * cont, 1.0 + signs[:, 1] * bias  # (k, 4): 1 ± γ and 1 ± β
    return np.stack([-cf * bf, slack * signs[:, 0] * bf, slack * cf * signs[:, 1]], axis=2)


def linear_model(basis: tuple[FloatArray, ...], matched: bool, scale: FloatArray) -> tuple[Any, Any]:
    """Tangents over each key's ``scale`` and their exact Jacobian, for a rule linear in the
    weights (every hypothesis but ``blended``).

    ``T^O = a u^O + b v^O`` and ``T^I = c u^I + d v^I`` with :func:`basis`'s vectors equal the
    rule's own tangents to rounding; eqs (12)-(13) are homogeneous of degree one, so they may
    act on the scaled tangents, whose lengths (of order one) need no guard against overflow.
    Returns ``predict(dials) -> (T^I, T^O)`` and ``derivative(dials)``: the derivatives of
    ``T^I`` and ``T^O`` side by side, shape (k, 2 dim, 3).
    """
    u_out, v_out, u_in, v_in = (vector / scale[:, None] for vector in basis)

    def unmatched(dials: FloatArray) -> tuple[FloatArray, FloatArray]:
        w = tcb_weights(dials[:, 0], dials[:, 1], dials[:, 2])
        return w.c * u_in + w.d * v_in, w.a * u_out + w.b * v_out

    def speeds(incoming: FloatArray, outgoing: FloatArray) -> tuple[FloatArray, ...]:
        len_in = np.sqrt(np.einsum("kd,kd->k", incoming, incoming))[:, None]
        len_out = np.sqrt(np.einsum("kd,kd->k", outgoing, outgoing))[:, None]
        total = len_in + len_out
        safe = np.where(total > 0.0, total, 1.0)  # a pair of zero vectors stays zero
        return len_in, len_out, safe, 2.0 * len_out / safe, 2.0 * len_in / safe

    def predict(dials: FloatArray) -> tuple[FloatArray, FloatArray]:
        incoming, outgoing = unmatched(dials)
        if not matched:
            return incoming, outgoing
        *_, factor_in, factor_out = speeds(incoming, outgoing)
        return factor_in * incoming, factor_out * outgoing

    def derivative(dials: FloatArray) -> FloatArray:
        dw = weight_derivatives(dials)[:, None]  # (k, 1, 4, 3)
        d_in = dw[..., 2, :] * u_in[..., None] + dw[..., 3, :] * v_in[..., None]  # (k, dim, 3)
        d_out = dw[..., 0, :] * u_out[..., None] + dw[..., 1, :] * v_out[..., None]
        if matched:  # eq (12): V^I = 2|T^O| T^I / (|T^I| + |T^O|), and eq (13) alike
            incoming, outgoing = unmatched(dials)
            len_in, len_out, total, factor_in, factor_out = speeds(incoming, outgoing)
            dl_in = np.einsum("kd,kdj->kj", incoming, d_in) / np.where(len_in > 0, len_in, np.inf)
            dl_out = np.einsum("kd,kdj->kj", outgoing, d_out) / np.where(len_out > 0, len_out, np.inf)
            df_in = (2.0 * dl_out - factor_in * (dl_in + dl_out)) / total  # (k, 3)
            df_out = (2.0 * dl_in - factor_out * (dl_in + dl_out)) / total
            d_in = factor_in[..., None] * d_in + incoming[..., None] * df_in[:, None]
            d_out = factor_out[..., None] * d_out + outgoing[..., None] * df_out[:, None]
        return np.concatenate([d_in, d_out], axis=1)

    return predict, derivative


def dials_from_weights(a: float, b: float, c: float, d: float) -> FloatArray:
    """τ, γ, β from eqs (6)-(7)'s weights in closed form (clipped to [-1, 1]):
    ``a + b + c + d = 4(1-τ)``, ``a + d = 2(1-τ)(1+γ)``, ``a + c = 2(1-τ)(1+β)``."""
    slack = (a + b + c + d) / 4.0
    if abs(slack) < 1e-300:
        return np.array([1.0, 0.0, 0.0])  # τ = 1: γ and β do not enter
    return np.clip(np.array([1.0 - slack, (a + d) / (2 * slack) - 1, (a + c) / (2 * slack) - 1]), -1, 1)


#: The forward-difference step of the Jacobian below, in dial units (the dials lie in [-1, 1]).
STEP = float(np.sqrt(np.finfo(np.float64).eps))


def jacobian_by_key(errors: Any, keys: int, dials: int) -> Any:
    """The forward-difference Jacobian of ``errors`` for dials solved key by key.

    Key ``k``'s residuals depend on its own dials alone (eqs 6-13 are per key), so the
    Jacobian is block diagonal: moving dial ``j`` of every key at once gives each key's
    column for that dial from one evaluation. That is 1 + ``dials`` evaluations where a
    dense difference takes ``keys`` × ``dials``. A step that would leave [-1, 1] is taken
    backwards.
    """

    def jacobian(theta: FloatArray) -> FloatArray:
        f0 = errors(theta)
        x = theta.reshape(keys, dials)
        rows = f0.size // keys
        J = np.zeros((f0.size, theta.size))
        blocks = J.reshape(keys, rows, keys, dials)  # J[k rows, k' dials], a view
        diagonal = np.arange(keys)
        for j in range(dials):
            moved = x.copy()
            moved[:, j] += np.where(x[:, j] + STEP > 1.0, -STEP, STEP)
            step = moved[:, j] - x[:, j]  # the step as the floats took it
            change = (errors(moved.ravel()) - f0).reshape(keys, rows)
            blocks[diagonal, :, diagonal, j] = change / step[:, None]
        return J

    return jacobian


def jacobian_of(errors: Any, derivative: Any, unpack: Any, keys: int, free: list[int], shared: bool) -> Any:
    """The Jacobian :func:`_fit` gives scipy: exact from ``derivative`` (the linear model's),
    else (``blended``) differenced key by key, or densely for shared dials (which enter every
    key's residuals)."""
    if derivative is None:
        return "2-point" if shared else jacobian_by_key(errors, keys, len(free))

    def jacobian(theta: FloatArray) -> FloatArray:
        blocks = derivative(unpack(theta))[:, :, free]  # (k, rows, free)
        if shared:
            return blocks.reshape(-1, len(free))
        rows = blocks.shape[1]
        J = np.zeros((keys, rows, keys, len(free)))
        J[np.arange(keys), :, np.arange(keys), :] = blocks
        return J.reshape(keys * rows, keys * len(free))

    return jacobian
