"""``tcbviz identify``: the rule, the ends and the dials of a tool's curve, or "not TCB".

Oracles: curves made by VTK's vtkKochanekSpline (span, one τ, γ, β per spline, end
constraint 2), by the ``splines`` package (barry-goldman, dials per vertex) and by tcbviz's
own four rules; scipy's CubicSpline and Akima1DInterpolator as curves that are not TCB. The
dials that made each curve are known, so the recovered ones are checked against them.
"""

from __future__ import annotations

import json
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tcbviz import TCBSpline
from tcbviz.cli import main
from tcbviz.conformance._identify import IdentifyError, identify
from tcbviz.conformance._observed import ObservedKeys, keys_from_samples

RULE_NAMES = ("eberly", "kochanek-bartels", "span", "barry-goldman")
POINTS = np.array([[0, 0], [1, 2], [3, 1], [4, 4], [6, 0.0], [7, 2]])
TIMES = np.array([0, 1, 3.5, 4, 7, 8.0])
DIALS = (0.2, 0.3, -0.4)
SAMPLES = np.union1d(np.linspace(0, 8, 321), TIMES)


def _named(result):
    return [(c.rule, c.match_speed) for c in result.fitting]


def _float32(x):
    return np.asarray(x, dtype=np.float32).astype(np.float64)


@pytest.mark.parametrize("rule", RULE_NAMES)
@pytest.mark.parametrize("match", [False, True])
def test_each_of_our_rules_is_named_with_its_dials(rule, match):
    """Hand-made curves under every rule and speed rule: one hypothesis, dials to 1e-9 (1e-5 f32)."""
    spline = TCBSpline(
        POINTS, TIMES, tension=DIALS[0], continuity=DIALS[1], bias=DIALS[2], rule=rule, match_speed=match
    )
    inputs = {
        "key table": (ObservedKeys.of(TIMES, POINTS, spline.incoming, spline.outgoing), 1e-9),
        "samples": (keys_from_samples(SAMPLES, spline(SAMPLES), TIMES), 1e-9),
        "float32 samples": (keys_from_samples(SAMPLES, _float32(spline(SAMPLES)), TIMES), 1e-5),
    }
    for what, (keys, accuracy) in inputs.items():
        result = identify(keys, assume=["global"])
        assert _named(result) == [(rule, match)], (what, result.verdict)
        assert np.abs(result.fitting[0].dials - DIALS).max() < accuracy, what
        assert result.verdict.startswith(f"TCB with the {rule} rule")


def _vtk(points, times, t, constraint=2):
    import vtk

    columns = []
    for k in range(points.shape[1]):
        curve = vtk.vtkKochanekSpline()
        curve.SetDefaultTension(DIALS[0])
        curve.SetDefaultContinuity(DIALS[1])
        curve.SetDefaultBias(DIALS[2])
        curve.SetLeftConstraint(constraint)
        curve.SetRightConstraint(constraint)
        for time, value in zip(times, points[:, k]):
            curve.AddPoint(float(time), float(value))
        curve.Compute()
        columns.append([curve.Evaluate(float(x)) for x in t])
    return np.array(columns).T


def test_vtk_is_span_with_its_global_dials_and_natural_ends():
    """Oracle VTK vtkKochanekSpline, sampled densely: span, τγβ = VTK's own to 1e-9 (1e-5 f32)."""
    values = _vtk(POINTS, TIMES, SAMPLES)
    for data, accuracy in ((values, 1e-9), (_float32(values), 1e-5)):
        result = identify(keys_from_samples(SAMPLES, data, TIMES), assume=["global"])
        assert _named(result) == [("span", False)], result.verdict
        assert np.abs(result.fitting[0].dials - DIALS).max() < accuracy
        natural = {name: r for name, r, _ in result.ends}["natural"]
        assert natural < 1e-6  # VTK's end constraint 2 with value 0 is the natural end


