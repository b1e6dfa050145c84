"""Real engines' TCB splines, modelled from their sources (``engines.py``), through the harness.

Oracle: each engine's own source (Doom 3, LightWave, lib3ds, Westwood, Qt), as read for its
model: the diagnosis must name what that source does (its rule, its ends, its dial
conventions, its precision), and an engine's
float32 build must pass exactly the cases its float64 build passes. The controls (three.js's
Catmull-Rom and scipy's natural cubic) are not TCB with times: one is named as the uniform
spline it is, the other as nothing known.
"""

from __future__ import annotations

import warnings
from functools import cache, partial

import engines
import numpy as np
import pytest

from tcbviz.conformance import _harness as harness
from tcbviz.conformance import _vectors as vectors

DOC = vectors.load()
OUTSIDE_FLOAT32 = {case["id"] for case in DOC["cases"] if "rtol" not in case["float32"]}

#: (model, what it declares, computes in float32, what the diagnosis must say)
ENGINES = {
    "Doom 3": (
        engines.doom3, engines.DOOM3_SUPPORTS, True,
        "the span rule for every case, reflect ends for every open curve reproduces all",
    ),
    "LightWave envelope.c": (
        engines.lightwave, engines.LIGHTWAVE_SUPPORTS, True,
        "the span rule for every case, duplicate ends with the end tangents doubled "
        "(LightWave's first key) for every open curve reproduces all",
    ),
    "lib3ds": (
        engines.lib3ds, engines.LIB3DS_SUPPORTS, True,
        "span factors blended toward 1 by |continuity| (lib3ds) for every case, reflect ends for "
        "every open curve reproduces all",
    ),
    "Westwood WWMath": (
        engines.westwood, engines.WESTWOOD_SUPPORTS, True,
        "the span rule for every case, continuity with the opposite sign reproduces every key but "
        "the end keys",
    ),
    "Qt QEasingCurve": (
        engines.qt_tcb, engines.QT_SUPPORTS, False,
        "a uniform spline stretched over the key times (eqs 6-7 per segment) for every case "
        "reproduces every key but the end keys",
    ),
    "three.js CatmullRomCurve3": (
        engines.threejs_catmullrom, engines.THREEJS_SUPPORTS, False,
        "a uniform spline stretched over the key times (eqs 6-7 per segment) for every case, "
        "reflect ends for every open curve reproduces all",
    ),
    "scipy natural cubic": (
        engines.scipy_natural_cubic, engines.SCIPY_SUPPORTS, False,
        "no known variant reproduces this tool",
    ),
}  # fmt: skip


def _run(model, supports, precision):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # float32 overflow in the 1e30 case is the point
        return harness.run(model, supports=supports, precision=precision)


@cache
def _model_report(name: str, build: str):
    """Engine ``name``'s model judged in its own build: ``"own"`` (float32 for the four float
    engines, judged so) or ``"float64"`` (their double build, or Qt's own). One run per test
    run: several tests here read the same report."""
    model, supports, in_float32, _ = ENGINES[name]
    if build == "float64" and in_float32:
        model = partial(model, dtype=np.float64)
    return _run(model, supports, "float32" if build == "own" and in_float32 else "float64")


@cache
def _model_summary(name: str, build: str) -> list[str]:
    """The lines of :func:`_model_report`'s summary, its diagnosis first (computed once)."""
    return _model_report(name, build).summary().splitlines()


@pytest.mark.parametrize("name", ENGINES)
def test_each_engine_gets_the_diagnosis_its_source_says(name):
    _, _, _, sentence = ENGINES[name]
    assert _model_report(name, "own").failed, "each engine differs from the cases somewhere"
    first = _model_summary(name, "own")[0]
    assert first.startswith("diagnosis: ") and sentence in first, first


