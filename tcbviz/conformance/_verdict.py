"""The words of :func:`tcbviz.conformance._identify.identify`'s verdict.

One sentence that says which rule made the keys, or that several fit equally (and whether
they are one curve), or that none fits and how far the closest misses; plus the check that
the keys are a cubic at all, which the verdict reports before any rule.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from tcbviz.conformance._identify import Candidate, Identification
    from tcbviz.conformance._observed import ObservedKeys


_CUBIC_FLOOR = 256.0


def not_cubic(keys: ObservedKeys) -> str:
    if keys.fit_residual is None:
        return ""
    limit = _CUBIC_FLOOR * keys.precision
    off = keys.fit_residual > limit
    if keys.fit_patternless is not None:
        off &= ~keys.fit_patternless  # misses with no pattern are noise, not a wrong cubic
    bad = np.flatnonzero(off)
    if not len(bad):
        return ""
    i = int(bad[0])
    return (
        f"Not a TCB curve with these key times: the samples of segment {i} (t = {keys.times[i]:g} "
        f"to {keys.times[i + 1]:g}) are not one cubic; they miss the best cubic by "
        f"{keys.fit_residual[i]:.3g} of the curve's size (noise floor {limit:.2g}). Check the key "
        f"times{f' ({len(bad)} segments are off)' if len(bad) > 1 else ''}."
    )


def _name(c: Candidate) -> str:
    return f"{c.rule}{' + match_speed' if c.match_speed else ''}"


def _named_rule(c: Candidate) -> str:
    """A fitting hypothesis in words: "the span rule", or what a shipped reading is."""
    if c.rule == "stretched":
        return (
            "a uniform spline stretched over the key times (three.js's 'catmullrom' curve, "
            "Qt's easing curves)"
        )
    if c.rule == "blended":
        return "the span rule with its factors blended toward 1 by |continuity| (lib3ds)"
    return f"the {c.rule} rule"


def verdict_of(result: Identification) -> str:
    """One sentence: the rule that fits, that several fit and why none is chosen, or none."""
    why = not_cubic(result.keys)
    if why:
        return why
    fitting = result.fitting
    assumed = ""
    if result.assume:
        named = [k if v is True else f"{k}={v:g}" for k, v in result.assume.items()]
        assumed = f" (assuming {', '.join(named)})"
    noise = result.keys.sample_noise
    noisy = f", within the samples' noise ({noise:.1g} of the curve's size)" if noise else ""
    if len(fitting) == 1 or result.one_curve:
        c, rules = fitting[0], {c.rule for c in fitting}
        if len(fitting) == 1:
            named, same = f"{_named_rule(c)}{', match_speed' if c.match_speed else ''}", ""
        else:
            named = f"{_named_rule(c)}, with or without match_speed"
            named = named if len(rules) == 1 else " or ".join(map(_name, fitting))
            same = f"the same curve here ({_one_curve_reason(fitting)}); "
        return (
            f"TCB with {named}{assumed}{noisy}: {same}the dials below reproduce every key's tangents "
            f"within the noise floor ({float(np.max(c.floor)):.0e} of their size).{_ends_missed(result)}"
        )
    if fitting:
        return _several_fit(result, assumed, noisy)
    return _none_fits(result, assumed)


def _ends_missed(result: Identification) -> str:
    """When the phantom ends were predicted and none of them, nor natural, gives the end keys'
    tangents: which end condition is nearest and by how much it misses."""
    named = [(name, r) for name, r, _ in result.ends if name != "tangents"]
    if len(named) < 4 or any(note for name, _, note in result.ends if name != "tangents"):
        return ""
    name, residual = min(named, key=lambda pair: pair[1])
    return (
        f" The end keys are another matter: key 0's outgoing and key {len(result.keys.values) - 1}'s "
        f"incoming tangents match no end condition ({', '.join(n for n, _ in named)}); the nearest, "
        f"{name}, misses them by {residual:.3g} of their size."
    )


def _several_fit(result: Identification, assumed: str, noisy: str) -> str:
    """Why several hypotheses that fit cannot be told apart, and what would tell them apart."""
    from tcbviz.conformance._identify import DIAL_NAMES  # loaded: identify called this

    fitting = result.fitting
    names = ", ".join(map(_name, fitting))
    steps = np.diff(result.keys.times)
    if np.allclose(steps, steps[0], rtol=1e-12):
        reason = " The key times are uniform, and there every rule is eqs (6)-(7)."
    elif not result.assume.get("global") and not any(k in DIAL_NAMES for k in result.assume):
        reason = (
            " With a τ, γ, β of its own at every key, the eberly, span and barry-goldman "
            "rules reach the same curves (each only rescales the two chords' weights, which "
            "the dials absorb), so only the dials' range [-1, 1] tells them apart. Name an "
            "assumption to choose: --assume global (one τ, γ, β for every key) or a dial "
            "fixed, e.g. --assume tension=0."
        )
    elif noisy:
        return (
            f"TCB{assumed}{noisy}, but too noisy to tell {len(fitting)} hypotheses apart "
            f"({names}), so none is chosen: give more samples per segment, or the keys' tangents."
        )
    else:
        reason = ""
    return (
        f"TCB{assumed}{noisy}, but {len(fitting)} hypotheses fit within noise ({names}); these keys "
        f"cannot tell them apart, so none is chosen.{reason}"
    )


def _none_fits(result: Identification, assumed: str) -> str:
    """No hypothesis fits: too noisy to prefer the nearest two, or not a TCB curve."""
    ranked = sorted(result.candidates, key=lambda c: c.worst)
    best = ranked[0]
    rival = next((c for c in ranked[1:] if c.rule != best.rule), best)
    if best.worst < 100 and rival.worst < 2 * best.worst:
        return (
            f"No rule fits within noise{assumed}, but the best ({best.rule}, {rival.rule}) miss by "
            f"only {best.worst:.3g} and {rival.worst:.3g} times the noise floor, too close to "
            "prefer either: the data are too noisy to identify (give more samples per segment, "
            "or the keys' tangents)."
        )
    noise = result.keys.sample_noise
    allowing = f", even allowing for the samples' noise ({noise:.1g} of the curve's size)" if noise else ""
    key = int(result.indices[int(np.argmax(best.residual / best.floor))])
    return (
        f"Not a TCB curve under any of the four rules or the shipped readings{assumed}{allowing}: "
        f"the closest, {_name(best)}, misses key {key}'s tangents by "
        f"{float(np.max(best.residual)):.3g} of their size, {best.worst:.3g} times the noise floor."
    )


def _one_curve_reason(group: list[Candidate]) -> str:
    """Why the candidates of ``group`` are one curve, as far as the dials show it."""
    rules = {c.rule for c in group}
    continuity_0 = np.allclose(group[0].dials[:, 1], 0.0, atol=1e-9)
    if len(rules) == 1 and len(group) == 2 and continuity_0:
        return (
            "with continuity 0 at every key this rule's incoming and outgoing tangents are "
            "already equal, so eqs (12)-(13) change none of them"
        )
    return "with the dials below, each gives every key the same tangents"