def test_vtk_without_an_assumption_is_not_forced_to_one_rule():
    """With dials per key, eberly reaches VTK's curve too (other dials): the verdict refuses to choose."""
    result = identify(keys_from_samples(SAMPLES, _vtk(POINTS, TIMES, SAMPLES), TIMES))
    assert ("span", False) in _named(result) and len(result.fitting) > 1
    assert "cannot tell them apart" in result.verdict and "--assume global" in result.verdict
    span = next(c for c in result.fitting if c.rule == "span")
    assert np.abs(span.dials - DIALS).max() < 1e-9


def test_splines_is_barry_goldman_with_its_per_vertex_dials():
    """Oracle splines.KochanekBartels with γ, β per vertex (τ = 0): barry-goldman, dials to 1e-9."""
    import splines

    rng = np.random.default_rng(2)
    dials = rng.uniform(-0.7, 0.7, (4, 3))
    dials[:, 0] = 0.0
    curve = splines.KochanekBartels(POINTS, list(TIMES), tcb=dials, endconditions="natural")
    keys = keys_from_samples(SAMPLES, curve.evaluate(SAMPLES), TIMES)
    result = identify(keys, assume=["tension=0"])
    assert _named(result) == [("barry-goldman", False)], result.verdict
    assert np.abs(result.fitting[0].dials - dials).max() < 1e-9
    free = identify(keys)  # all three dials free: barry-goldman fits, but is not alone
    assert ("barry-goldman", False) in _named(free) and "none is chosen" in free.verdict


@pytest.mark.parametrize("kind", ["CubicSpline", "Akima1DInterpolator"])
def test_scipy_interpolants_are_not_tcb(kind):
    """Oracle scipy: a natural cubic spline and an Akima spline are no TCB curve with one τγβ."""
    from scipy import interpolate

    y = np.array([0, 2, 1, 3, 2.5, 4.0])
    curve = getattr(interpolate, kind)(TIMES, y)
    result = identify(keys_from_samples(SAMPLES, curve(SAMPLES), TIMES), assume=["global"])
    assert result.fitting == []
    assert result.verdict.startswith("Not a TCB curve under any of the four rules")


def test_one_d_keys_need_an_assumption():
    spline = TCBSpline(POINTS[:, :1], TIMES, rule="span")
    keys = ObservedKeys.of(TIMES, POINTS[:, 0], spline.incoming, spline.outgoing)
    with pytest.raises(IdentifyError, match=r"one-parameter family.*--assume"):
        identify(keys)
    result = identify(keys, assume=["global"])
    assert ("span", False) in _named(result)


def test_wrong_key_times_are_said_to_be_wrong():
    spline = TCBSpline(POINTS, TIMES, rule="span")
    keys = keys_from_samples(SAMPLES, spline(SAMPLES), [0.0, 1.0, 2.0, 8.0])
    result = identify(keys)
    assert result.fitting == []
    assert result.verdict.startswith("Not a TCB curve with these key times: the samples of segment 2")


def _printed(values, spec):
    """The samples as a spreadsheet or printf would write them, read back."""
    return np.vectorize(lambda v: float(format(v, spec)))(values)


@pytest.mark.parametrize("spec", [".6f", "g", ".3f", ".9e"])
def test_rounded_samples_are_named_and_never_blame_the_key_times(spec):
    """Samples written with 6 decimals (%f), 6 digits (%g), 3 decimals or 10 digits: the
    rounding is read from the digits themselves, and the curve is named as exact ones are."""
    spline = TCBSpline(POINTS, TIMES, tension=DIALS[0], continuity=DIALS[1], bias=DIALS[2], rule="eberly")
    result = identify(keys_from_samples(SAMPLES, _printed(spline(SAMPLES), spec), TIMES), assume=["global"])
    assert _named(result) == [("eberly", False)], result.verdict
    assert np.abs(result.fitting[0].dials - DIALS).max() < 1e-2