@pytest.mark.parametrize("name", [name for name, row in ENGINES.items() if row[2]])
def test_a_float32_engine_passes_what_its_float64_build_passes(name):
    """The float32 profile changes no verdict: the same cases pass, but those float32 cannot hold."""
    in_float32, in_float64 = _model_report(name, "own"), _model_report(name, "float64")
    assert set(in_float32.passed) == set(in_float64.passed) - OUTSIDE_FLOAT32
    assert set(in_float32.failed) == set(in_float64.failed) - OUTSIDE_FLOAT32
    assert set(in_float32.not_applicable) >= OUTSIDE_FLOAT32


@pytest.mark.parametrize("name", [name for name, row in ENGINES.items() if row[2]])
def test_a_float32_engine_judged_in_float64_is_named_as_float32(name):
    """Judged at float64's tolerance every case fails; the diagnosis says why and what to run."""
    model, supports, _, sentence = ENGINES[name]
    report = _run(model, supports, "float64")
    assert not report.passed
    diagnosis = report.diagnosis()
    assert "computed in float32 (judge it with precision='float32')" in diagnosis, diagnosis
    assert sentence.split(" reproduces")[0] in diagnosis


class _Float32Storage:
    """tcbviz's curve with every input and output rounded to float32."""

    def __init__(self, built):
        self.built = built

    def tangents(self):
        return tuple(np.float32(x) for x in self.built.tangents())

    def evaluate(self, segment, t, order):
        return np.float32(self.built.evaluate(segment, float(np.float32(t)), order))


def _float32_reference(inputs):
    from dataclasses import replace

    rounded = {
        name: np.asarray(getattr(inputs, name), dtype=np.float32).astype(np.float64)
        for name in ("points", "times", "tension", "continuity", "bias")
    }
    if inputs.end_tangents is not None:
        rounded["end_tangents"] = tuple(np.float32(v).astype(np.float64) for v in inputs.end_tangents)
    if not np.all(np.isfinite(rounded["points"])) or np.any((rounded["points"] == 0) != (inputs.points == 0)):
        raise AssertionError("the float32 profile ran a case float32 cannot hold")
    return _Float32Storage(harness.tcbviz_implementation(replace(inputs, **rounded)))


def test_the_reference_read_and_written_in_float32_passes_every_float32_case_and_no_float64_one():
    """Oracle: the tolerance's own derivation. Rounding every input and output to float32 is
    the input-rounding part of the profile; it must pass all of it and fail float64's."""
    report = _run(_float32_reference, None, "float32")
    assert not report.failed and set(report.not_applicable) == OUTSIDE_FLOAT32
    assert max(r.worst for r in report.results if r.status == "pass") < 0.01  # measured 0.0008
    assert len(_run(_float32_reference, None, "float64").passed) < len(DOC["cases"]) // 10


def test_every_case_has_a_float32_profile_derived_from_its_input_rounding():
    for case in DOC["cases"]:
        profile = case["float32"]
        if case["id"] in OUTSIDE_FLOAT32:
            assert case["keys"] and profile["not_applicable"].startswith("its coordinates ")
            assert case["id"].split("/")[0] in ("huge", "tiny")
            continue
        rtol, moved = float(profile["rtol"][0]), float(profile["input_rounding"][0])
        assert vectors.FLOAT32_RTOL + 2 * moved <= rtol <= 1.1 * (vectors.FLOAT32_RTOL + 2 * moved) + 1e-5


def test_an_unknown_precision_is_refused():
    with pytest.raises(ValueError, match="precision must be one of float64, float32; got 'float16'"):
        harness.run(harness.tcbviz_implementation, precision="float16")


# ---- identify on the same engines ------------------------------------------------------------

_KEYS = np.array([[0, 0], [1, 2], [3, 1], [4, 4], [6, 0], [7, 2]], dtype=float)
_TIMES = np.array([0.0, 1.0, 3.5, 4.0, 7.0, 8.0])


def _engine_samples(model, dials):
    """Dense samples of an engine's curve (one global τ, γ, β) as identify reads a tool's output."""
    from tcbviz.conformance import CaseInputs

    n = len(_KEYS)
    inputs = CaseInputs(
        "identify", _KEYS, _TIMES, *(np.full(n, v) for v in dials), "span", "reflect", False, None, {}
    )
    if model in (engines.threejs_catmullrom, engines.scipy_natural_cubic, engines.qt_tcb):
        built = model(inputs)
    else:
        built = model(inputs, np.float64)
    last = len(_TIMES) - 2
    t = np.concatenate(
        [np.linspace(_TIMES[i], _TIMES[i + 1], 60, endpoint=i == last) for i in range(last + 1)]
    )
    segment = np.minimum(np.searchsorted(_TIMES, t, side="right") - 1, last)
    return t, np.array([built.evaluate(int(s), float(x), 0) for s, x in zip(segment, t)])


@pytest.mark.parametrize(
    ("model", "dials", "verdict", "ends"),
    [
        (engines.doom3, (0.2, 0.3, -0.4), "TCB with the span rule (assuming global)", {"reflect"}),
        (
            engines.lightwave,
            (0.2, 0.3, -0.4),
            "TCB with the span rule (assuming global)",
            {"doubled duplicate"},
        ),
        (
            engines.threejs_catmullrom,
            (0.0, 0.0, 0.0),
            "TCB with a uniform spline stretched over the key times (three.js's 'catmullrom' curve",
            {"reflect", "doubled duplicate"},  # one end tangent when γ = β = 0: ½(a + b) = b
        ),
        (engines.westwood, (0.2, 0.3, -0.4), "TCB with the span rule (assuming global)", set()),
        (engines.qt_tcb, (0.2, 0.3, -0.4), "TCB with a uniform spline stretched over the key times", set()),
        (
            engines.lib3ds,
            (0.2, 0.3, -0.4),
            "TCB with the span rule with its factors blended toward 1 by |continuity| (lib3ds)",
            {"reflect"},
        ),
        (engines.scipy_natural_cubic, (0.2, 0.3, -0.4), "Not a TCB curve under any of the four rules", None),
    ],
    ids=["Doom 3", "LightWave", "three.js", "Westwood", "Qt", "lib3ds", "scipy"],
)
def test_identify_names_each_engine_from_its_samples(model, dials, verdict, ends):
    """Oracle: the engines' sources, as modelled. identify sees only samples of the curve."""
    from tcbviz.conformance import identify, keys_from_samples

    result = identify(keys_from_samples(*_engine_samples(model, dials), _TIMES), assume=["global"])
    assert result.verdict.startswith(verdict), result.verdict
    if ends is not None:
        assert {name for name, _, note in result.ends if note and name != "tangents"} == ends, result.report()
    if model is engines.qt_tcb:  # its end keys take β = -1 and +1 whatever they are given
        assert "match no end condition" in result.verdict
    if model is engines.westwood:  # its continuity reads with the opposite sign, its ends are its own
        assert result.fitting[0].dials[0, 1] == pytest.approx(-0.3, abs=1e-9)
        assert "match no end condition" in result.verdict and "nearest, duplicate" in result.verdict
    if model is engines.scipy_natural_cubic:  # no TCB at all: where the nearest misses is named
        assert "misses key " in result.verdict


# ---- the real three.js, through the JavaScript harness ---------------------------------------