@pytest.mark.parametrize("noise", [1e-9, 1e-6, 1e-3, 1e-2])
def test_noise_is_said_and_never_gives_a_wrong_rule_nor_blames_the_key_times(noise):
    """Noisy samples: the true rule within the samples' noise, or "too noisy to tell"; their
    misses have no pattern along a segment, so the key times are never blamed."""
    spline = TCBSpline(POINTS, TIMES, tension=DIALS[0], continuity=DIALS[1], bias=DIALS[2], rule="eberly")
    rng = np.random.default_rng(0)
    noisy = spline(SAMPLES) + rng.normal(scale=noise, size=(len(SAMPLES), 2))
    result = identify(keys_from_samples(SAMPLES, noisy, TIMES), assume=["global"])
    assert "key times" not in result.verdict
    assert (
        "within the samples' noise" in result.verdict
        or "even allowing for the samples' noise" in result.verdict
    )
    named = _named(result)
    if named == [("eberly", False)]:
        assert np.abs(result.fitting[0].dials - DIALS).max() < 1e3 * noise
    else:
        assert "too noisy to tell" in result.verdict, result.verdict
    if noise <= 1e-3:
        assert named == [("eberly", False)], result.verdict


def test_wrong_key_times_are_blamed_through_noise():
    """A wrong key time leaves a smooth miss along the segment, which noise does not hide."""
    spline = TCBSpline(POINTS, TIMES, rule="span")
    noisy = spline(SAMPLES) + np.random.default_rng(1).normal(scale=1e-6, size=(len(SAMPLES), 2))
    result = identify(keys_from_samples(SAMPLES, noisy, [0.0, 1.0, 2.0, 8.0]))
    assert result.verdict.startswith("Not a TCB curve with these key times: the samples of segment 2")


@pytest.mark.parametrize(
    ("samples", "key_times", "message"),
    [
        (np.linspace(0, 8, 9), TIMES, "key time 2 .3.5. is not one of the sample times"),
        (np.array([0, 0.5, 1, 2, 3.5, 4, 7, 8.0]), TIMES, "segment 0 .* has 3 samples"),
        (SAMPLES, [0.0, 1.0, 2.0], "beyond the key times"),
    ],
)
def test_bad_samples_say_what_is_missing(samples, key_times, message):
    spline = TCBSpline(POINTS, TIMES)
    with pytest.raises(IdentifyError, match=message):
        keys_from_samples(samples, spline(samples), key_times)