def test_the_real_three_js_through_the_js_harness_is_the_stretched_reading_with_reflect_ends():
    """Oracle: three.js itself (npm three, pinned in .ci/node), not a model: its
    CatmullRomCurve3 run as a tool by run_vectors.js, diagnosed by tcbviz from the recording.
    It must be what its model above is, on every case it can express."""
    import os
    import shutil
    import subprocess
    import sys
    from importlib.resources import files

    from helpers import ROOT, require

    three = ROOT / ".ci" / "node" / "node_modules" / "three" / "build" / "three.cjs"
    require(three.exists() and shutil.which("node") is not None, "three.js and node (npm ci in .ci/node)")
    harness_js = files("tcbviz.conformance") / "run_vectors.js"
    vectors_json = files("tcbviz.conformance") / "data" / "vectors.json"
    tool = ROOT / "tests" / "conformance" / "js" / "threejs_tool.js"
    env = {**os.environ, "THREE_PATH": str(three), "TCBVIZ": f"{sys.executable} -m tcbviz"}
    done = subprocess.run(
        ["node", str(harness_js), str(vectors_json), str(tool)],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    assert done.returncode == 1, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0] == (
        "diagnosis: a uniform spline stretched over the key times (eqs 6-7 per segment) for every "
        "case, reflect ends for every open curve reproduces all 48 applicable cases (tcbviz's curves "
        "so read, within the vectors' tolerance)"
    )
    model = _run(engines.threejs_catmullrom, engines.THREEJS_SUPPORTS, "float64")
    fails = {line[5:].split(": ", 1)[0] for line in lines if line.startswith("FAIL ")}
    assert fails == set(model.failed)  # the real library and its model fail the same cases
    assert lines[-1] == (
        f"{len(model.passed)} passed, {len(model.failed)} failed, {len(model.not_applicable)} "
        f"not applicable, of {len(DOC['cases'])} cases"
    )


# ---- the same engines in C, through the C harness ----------------------------------------------


@pytest.mark.parametrize(
    ("name", "source"),
    [
        ("Doom 3", "doom3.c"),
        ("LightWave envelope.c", "lightwave.c"),
        ("lib3ds", "lib3ds.c"),
        ("Westwood WWMath", "westwood.c"),
        ("Qt QEasingCurve", "qt.c"),
    ],
)
def test_each_c_engine_gets_the_same_diagnosis_and_failures_through_the_c_harness(name, source, tmp_path):
    """Oracle: the Python model of the same source. The C model (tests/conformance/c/: in float
    with -DTCB_FLOAT32 and as a double build for the four float engines, in double for Qt) runs
    inside the shipped C harness through -DTCB_IMPLEMENTATION; its first line is tcbviz's
    diagnosis of its recording, and it fails exactly the cases the Python model fails."""
    import os
    import subprocess
    import sys
    from importlib.resources import files

    from helpers import ROOT
    from test_conformance import _compile_c_harness

    _, supports, in_float32, _ = ENGINES[name]
    declared = ["--ends", ",".join(supports.ends), "--no-match-speed"]
    implementation = f'-DTCB_IMPLEMENTATION="{ROOT / "tests" / "conformance" / "c" / source}"'
    vectors_json = str(files("tcbviz.conformance") / "data" / "vectors.json")
    env = {**os.environ, "TCBVIZ": f"{sys.executable} -m tcbviz"}
    builds = [("float32", ["-DTCB_FLOAT32"], "own")] if in_float32 else []
    builds.append(("float64", [], "float64"))
    runs = []  # each build's harness runs (and its diagnosis subprocess) while the model's is computed
    for precision, defines, _ in builds:
        folder = tmp_path / precision
        folder.mkdir()
        binary = _compile_c_harness(folder, implementation, *defines)
        command = [binary, *declared, "--precision", precision, vectors_json]
        pipes = {"stdout": subprocess.PIPE, "stderr": subprocess.PIPE}
        runs.append(subprocess.Popen(command, **pipes, text=True, env=env))
    try:
        for (precision, _, build), run in zip(builds, runs):
            python, first = _model_report(name, build), _model_summary(name, build)[0]
            stdout, _ = run.communicate(timeout=180)
            lines = stdout.splitlines()
            assert run.returncode == 1 and lines[0] == first, (precision, lines[0])
            failing = {line[5:].split(": ", 1)[0] for line in lines if line.startswith("FAIL ")}
            assert failing == set(python.failed)
    finally:  # a build left running by a failed assertion
        for run in runs:
            if run.poll() is None:
                run.kill()
                run.communicate()