def test_cli_on_a_key_table_and_on_samples(tmp_path, capsys):
    spline = TCBSpline(POINTS, TIMES, tension=DIALS[0], continuity=DIALS[1], bias=DIALS[2], rule="span")
    table = tmp_path / "keys.csv"
    rows = ["t,x,y,in_x,in_y,out_x,out_y"]
    for t, p, tin, tout in zip(TIMES, POINTS, spline.incoming, spline.outgoing):
        rows.append(",".join(repr(float(v)) for v in (t, *p, *tin, *tout)))
    table.write_text("\ufeff" + "\r\n".join(rows) + "\r\n")  # as a spreadsheet saves it
    assert main(["identify", str(table), "--assume", "global"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("TCB with the span rule (assuming global)")
    assert "0.200000000  0.300000000 -0.400000000" in out
    samples = tmp_path / "samples.csv"
    lines = ["t,x,y,key"] + [
        f"{t!r},{x!r},{y!r},{int(t in TIMES)}"
        for t, (x, y) in zip(SAMPLES.tolist(), spline(SAMPLES).tolist())
    ]
    samples.write_text("\n".join(lines) + "\n")
    assert main(["identify", str(samples), "--assume", "global", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    fits = [c for c in report["candidates"] if c["fits"]]
    assert [(c["rule"], c["match_speed"]) for c in fits] == [("span", False)]
    assert np.allclose(fits[0]["dials"]["bias"], -0.4, atol=1e-9)


@pytest.mark.parametrize(
    ("content", "args", "message"),
    [
        ("t,x,y\n0,0,0\n1,1,1\n", [], "samples need their key times"),
        ("t,x,w\n0,0,0\n", [], "unknown column 'w'"),
        ("t,x,y,in_x,in_y\n0,0,0,0,0\n", [], "needs in_ and out_ columns"),
        ("t,x,y,key\n0,0,0,1\n1,1,1,1\n2,0,2,1\n", [], "has 2 samples"),
        ("t,x\n0,0\n1,nan\n", ["--key-times", "0,1"], "'nan', not a number"),
    ],
)
def test_cli_bad_input_is_one_error_line(tmp_path, capsys, content, args, message):
    path = tmp_path / "in.csv"
    path.write_text(content)
    assert main(["identify", str(path), *args]) == 1
    err = capsys.readouterr().err
    assert err.startswith("tcbviz: error:") and message in err and err.count("\n") == 1


def test_cli_refuses_a_fifo_and_a_device(tmp_path, capsys):
    import os

    fifo = tmp_path / "pipe.csv"
    os.mkfifo(fifo)
    assert main(["identify", str(fifo)]) == 1
    assert "is a FIFO" in capsys.readouterr().err
    assert main(["identify", "/dev/zero"]) == 1
    assert "is a device" in capsys.readouterr().err
    assert main(["identify", str(tmp_path / "x.csv"), "--assume", "gloabl"]) == 1
    capsys.readouterr()


@pytest.mark.parametrize("ends", ["natural", "duplicate", "reflect"])
def test_the_end_condition_is_named_when_the_dials_are_known(ends):
    """With one τγβ for every key, the first and last tangents tell the end conditions apart."""
    spline = TCBSpline(
        POINTS, TIMES, tension=DIALS[0], continuity=DIALS[1], bias=DIALS[2], rule="span", ends=ends
    )
    result = identify(keys_from_samples(SAMPLES, spline(SAMPLES), TIMES), assume=["global"])
    floor = float(np.max(result.fitting[0].floor))
    within = {name for name, residual, _ in result.ends if residual <= floor and name != "tangents"}
    assert within == {ends}


def test_identify_reads_a_gltf_file(tmp_path, capsys):
    """A .glb that tcbviz exported (float32 keys and tangents) is identified with its dials to 1e-5."""
    from tcbviz.export import export

    spline = TCBSpline(
        POINTS, TIMES, tension=DIALS[0], continuity=DIALS[1], bias=DIALS[2], rule="barry-goldman"
    )
    path = tmp_path / "curve.glb"
    path.write_bytes(export(spline, "glb"))
    assert main(["identify", str(path), "--assume", "global", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    fits = [c for c in report["candidates"] if c["fits"]]
    assert [(c["rule"], c["match_speed"]) for c in fits] == [("barry-goldman", False)]
    for name, value in zip(("tension", "continuity", "bias"), DIALS):
        assert np.allclose(fits[0]["dials"][name], value, atol=1e-5)


@pytest.mark.parametrize(
    ("assume", "message"),
    [
        (["tension"], "assume: tension needs a value, as tension=0; got None"),
        (["tension="], "assume: tension needs a value, as tension=0; got ''"),
        (["global=0"], "assume: global takes no value"),
        (["tension=٠.٢"], "assume: tension needs a value"),
        (["tension=0", "tension=0.5"], "assume: tension is given twice, as 0.0 and 0.5; give one value"),
    ],
)
def test_an_assumption_without_its_value_or_twice_is_refused(assume, message):
    """A missing value once meant tension = 1 (float(True)), and the last of two won."""
    spline = TCBSpline(POINTS, TIMES)
    keys = ObservedKeys.of(TIMES, POINTS, spline.incoming, spline.outgoing)
    with pytest.raises(IdentifyError, match=re.escape(message)):
        identify(keys, assume=assume)


# ---- dials on the boundary of [-1, 1] --------------------------------------------------------

BOUNDARY_KEYS = np.array([[0, 0], [3, 4], [7, 3], [9, 8], [13, 6], [16, 9]], float)
BOUNDARY_TIMES = np.array([0, 1, 2.5, 4, 4.5, 6.0])


@pytest.mark.parametrize("source", ["key table", "samples", "key table, global"])
@pytest.mark.parametrize("value", [-1.0, 1.0])
@pytest.mark.parametrize("dial", ["tension", "continuity", "bias"])
@pytest.mark.parametrize("rule", ["eberly", "kochanek-bartels", "span", "barry-goldman"])
def test_dials_on_the_boundary_are_recognised(rule, dial, value, source):
    """Was a bug: every rule x {tau, gamma, beta} = +-1 from samples was "Not a TCB curve": the
    bounded solver stays strictly inside [-1, 1], and gamma = -1 is plain linear
    interpolation, tau = 1 the note's Figure 4. Oracle: TCBSpline made the curve, so the rule
    that made it fits, with the dial at the value it was given."""
    spline = TCBSpline(BOUNDARY_KEYS, BOUNDARY_TIMES, rule=rule, **{dial: value})
    if source == "samples":
        t = np.union1d(np.linspace(0, 6, 301), BOUNDARY_TIMES)
        keys = keys_from_samples(t, spline(t), BOUNDARY_TIMES)
    else:
        table = spline.hermite_keys()
        keys = ObservedKeys.of(table.times, table.values, table.incoming, table.outgoing)
    result = identify(keys, assume=["global"] if source.endswith("global") else None)
    fitting = [c for c in result.fitting if c.rule == rule]
    assert fitting, result.verdict
    j = ["tension", "continuity", "bias"].index(dial)
    assert np.abs(fitting[0].dials[:, j] - value).max() < 1e-6, fitting[0].dials


# ---- 1-D tables with one set of dials -------------------------------------------------------

ONE_D_GLOBAL = [  # 1-D key tables that old identify called not TCB under --assume global
    (
        "eberly",
        [-3.936, -0.93, -7.319, -1.938, -5.931, -4.754],
        [0.0, 0.985, 2.544, 5.49, 8.382, 10.612],
        [0.074, -0.402, -0.611],
    ),
    (
        "eberly",
        [8.898, 6.249, 9.59, -6.052, -0.457],
        [0.0, 1.919, 2.82, 3.301, 4.835],
        [0.251, -0.209, 0.877],
    ),
    ("kochanek-bartels", [-1.275, 6.141, -5.307, 6.991], [0.0, 0.763, 2.732, 5.227], [0.779, -0.608, 0.58]),
    ("kochanek-bartels", [-7.063, 9.469, -4.691, 7.842], [0.0, 0.266, 0.494, 1.609], [0.776, 0.524, -0.204]),
    (
        "kochanek-bartels",
        [-4.689, -6.146, -2.65, -9.68, -1.234, -9.055],
        [0.0, 0.809, 1.932, 2.483, 4.002, 6.128],
        [-0.29, 0.769, 0.648],
    ),
    ("kochanek-bartels", [-9.067, 9.017, -5.839, -0.436], [0.0, 0.91, 1.746, 4.706], [0.728, 0.058, -0.79]),
    (
        "span",
        [3.337, 7.081, -8.532, 0.37, -9.469, -6.972, -9.43],
        [0.0, 1.123, 2.782, 5.187, 7.316, 10.109, 11.681],
        [0.364, 0.662, -0.707],
    ),
    ("span", [-7.06, 6.042, -5.58, -0.486], [0.0, 2.338, 3.241, 4.175], [-0.878, 0.72, -0.84]),
    (
        "span",
        [8.213, -8.554, 3.18, -8.934, 1.644, 2.478, 1.735],
        [0.0, 1.918, 2.583, 5.395, 6.432, 8.143, 9.554],
        [0.552, -0.749, -0.238],
    ),
    ("span", [6.988, -4.36, 9.192, -6.007], [0.0, 0.52, 2.303, 4.527], [0.338, -0.887, 0.868]),
    (
        "span",
        [-0.861, 8.8, -6.937, 7.743, -3.685, 4.943, 6.853],
        [0.0, 2.214, 4.184, 6.989, 9.37, 10.747, 11.761],
        [-0.618, 0.022, -0.488],
    ),
    (
        "barry-goldman",
        [4.655, 9.321, -0.229, -0.895, 0.907, -2.776],
        [0.0, 1.792, 3.084, 4.699, 6.857, 8.16],
        [-0.608, 0.595, 0.8],
    ),
]


@pytest.mark.parametrize(("rule", "points", "times", "dials"), ONE_D_GLOBAL)
def test_a_1d_table_with_global_dials_is_named_at_every_rule(rule, points, times, dials):
    """Was a bug: the linear estimate of a 1-D table can start the solver in the corner tau = 1,
    where every tangent and its gradient vanish, and "Not a TCB curve" followed for 1-2 in
    40 random tables per rule. Oracle: TCBSpline made each table with ``dials``, so that rule
    fits, with those dials."""
    spline = TCBSpline(
        np.array(points)[:, None], times, rule=rule, tension=dials[0], continuity=dials[1], bias=dials[2]
    )
    table = spline.hermite_keys()
    result = identify(
        ObservedKeys.of(table.times, table.values, table.incoming, table.outgoing), assume=["global"]
    )
    fitting = [c for c in result.fitting if c.rule == rule]
    assert fitting, result.verdict
    np.testing.assert_allclose(fitting[0].dials[0], dials, atol=1e-6)


@settings(max_examples=40)
@given(
    rule=st.sampled_from(RULE_NAMES),
    ends=st.sampled_from(["natural", "duplicate", "reflect"]),
    seed=st.integers(0, 2**32 - 1),
    tension=st.floats(-0.9, 0.9),
    bias=st.floats(-0.9, 0.9),
)
def test_continuity_0_names_one_curve_and_its_ends(rule, ends, seed, tension, bias):
    """Every tool's default. There a C¹ rule and its match_speed are one curve (the tangents
    are already equal, so eqs (12)-(13) change nothing): that is said, not counted as two
    hypotheses, and the end condition is decided. Oracle: the generating TCBSpline."""
    rng = np.random.default_rng(seed)
    points = rng.normal(size=(7, 2)) * 10
    times = np.concatenate([[0.0], np.cumsum(rng.uniform(0.5, 2.0, 6))])
    spline = TCBSpline(points, times, tension=tension, continuity=0.0, bias=bias, rule=rule, ends=ends)
    h = spline.hermite_keys()
    result = identify(ObservedKeys.of(h.times, h.values, h.incoming, h.outgoing), assume=["global"])
    if rule == "kochanek-bartels":  # not C¹ at uneven times: match_speed is another curve
        assert _named(result) == [(rule, False)]
        assert result.verdict.startswith(f"TCB with the {rule} rule (assuming global)")
    else:
        assert sorted(_named(result)) == [(rule, False), (rule, True)]
        assert result.verdict.startswith(f"TCB with the {rule} rule, with or without match_speed")
        assert "continuity 0 at every key" in result.verdict
    chosen = {name for name, _, note in result.ends if note and name != "tangents"}
    if ends == "reflect" and abs(bias) < 1e-6:
        # with γ = β = 0, a = b: the reflected phantom's ½(a + b) c₊ is the doubled duplicate's
        # b c₊, so near β = 0 the two end conditions are one within noise
        assert chosen in ({ends}, {ends, "doubled duplicate"}), result.report()
    else:
        assert chosen == {ends}, result.report()


@settings(max_examples=30)
@given(
    rule=st.sampled_from(RULE_NAMES),
    seed=st.integers(0, 2**32 - 1),
    dials=st.tuples(st.floats(-0.8, 0.8), st.floats(-0.8, 0.8), st.floats(-0.8, 0.8)),
    spec=st.sampled_from([".6f", "g", ".4f"]),
)
def test_rounded_samples_name_their_rule_or_say_too_noisy(rule, seed, dials, spec):
    """Samples of a random curve written as %f or %g and read back: the generating rule (alone,
    or as one curve with its match_speed), or too noisy to tell; never another rule, never the
    key times. Oracle: the generating TCBSpline."""
    rng = np.random.default_rng(seed)
    points = rng.normal(size=(6, 2)) * 10
    times = np.concatenate([[0.0], np.cumsum(rng.uniform(0.5, 2.0, 5))])
    samples = np.union1d(np.linspace(times[0], times[-1], 301), times)
    spline = TCBSpline(points, times, tension=dials[0], continuity=dials[1], bias=dials[2], rule=rule)
    result = identify(keys_from_samples(samples, _printed(spline(samples), spec), times), assume=["global"])
    assert "key times" not in result.verdict, result.verdict
    named = _named(result)
    if len(named) == 1 or (result.alike and len(result.alike[0]) == len(named)):
        assert (rule, False) in named, result.verdict
    else:
        assert "too noisy to tell" in result.verdict or "too noisy to identify" in result.verdict, (
            result.verdict
        )


def test_the_jacobian_by_key_is_each_dials_own_forward_difference():
    """``_fit``'s Jacobian moves one dial of every key at once. Oracles: the dense forward
    difference, one dial of one key at a time (computed here), to the bit, which holds only
    if each key's tangents depend on its own dials alone; and scipy's ``approx_fprime``."""
    from scipy.optimize import approx_fprime

    from tcbviz.conformance._tangent_model import STEP, jacobian_by_key, predict_tangents

    rng = np.random.default_rng(7)
    m, points = 5, rng.normal(size=(7, 2))
    steps = rng.uniform(0.5, 2.0, size=6)
    around = (*(np.diff(points, axis=0)[s] for s in (slice(0, -1), slice(1, None))), steps[:-1], steps[1:])

    def errors(theta):
        tin, tout = predict_tangents("kochanek-bartels", True, theta.reshape(m, 3), around)
        return np.concatenate([tin, tout], axis=1).ravel()

    theta = rng.uniform(-0.9, 0.9, size=3 * m)
    theta[[2, 7]] = 1.0 - STEP / 2  # a step forward would leave [-1, 1]: taken backwards
    J = jacobian_by_key(errors, m, 3)(theta)
    f0, dense = errors(theta), np.zeros_like(J)
    for column in range(theta.size):
        moved = theta.copy()
        moved[column] += -STEP if theta[column] + STEP > 1.0 else STEP
        dense[:, column] = (errors(moved) - f0) / (moved[column] - theta[column])
    assert np.array_equal(J, dense)
    assert np.count_nonzero(J) <= m * 4 * 3  # block diagonal: 4 residuals by 3 dials per key
    assert np.allclose(J, approx_fprime(theta, errors), atol=1e-5)


@pytest.mark.parametrize("matched", [False, True])
@pytest.mark.parametrize("rule", ["eberly", "kochanek-bartels", "span", "barry-goldman", "stretched"])
def test_the_solvers_linear_model_is_the_rule_and_its_jacobian_the_rules_derivative(rule, matched):
    """``_fit`` solves on the tangents written as ``a u + b v`` with an exact Jacobian. Oracles:
    the rule's own tangents (``predict_tangents``), to rounding, and scipy's central
    difference of them (``approx_derivative``), on uneven steps in 3-D."""
    from scipy.optimize._numdiff import approx_derivative

    from tcbviz.conformance._tangent_model import basis, linear_model, predict_tangents

    rng = np.random.default_rng(11)
    points, steps = rng.normal(size=(8, 3)), rng.uniform(0.3, 3.0, size=7)
    chords = np.diff(points, axis=0)
    around = (chords[:-1], chords[1:], steps[:-1], steps[1:])
    m, scale = 6, rng.uniform(0.5, 4.0, size=6)
    predict, derivative = linear_model(basis(rule, around), matched, scale)
    dials = rng.uniform(-0.9, 0.9, size=(m, 3))

    def rule_itself(theta):
        tin, tout = predict_tangents(rule, matched, theta.reshape(m, 3), around)
        return (np.concatenate([tin, tout], axis=1) / scale[:, None]).ravel()

    assert np.allclose(
        np.concatenate(predict(dials), axis=1).ravel(), rule_itself(dials.ravel()), rtol=0, atol=1e-14
    )
    numeric = approx_derivative(rule_itself, dials.ravel(), method="3-point")  # (m * 6, m * 3)
    exact = derivative(dials)  # (m, 6, 3): each key's rows by its own dials
    blocks = numeric.reshape(m, 6, m, 3)[np.arange(m), :, np.arange(m), :]
    assert np.allclose(exact, blocks, rtol=0, atol=1e-8)
    assert np.count_nonzero(numeric) == np.count_nonzero(blocks)  # no key's tangents on another's dials
