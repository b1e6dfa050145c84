"""The conformance vectors: what they hold, that they are right, and that they tell tools apart.

Oracles: the note's equations in 200-bit arithmetic (``tcbviz.conformance._exact``, a second
implementation written from the equations), against which tcbviz's float64 evaluator, the
browser port ``tcb.js`` and the C reference harness are each held; VTK's vtkKochanekSpline
and the ``splines`` package, which must pass exactly the cases of their own rule; and two
validators for the file's form: ``jsonschema`` that the schema is a Draft 2020-12 schema and
that it refuses a malformed case, ``jsonschema-rs`` that the whole file meets it.
"""

from __future__ import annotations

import copy
import itertools
import json
import re
import shutil
import subprocess
from importlib.resources import files
from pathlib import Path

import jsonschema
import jsonschema_rs
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from tcbviz.cli import main
from tcbviz.conformance import _harness as harness
from tcbviz.conformance import _peers as peers
from tcbviz.conformance import _vectors as vectors
from tcbviz.core._tangents import RULES

HERE = files("tcbviz.conformance")
VECTORS = Path(str(HERE / "data" / "vectors.json"))
DOC = vectors.load()
CASES = {case["id"]: case for case in DOC["cases"]}


def test_the_file_validates_against_its_schema():
    """The whole 3.8 MB file through jsonschema-rs, in 0.03 s where jsonschema takes 4 s; both
    refuse the same malformed case (the next test)."""
    jsonschema.Draft202012Validator.check_schema(vectors.schema())
    jsonschema_rs.Draft202012Validator(vectors.schema()).validate(DOC)


def test_the_schema_refuses_a_malformed_file():
    """The schema can fail: a number that is not a [decimal, hex] pair is refused."""
    broken = {**DOC, "cases": [copy.deepcopy(DOC["cases"][0])]}
    fast = jsonschema_rs.Draft202012Validator(vectors.schema())
    jsonschema.validate(broken, vectors.schema(), cls=jsonschema.Draft202012Validator)
    fast.validate(broken)
    broken["cases"][0]["times"][0] = 0.0
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(broken, vectors.schema(), cls=jsonschema.Draft202012Validator)
    with pytest.raises(jsonschema_rs.ValidationError, match=r"is not of type"):
        fast.validate(broken)


def test_regenerating_gives_the_shipped_bytes():
    """Exact arithmetic rounded once: the same file on any machine (and the shipped file is current),
    whatever mpmath's global precision another test or a user has set (here 20 bits)."""
    import mpmath

    saved = mpmath.mp.prec
    try:
        mpmath.mp.prec = 20
        assert vectors.dumps(vectors.generate()) == VECTORS.read_bytes()
    finally:
        mpmath.mp.prec = saved


def _floats(node):
    pair = isinstance(node, list) and len(node) == 2 and all(isinstance(x, str) for x in node)
    if pair and node[1].lstrip("-").startswith("0x"):
        yield node
        return
    if isinstance(node, list):
        for x in node:
            yield from _floats(x)
    elif isinstance(node, dict):
        for x in node.values():
            yield from _floats(x)


def test_every_decimal_and_hex_name_the_same_float64_and_the_decimal_is_shortest():
    pairs = list(_floats(DOC["cases"]))
    assert len(pairs) > 40_000
    for decimal, hexadecimal in pairs:
        value = float.fromhex(hexadecimal)
        assert float(decimal) == value, (decimal, hexadecimal)
        assert repr(value) == decimal  # the shortest round-trip repr


def test_ids_are_unique_and_say_what_a_mismatch_means():
    assert len(CASES) == len(DOC["cases"])
    for case in DOC["cases"]:
        assert case["id"].split("/")[:4] == [
            case["id"].split("/")[0],
            case["rule"],
            case["ends"],
            "matched" if case["match_speed"] else "free",
        ]
        assert case["rule"] in case["rules"]
        assert len(case["mismatch"]) > 40 and len(case["about"]) > 20


def test_dials_at_the_ends_of_their_range_meet_every_end_condition():
    """A tool with one fixed end condition (most engines) still meets tau, gamma, beta = +-1
    and 0 at every key, under each rule."""
    for rule in RULES:
        for ends in ("natural", "duplicate", "reflect", "closed", "tangents"):
            ids = {c["id"].split("/")[-1] for c in DOC["cases"] if c["rule"] == rule and c["ends"] == ends}
            wanted = {"zero", "tension+1", "tension-1", "continuity+1", "continuity-1", "bias+1", "bias-1"}
            assert wanted | {"extremes"} <= ids, (rule, ends, sorted(wanted - ids))


def test_coverage_is_what_the_issue_asks_for():
    cases = DOC["cases"]
    combos = {(c["rule"], c["ends"], c["match_speed"]) for c in cases}
    for rule in RULES:
        for ends in ("natural", "duplicate", "reflect", "closed", "tangents"):
            for match in (False, True):
                assert (rule, ends, match) in combos
    for dial in ("tension", "continuity", "bias"):
        values = {float(x[0]) for c in cases for x in c[dial]}
        assert {-1.0, 0.0, 1.0} <= values and any(-1 < v < 1 and v != 0 for v in values), dial
    n_open = {len(c["points"]) for c in cases if c["ends"] != "closed"}
    n_closed = {len(c["points"]) for c in cases if c["ends"] == "closed"}
    assert {2, 3} <= n_open and {2, 3} <= n_closed
    assert {c["dim"] for c in cases} == {1, 2, 3}
    magnitudes = {max(abs(float(x[0])) for row in c["points"] for x in row) for c in cases}
    assert max(magnitudes) >= 1e155 and min(magnitudes) <= 1e-155  # past the squares' limits
    ratios = []
    for c in cases:
        times = [float(x[0]) for x in c["times"]]
        steps = [b - a for a, b in itertools.pairwise(times)]
        ratios.append(max(steps) / min(steps))
    assert max(ratios) >= 1e3
    keys = {c["id"].split("/")[0] for c in cases}
    assert {"collinear", "repeated"} <= keys
    # the key times, the midpoints and random times; both sides of every interior key
    wheres = {s["where"] for c in cases for s in c["samples"]}
    assert wheres == {"start", "middle", "inside", "end"}


def test_tcbviz_passes_every_case_well_inside_the_tolerance():
    report = harness.run(harness.tcbviz_implementation)
    assert report.failed == [] and report.not_applicable == []
    worst = max(r.worst for r in report.results)
    # measured 0.0032 of the tolerance (about 28 roundings of the scale)
    assert worst < 0.05, worst


_VALUES = st.sampled_from([0.0, -0.0, 1.0, 1.0 + 2**-52, -3.5, 1e-310, 1e300, -1e300, np.inf, np.nan])


@given(
    st.lists(st.tuples(_VALUES, _VALUES), min_size=1, max_size=4),
    st.sampled_from([1e-12, 1e-6, 1.0]),
    st.sampled_from([0.0, 1e-300, 1e-5, 1.0, 1e300, -1.0, np.inf, np.nan]),
)
def test_the_error_over_the_tolerance_is_numpys_to_the_bit(pairs, rtol, scale):
    """Oracle: the ratio written with numpy's array operations (a non-finite error counts as
    infinitely many tolerances, a zero tolerance passes only the exact value), which the
    checker computed until it took Python floats for a key's few coordinates."""
    got, want = (np.array(side) for side in zip(*pairs))
    limit = rtol * scale
    with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
        error = np.abs(got - want)
        expected = float(np.max(np.where(np.isfinite(error), error / limit, np.inf)))
    if limit == 0.0:
        expected = 0.0 if np.array_equal(got, want) else np.inf
    ratio, message = harness._compare_values(got, want, scale, rtol, "x")
    assert ratio == expected or (np.isnan(ratio) and np.isnan(expected))
    assert bool(message) == (ratio > 1.0)


def test_the_checker_fails_a_value_just_outside_the_tolerance():
    """The harness can fail: one expected coordinate moved by 2 tolerances fails that case only."""
    doc = copy.deepcopy(DOC)
    case = next(c for c in doc["cases"] if c["id"] == "wave5/span/reflect/free/per-key")
    sample = case["samples"][7]
    scale = float(case["segments"][sample["segment"]]["scale"][0])
    for factor, fails in ((2.0, True), (0.5, False)):
        moved = copy.deepcopy(doc)
        target = next(c for c in moved["cases"] if c["id"] == case["id"])
        value = float(sample["position"][0][0]) + factor * 1e-12 * scale
        target["samples"][7]["position"][0] = vectors.encode(value)
        report = harness.run(harness.tcbviz_implementation, moved)
        assert report.failed == ([case["id"]] if fails else [])


NODE = shutil.which("node")


def _js_port(folder: Path, name: str, exports: str) -> Path:
    """A port of tcb.js for run_vectors.js: ``exports`` (JavaScript, with ``TCB`` in scope)."""
    port = folder / name
    tcb = (HERE.parent / "site" / "explorer" / "tcb.js").as_posix()
    port.write_text(f"const TCB = require({json.dumps(tcb)});\n{exports}")
    return port


FLIPPED_PORT = (
    "module.exports = Object.assign({}, TCB, { build: (o) => TCB.build(Object.assign({}, o, "
    "{ continuity: o.continuity.map((x) => -x) })) });\n"
)


def _all_passed(passed: int, not_applicable: int) -> str:
    """The last line of the C and JS harnesses when no applicable case fails."""
    return f"{passed} passed, 0 failed, {not_applicable} not applicable, of {len(CASES)} cases"


def test_tcb_js_passes_every_case_through_the_shipped_js_harness():
    assert NODE is not None, "node runs the browser port's tests on every machine of this kind"
    done = subprocess.run(
        [NODE, str(HERE / "run_vectors.js"), str(VECTORS)], capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr
    assert done.stdout.strip().endswith(
        f"{len(CASES)} passed, 0 failed, 0 not applicable, of {len(CASES)} cases"
    )


def _compile_c_harness(directory: Path, *defines: str) -> Path:
    """The C reference harness, compiled with cc against Debian's libcjson (.ci/setup --tests)."""
    from helpers import require

    cc = shutil.which("cc")
    require(
        cc is not None and Path("/usr/include/cjson/cJSON.h").exists(), "cc (Debian's gcc) with libcjson-dev"
    )
    binary = directory / "tcb_conformance"
    source = str(HERE / "c" / "tcb_conformance.c")
    flags = ["-std=c99", "-O2", "-Wall", "-Wextra", "-Wpedantic", "-Werror", *defines]
    done = subprocess.run(
        [cc, *flags, "-o", str(binary), source, "-lcjson", "-lm"], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    return binary


@pytest.fixture(scope="module")
def c_harness(tmp_path_factory) -> Path:
    return _compile_c_harness(tmp_path_factory.mktemp("c"))


OUTSIDE_FLOAT32 = {cid for cid, case in CASES.items() if "rtol" not in case["float32"]}


def test_the_c_harness_built_in_float32_passes_the_float32_profile_and_only_it(c_harness, tmp_path):
    """Oracle: the same C code in float (-DTCB_FLOAT32), as most engines are. At float64's
    tolerance it fails every case; at each case's float32 tolerance it passes every case
    float32 can hold; with one fixed rule it fails what the float64 build fails."""
    in_float = _compile_c_harness(tmp_path, "-DTCB_FLOAT32")
    strict = subprocess.run(
        [in_float, "--no-diagnosis", str(VECTORS)], capture_output=True, text=True, timeout=60
    )
    everything_fails = f"0 passed, {len(CASES)} failed, 0 not applicable, of {len(CASES)} cases"
    assert strict.returncode == 1 and strict.stdout.strip().endswith(everything_fails)
    done = subprocess.run([in_float, "--precision", "float32", str(VECTORS)], capture_output=True, text=True)
    expected = _all_passed(len(CASES) - len(OUTSIDE_FLOAT32), len(OUTSIDE_FLOAT32))
    assert done.returncode == 0 and done.stdout.strip() == expected + " (the float32 profile)"
    span32 = subprocess.run(
        [in_float, "--no-diagnosis", "--precision", "float32", "--rule", "span", str(VECTORS)],
        capture_output=True,
        text=True,
    )
    span64 = subprocess.run(
        [c_harness, "--no-diagnosis", "--rule", "span", str(VECTORS)], capture_output=True, text=True
    )
    assert _failing_ids(span32.stdout) == _failing_ids(span64.stdout) - OUTSIDE_FLOAT32


def test_the_js_harness_judges_a_float32_port_by_the_float32_profile(tmp_path):
    """A port that reads and writes float32 (Math.fround) passes the float32 profile, not float64's."""
    port = _js_port(
        tmp_path,
        "float32.js",
        "const f = (v) => Array.isArray(v) ? v.map(f) : (typeof v === 'number' ? Math.fround(v) : v);\n"
        "module.exports = Object.assign({}, TCB, { build(o) {\n"
        "  const r = {}; for (const k of Object.keys(o)) r[k] = f(o[k]);\n"
        "  const s = TCB.build(r);\n"
        "  return Object.assign({}, s, { incoming: f(s.incoming), outgoing: f(s.outgoing) });\n"
        "} });\n",
    )
    run = [NODE, str(HERE / "run_vectors.js"), str(VECTORS), str(port), "--no-diagnosis"]
    strict = subprocess.run(run, capture_output=True, text=True, timeout=120)
    assert strict.returncode == 1
    done = subprocess.run([*run, "--precision", "float32"], capture_output=True, text=True, timeout=120)
    expected = _all_passed(len(CASES) - len(OUTSIDE_FLOAT32), len(OUTSIDE_FLOAT32))
    assert done.returncode == 0, done.stdout[-1500:]
    assert done.stdout.strip() == expected + " (the float32 profile)"


def _failing_ids(stdout: str) -> set[str]:
    return {line[5:].split(": ", 1)[0] for line in stdout.splitlines() if line.startswith("FAIL ")}


def test_the_c_harness_passes_every_case(c_harness):
    done = subprocess.run([c_harness, str(VECTORS)], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stdout[-2000:]
    assert done.stdout.strip() == _all_passed(len(CASES), 0)


@pytest.mark.parametrize("rule", RULES)
def test_the_c_harness_with_one_fixed_rule_fails_exactly_the_other_rules_cases(c_harness, rule):
    """A tool with one rule for uneven times: the FAIL lines name exactly the cases it cannot pass."""
    done = subprocess.run(
        [c_harness, "--no-diagnosis", "--rule", rule, str(VECTORS)], capture_output=True, text=True
    )
    assert done.returncode == 1
    expected = {cid for cid, case in CASES.items() if rule not in case["rules"]}
    assert _failing_ids(done.stdout) == expected


#: VTK's spline, declared: the span rule, natural or given ends, one τ, γ, β, no speed matching.
VTK_DECLARED = ["--rules", "span", "--ends", "natural,tangents", "--global-dials", "--no-match-speed"]


def _python_declared_vtk() -> harness.Report:
    declared = harness.Supports(
        rules=("span",), ends=("natural", "tangents"), per_key_dials=False, match_speed=False
    )
    return harness.run(harness.tcbviz_implementation, supports=declared)


def _groups(stdout: str) -> dict[str, dict[str, int]]:
    """The "by …" lines of a C or JS report, read back."""
    groups = {}
    for line in stdout.splitlines():
        if line.startswith("  by "):
            group, _, rest = line[5:].partition(": ")
            groups[group] = {name: int(n) for name, n in (part.rsplit(" ", 1) for part in rest.split(", "))}
    return groups


def test_the_c_harness_counts_every_failure_and_declared_support(c_harness):
    """Oracle: the Python harness on the same cases (tcbviz forced to one rule fails the same
    cases; a declaration leaves the same cases applicable)."""
    done = subprocess.run(
        [c_harness, "--no-diagnosis", "--rule", "span", str(VECTORS)], capture_output=True, text=True
    )
    groups = _groups(done.stdout)
    failing = _failing_ids(done.stdout)
    assert sum(groups["ends"].values()) == len(failing)
    assert set(groups["quantity"]) >= {"incoming tangent", "outgoing tangent", "position"}
    assert any(" more)" in line for line in done.stdout.splitlines() if line.startswith("FAIL "))
    declared = subprocess.run([c_harness, *VTK_DECLARED, str(VECTORS)], capture_output=True, text=True)
    python = _python_declared_vtk()
    last = _all_passed(len(python.passed), len(python.not_applicable))
    assert declared.returncode == 0 and declared.stdout.strip().splitlines()[-1] == last


def test_the_js_harness_counts_every_failure_of_a_port_and_declared_support(tmp_path):
    """A port with the opposite continuity sign fails the cases the Python harness fails for
    the same port, and its report groups the failures."""
    assert NODE is not None
    port = _js_port(tmp_path, "flipped.js", FLIPPED_PORT)
    done = subprocess.run(
        [NODE, str(HERE / "run_vectors.js"), str(VECTORS), str(port), "--no-diagnosis"],
        capture_output=True,
        text=True,
    )
    flipped = _variant_tool("flipped continuity")
    assert done.returncode == 1 and _failing_ids(done.stdout) == set(harness.run(flipped).failed)
    groups = _groups(done.stdout)
    assert sum(groups["ends"].values()) == len(_failing_ids(done.stdout))
    declared = subprocess.run(
        [NODE, str(HERE / "run_vectors.js"), str(VECTORS), *VTK_DECLARED], capture_output=True, text=True
    )
    python = _python_declared_vtk()
    assert declared.stdout.strip().endswith(_all_passed(len(python.passed), len(python.not_applicable)))


def test_the_c_harness_refuses_what_is_not_a_vectors_file(c_harness, tmp_path):
    for text in ("{}", "[", '{"tolerance": {"rtol": {}}, "cases": []}'):
        path = tmp_path / "bad.json"
        path.write_text(text)
        done = subprocess.run([c_harness, str(path)], capture_output=True, text=True)
        assert done.returncode == 2 and "tcb_conformance:" in done.stderr
    done = subprocess.run([c_harness, str(tmp_path / "missing.json")], capture_output=True, text=True)
    assert done.returncode == 2 and "cannot read" in done.stderr


def _pattern(report: harness.Report, rule: str) -> tuple[set[str], set[str]]:
    """The applicable cases that break the one-rule pattern: own cases failed, others passed."""
    own_failed = {r.id for r in report.results if r.status == "fail" and rule in r.rules}
    other_passed = {r.id for r in report.results if r.status == "pass" and rule not in r.rules}
    return own_failed, other_passed


def test_vtk_passes_exactly_the_span_cases_but_for_two_keys_with_natural_ends():
    """Oracle VTK 9 vtkKochanekSpline. The exception is VTK's own: Fit1D (vtkKochanekSpline.cxx)
    computes the left end constraint 2 from coefficients[1][2] before the right end sets it, so
    with two keys the "natural" ends are 1.5 and 0.75 chords, not the straight line."""
    report = harness.run(peers.vtk_kochanek_spline)
    own_failed, other_passed = _pattern(report, "span")
    assert other_passed == set()
    assert own_failed == {f"two/{rule}/natural/free/global" for rule in RULES}
    assert report.best_rule() == "span"
    assert len(report.passed) >= 40
    applicable = {CASES[cid]["ends"] for cid in report.passed + report.failed}
    assert applicable == {"natural", "tangents"}


def test_splines_passes_exactly_the_barry_goldman_cases_but_for_two_keys_with_given_tangents():
    """Oracle splines 0.3 KochanekBartels. The exception is the package's own: with two vertices
    its _check_tangents draws the straight line whatever end tangents are given."""
    report = harness.run(peers.splines_kochanek_bartels)
    own_failed, other_passed = _pattern(report, "barry-goldman")
    assert other_passed == set()
    assert own_failed == {f"two/{rule}/tangents/free/global" for rule in RULES}
    assert report.best_rule() == "barry-goldman"
    closed = [cid for cid in report.passed if CASES[cid]["ends"] == "closed"]
    assert closed, "the closed cases of barry-goldman apply to splines and pass"


def test_cli_writes_the_shipped_vectors_schema_and_harnesses(tmp_path, capsys):
    for extra, source in (
        ([], VECTORS),
        (["--schema"], HERE / "data" / "vectors.schema.json"),
        (["--harness", "c"], HERE / "c" / "tcb_conformance.c"),
        (["--harness", "js"], HERE / "run_vectors.js"),
    ):
        out = tmp_path / "out"
        assert main(["vectors", *extra, "--out", str(out)]) == 0
        assert out.read_bytes() == Path(str(source)).read_bytes()
    assert main(["vectors"]) == 2
    assert "give --out PATH" in capsys.readouterr().err


def test_cli_unwritable_output_is_one_error_line(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("")
    assert main(["vectors", "--out", str(blocker / "vectors.json")]) == 1
    err = capsys.readouterr().err
    assert err.startswith("tcbviz: error: cannot write") and err.count("\n") == 1


def test_cli_run_names_the_best_rule_and_the_failing_cases(capsys):
    assert main(["vectors", "--run", "vtk"]) == 1
    out = capsys.readouterr().out
    assert "<- the best fit" in next(line for line in out.splitlines() if line.startswith("  span "))
    assert "FAIL two/span/natural/free/global" in out
    assert main(["vectors", "--run", "tcbviz"]) == 0
    assert capsys.readouterr().out.startswith(f"{len(CASES)} passed, 0 failed")


def test_the_shipped_file_is_json_a_browser_reads():
    """No NaN or Infinity tokens (not JSON): a strict parser reads the file."""
    json.loads(VECTORS.read_text(), parse_constant=lambda name: pytest.fail(f"{name} in the file"))


def test_a_norm_that_squares_the_coordinates_fails_the_huge_and_tiny_cases(monkeypatch):
    """The huge and tiny key sets lie past the float64 limits of a squared coordinate (about
    1.3e154 and 1.5e-154): a port that takes |v| as sqrt(sum(v * v)) and keeps its points as
    given fails exactly there, and nowhere else (oracle: the vectors' exact values). At
    1e+-150, where they were, that port passed every case."""
    import numpy as np

    from tcbviz.conformance import _harness as harness
    from tcbviz.core import _hermite_spline, _tangents

    def naive(vectors):
        return np.sqrt(np.sum(vectors * vectors, axis=1, keepdims=True))

    monkeypatch.setattr(_hermite_spline, "_binary_exponent", lambda values, limit: 0)  # no rescaling
    monkeypatch.setattr(_tangents, "lengths", naive)
    with np.errstate(all="ignore"):
        report = harness.run(harness.tcbviz_implementation)
    failed = {case.split("/")[0] for case in report.failed}
    assert failed == {"huge", "tiny"}, sorted(report.failed)[:5]
    assert len(report.failed) >= 8  # the speed-matched huge and tiny case of each rule


# ---- the report: every failure, grouped; what a tool declares; no best fit by default ----


class _WrongStart:
    """tcbviz, but the outgoing tangent of key 0 it reports is doubled (its curve is right)."""

    def __init__(self, built):
        self.built = built

    def tangents(self):
        incoming, outgoing = self.built.tangents()
        outgoing = outgoing.copy()
        outgoing[0] = 2 * outgoing[0] + 1.0
        return incoming, outgoing

    def evaluate(self, segment, t, order):
        return self.built.evaluate(segment, t, order)


def test_every_failure_is_kept_and_grouped_by_what_it_is(monkeypatch):
    """One fault, one big count: the only failing quantity is key 0's outgoing tangent, and
    every case that checks it fails there (oracle: the vectors' own list of checked keys).

    The summary's groups are what is judged here, not its first line: the diagnosis of a
    tool no variant reproduces (a search of every variant, ~9 s) is the subject of
    test_where_no_variant_fits_the_nearest_and_its_misses_are_named."""
    monkeypatch.setattr(harness.Report, "diagnosis", lambda self: "diagnosis: not judged here")
    report = harness.run(lambda inputs: _WrongStart(harness.tcbviz_implementation(inputs)))
    checked = [cid for cid, case in CASES.items() if any(key["index"] == 0 for key in case["keys"])]
    assert sorted(report.failed) == sorted(checked)
    groups = report.failures_by()
    assert groups["quantity"] == {"outgoing tangent": len(checked)}
    assert groups["place"] == {"key 0": len(checked)}
    assert "by quantity: outgoing tangent" in report.summary()


def test_a_case_keeps_all_its_failures_not_only_the_first():
    """A tool whose continuity has the opposite sign fails tangents and positions of many keys
    and segments in one case; the first failure is one of them, the count says how many."""
    flipped = _variant_tool("flipped continuity")
    report = harness.run(flipped)
    case = next(r for r in report.results if r.id == "wave5/span/natural/free/global")
    assert case.status == "fail" and len(case.failures) > 10
    assert {f.quantity for f in case.failures} >= {"incoming tangent", "outgoing tangent", "position"}
    assert len({f.place for f in case.failures}) > 4
    assert f"(and {len(case.failures) - 1} more)" in report.summary()


def test_declared_support_makes_the_rest_not_applicable_without_running_it():
    declared = harness.Supports(
        rules=("span",), ends=("natural", "tangents"), per_key_dials=False, match_speed=False
    )
    calls = []

    def vtk(inputs):
        calls.append(inputs.id)
        return peers.vtk_kochanek_spline(inputs)

    report = harness.run(vtk, supports=declared)
    expected = {
        cid for cid, c in CASES.items()
        if c["rule"] == "span" and c["ends"] in ("natural", "tangents") and not c["match_speed"]
        and all(len({x for x, _ in c[d]}) == 1 for d in ("tension", "continuity", "bias"))
    }  # fmt: skip
    assert set(calls) == expected
    assert set(report.passed) | set(report.failed) == expected
    assert report.failed == ["two/span/natural/free/global"]  # VTK's own two-key quirk
    reasons = {r.message for r in report.results if r.status == "n/a"}
    assert any("the eberly rule is not among the declared rules (span)" in m for m in reasons)
    assert "'closed' ends are not among the declared ends (natural, tangents)" in reasons


def test_no_best_fit_when_nothing_passes_or_two_rules_tie():
    def refuses(inputs):
        raise RuntimeError("not implemented")

    report = harness.run(refuses)
    assert report.best_rule() is None
    summary = report.summary()
    assert "<- the best fit" not in summary and "no rule fits: not one case" in summary
    assert "by quantity: the build 376" in summary.replace(str(len(CASES)), "376")
    # uniform keys and continuity 0: the cases the four rules share, and nothing else
    shared = {cid for cid, c in CASES.items() if set(c["rules"]) == set(RULES)}
    document = {**DOC, "cases": [c for c in DOC["cases"] if c["id"] in shared]}
    tie = harness.run(harness.tcbviz_implementation, document)
    assert tie.failed == [] and tie.best_rule() is None


# ---- the diagnosis: which known variant reproduces the tool ----------------------------------


def _variant_tool(convention=None, rule=None, ends=None):
    """tcbviz read as a shipped variant would: a dial convention, a fixed rule or fixed ends."""
    from tcbviz import TCBSpline

    def implementation(inputs):
        tension, continuity, bias = inputs.tension, inputs.continuity, inputs.bias
        if convention == "flipped continuity":  # Westwood's WWMath TCBSpline3DClass reads it so
            continuity = -continuity
        elif convention == "swapped":
            continuity, bias = bias, continuity
        kind = inputs.ends if ends is None or inputs.ends in ("closed", "tangents") else ends
        spline = TCBSpline(
            inputs.points, inputs.times, tension=tension, continuity=continuity, bias=bias,
            rule=rule or inputs.rule, match_speed=inputs.match_speed,
            ends=inputs.end_tangents if kind == "tangents" else kind,
        )  # fmt: skip
        return harness._TCBvizBuilt(spline)

    return implementation


@pytest.mark.parametrize(
    ("tool", "sentence"),
    [
        (_variant_tool("flipped continuity"), "continuity with the opposite sign reproduces all"),
        (_variant_tool("swapped"), "continuity and bias swapped reproduces all"),
        (
            _variant_tool(rule="span", ends="reflect"),
            "the span rule for every case, reflect ends for every open curve reproduces all",
        ),
    ],
    ids=["flipped continuity", "continuity and bias swapped", "span rule and reflect ends"],
)
def test_the_diagnosis_names_the_variant_a_tool_implements(tool, sentence):
    """Oracle: the planted variant itself. The report says it in one sentence, at the top."""
    report = harness.run(tool)
    assert report.failed, "the variant differs from the reference somewhere"
    assert sentence in report.summary().splitlines()[0]  # the diagnosis comes first


def test_runs_replays_and_diagnoses_share_one_parse_of_the_file_and_never_change_it(tmp_path):
    """Given no document, they read the vectors parsed once per process (``_vectors.shipped``).
    Oracle: a fresh parse of the shipped file, after a failing run, its diagnosis and a replay."""
    from tcbviz.conformance._recorded import replay

    assert vectors.shipped() is vectors.shipped() and vectors.load() is not vectors.load()
    report = harness.run(_variant_tool(convention="flipped continuity"))
    assert report.failed and "continuity with the opposite sign" in report.diagnosis()
    replay({"cases": {}})
    assert vectors.shipped() == json.loads(VECTORS.read_bytes())


def test_where_no_variant_fits_the_nearest_and_its_misses_are_named():
    """VTK: the span rule but for its two-key natural ends (test_vtk_passes_exactly_the_span_cases
    names those four cases); they are what the nearest variant does not reproduce."""
    from tcbviz.conformance._diagnose import diagnose

    found = diagnose(harness.run(peers.vtk_kochanek_spline))
    assert not found.fits and found.variant.rule == "span" and found.variant.changes == 1
    assert sorted(found.missed) == sorted(f"two/{rule}/natural/free/global" for rule in RULES)
    assert found.reproduced == found.applicable - 4
    assert found.sentence().endswith(
        "what breaks it most often: position of segment 0 at t=0.75 (middle); the check that first "
        "breaks the most candidates: position of segment 0 at t=0.5 (middle)"
    )
    assert harness.run(harness.tcbviz_implementation).diagnosis().startswith("diagnosis: nothing to diagnose")


def test_variants_that_read_a_case_alike_share_one_reading_and_no_others_do():
    """The diagnosis reads each case once per distinct reading. Oracles: a variant that changes
    nothing the case has (a zero dial ignored or negated, another end condition of a closed
    curve) gets the very reading of no change; one that changes a nonzero dial, the rule or
    the ends gets its own, equal to a reading made afresh (``_read``) and unlike the first."""
    from tcbviz.conformance._diagnose import Variant, _Cases, _read

    every = [harness.CaseInputs.from_record(r) for r in vectors.shipped()["cases"]]
    plain = next(c for c in every if c.ends == "natural" and not c.bias.any() and c.tension.all())
    loop = next(c for c in every if c.ends == "closed")
    cases = _Cases({c.id: c for c in (plain, loop)})
    for case, alike, other in [
        (plain, [Variant(dials="bias ignored"), Variant(dials="bias with the opposite sign")],
         [Variant(dials="tension ignored"), Variant(rule="stretched"), Variant(ends="reflect")]),
        (loop, [Variant(ends="reflect"), Variant(ends="natural"), Variant(rule=loop.rule)],
         [Variant(match_speed=not loop.match_speed)]),
    ]:  # fmt: skip
        first = cases.read(case.id, Variant())
        assert all(cases.read(case.id, v) is first for v in alike)
        for variant in other:
            mine, fresh = cases.read(case.id, variant), _read(case, variant)
            assert mine is not first
            assert np.array_equal(mine.outgoing, fresh.outgoing) and np.array_equal(
                mine.incoming, fresh.incoming
            )
            assert not np.array_equal(mine.outgoing, first.outgoing)  # a reading of its own indeed


@pytest.mark.parametrize(
    ("keywords", "message"),
    [
        ({"rules": ("spam",)}, "Supports rules[0] is 'spam', not one of eberly"),
        ({"ends": ("natural", "loop")}, "Supports ends[1] is 'loop'"),
        ({"rules": "span"}, "Supports rules must be a non-empty tuple"),
        ({"ends": ()}, "Supports ends must be a non-empty tuple"),
    ],
)
def test_a_declaration_naming_nothing_known_is_refused(keywords, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        harness.Supports(**keywords)


def test_the_c_and_js_harnesses_refuse_a_declaration_that_leaves_nothing_to_run(c_harness):
    """A typo in --rules would make every case not applicable: that is no pass, exit 2."""
    for command in ([str(c_harness)], [NODE, str(HERE / "run_vectors.js")]):
        args = [str(VECTORS), "--rules", "spam"] if command[0] == NODE else ["--rules", "spam", str(VECTORS)]
        done = subprocess.run([*command, *args], capture_output=True, text=True)
        assert done.returncode == 2 and "no case is applicable" in done.stderr, (command, done.stderr)


# ---- the C and JS harnesses' diagnosis: what the tool gave, recorded and replayed ----------


def _tcbviz_command() -> dict[str, str]:
    """The environment under which a harness finds tcbviz (this interpreter's)."""
    import os
    import sys

    return {**os.environ, "TCBVIZ": f"{sys.executable} -m tcbviz"}


def test_the_c_harness_puts_the_diagnosis_first_from_a_recording_of_the_tool(c_harness, tmp_path):
    """Oracle: the planted tool itself (the C reference forced to the span rule, and its
    float32 build). The first line is tcbviz's diagnosis of the recording, which replays to
    the report the Python harness gives the same outputs."""
    from tcbviz.conformance import _recorded as recorded

    record = tmp_path / "span.json"
    command = [c_harness, "--rule", "span", "--record", str(record), str(VECTORS)]
    done = subprocess.run(command, capture_output=True, text=True, env=_tcbviz_command(), timeout=120)
    assert done.returncode == 1
    lines = done.stdout.splitlines()
    assert lines[0].startswith("diagnosis: the span rule for every case reproduces all 384 applicable cases")
    assert lines[1].startswith("FAIL ") and not (tmp_path / "span.json.partial").exists()
    replayed = recorded.replay(recorded.load(record))
    assert set(replayed.failed) == _failing_ids(done.stdout)
    assert lines[-1] == replayed.summary().splitlines()[1]  # the same counts, in both harnesses


def test_the_js_harness_puts_the_diagnosis_first(tmp_path):
    """Oracle: a port with the opposite continuity sign, planted."""
    port = _js_port(tmp_path, "flipped.js", FLIPPED_PORT)
    command = [NODE, str(HERE / "run_vectors.js"), str(VECTORS), str(port)]
    done = subprocess.run(command, capture_output=True, text=True, env=_tcbviz_command(), timeout=120)
    assert done.returncode == 1
    first = done.stdout.splitlines()[0]
    assert first.startswith("diagnosis: continuity with the opposite sign reproduces all 384"), first


def test_a_harness_that_cannot_reach_tcbviz_says_so_and_reports_as_before(c_harness):
    import os

    env = {**os.environ, "TCBVIZ": "/nonexistent/tcbviz"}
    done = subprocess.run(
        [c_harness, "--rule", "eberly", str(VECTORS)], capture_output=True, text=True, env=env
    )
    assert done.returncode == 1
    first, *rest = done.stdout.splitlines()
    assert first.startswith("diagnosis: unavailable: `/nonexistent/tcbviz vectors --diagnose` did not run")
    plain = subprocess.run(
        [c_harness, "--no-diagnosis", "--rule", "eberly", str(VECTORS)], capture_output=True, text=True
    )
    assert rest == plain.stdout.splitlines()


def test_a_non_finite_output_is_recorded_and_fails_on_replay(tmp_path):
    """JSON has no NaN: a port returning one must not replay as "not given" and pass."""
    from tcbviz.conformance import _recorded as recorded

    port = _js_port(
        tmp_path,
        "nan.js",
        "module.exports = Object.assign({}, TCB, { build(o) { const s = TCB.build(o);\n"
        "  s.outgoing = s.outgoing.map((v, i) => (i === 1 && v ? v.map(() => NaN) : v)); return s; } });\n",
    )
    record = tmp_path / "nan.json"
    command = [
        NODE,
        str(HERE / "run_vectors.js"),
        str(VECTORS),
        str(port),
        "--no-diagnosis",
        "--record",
        str(record),
    ]
    done = subprocess.run(command, capture_output=True, text=True, timeout=120)
    assert done.returncode == 1 and '"NaN"' in record.read_text()
    assert set(recorded.replay(recorded.load(record)).failed) == _failing_ids(done.stdout)


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ("[", "not JSON"),
        ('{"format": "something else", "cases": {}}', "not a recording"),
        ('{"format": "tcbviz-conformance-recording", "precision": "half", "cases": {}}', "precision must be"),
        ('{"format": "tcbviz-conformance-recording", "cases": {"x/y": {}}}', "cases the vectors do not: x/y"),
        (
            '{"format": "tcbviz-conformance-recording", "vectors_version": 1, "cases": {}}',
            "made with vectors of version 1; this tcbviz ships version 2",
        ),
        (
            '{"format": "tcbviz-conformance-recording", "cases": {"two/span/natural/free/global": '
            '{"incoming": [[1, 2], [true, 0]], "outgoing": [null, null]}}}',
            ".incoming[1][0] must be a number, got True",
        ),
    ],
)
def test_a_bad_recording_is_one_clear_error(tmp_path, capsys, content, message):
    path = tmp_path / "recording.json"
    path.write_text(content)
    assert main(["vectors", "--diagnose", str(path)]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1, err


def _hostile_places(folder: Path) -> dict[str, Path]:
    """A FIFO, a device (a null device of our own), a folder, a missing folder's file, and a
    symbolic link out of the folder to a regular file: every kind of place a path can name."""
    import os
    import stat

    folder.mkdir()
    outside = folder.parent / f"{folder.name}-outside"
    outside.mkdir()
    (outside / "real.json").write_text("{}")
    places = {"fifo": folder / "fifo", "device": folder / "device", "folder": folder / "sub"}
    os.mkfifo(places["fifo"])
    os.mknod(places["device"], stat.S_IFCHR | 0o600, os.makedev(1, 3))
    places["folder"].mkdir()
    places["missing folder"] = folder / "no" / "such.json"
    places["link"] = folder / "link.json"
    places["link"].symlink_to(outside / "real.json")
    return places


def test_a_recording_is_never_written_over_a_fifo_a_device_or_a_folder(c_harness, tmp_path):
    """C and JS: --record refuses what is not a regular file before a case runs (exit 2, one
    line), never hangs on a FIFO, never replaces a device; through a link it writes the file
    the link names and the link stays; an unwritable place is one error line."""
    places = _hostile_places(tmp_path / "places")
    commands = {
        "C": lambda target: [
            c_harness,
            "--no-diagnosis",
            "--rule",
            "span",
            "--record",
            str(target),
            str(VECTORS),
        ],
        "JS": lambda target: [
            NODE,
            str(HERE / "run_vectors.js"),
            str(VECTORS),
            "--no-diagnosis",
            "--record",
            str(target),
        ],
    }
    for name, command in commands.items():
        for kind in ("fifo", "device", "folder"):
            done = subprocess.run(command(places[kind]), capture_output=True, text=True, timeout=60)
            assert done.returncode == 2 and "not a regular file" in done.stderr, (name, kind, done.stderr)
            assert done.stderr.count("\n") == 1 and not done.stdout, (name, kind)
        assert places["device"].is_char_device() and places["fifo"].is_fifo()
        done = subprocess.run(command(places["missing folder"]), capture_output=True, text=True, timeout=60)
        assert done.returncode == 2 and "cannot write the recording" in done.stderr, (name, done.stderr)
        assert done.stderr.count("\n") == 1, (name, done.stderr)
        done = subprocess.run(command(places["link"]), capture_output=True, text=True, timeout=60)
        expected = {"C": 1, "JS": 0}[name]  # the C reference forced to span fails; tcb.js passes
        assert done.returncode == expected and places["link"].is_symlink(), (name, done.stderr)
        assert json.loads(places["link"].read_text())["format"] == "tcbviz-conformance-recording"
        places["link"].resolve().write_text("{}")


def test_diagnose_reads_only_a_regular_recording_end_to_end(c_harness, tmp_path, capsys):
    """The CLI: a FIFO (no hang), a device, a folder and a missing file are one error line each;
    a link out of the folder to a real recording is read through."""
    places = _hostile_places(tmp_path / "places")
    for kind, words in (
        ("fifo", "is a FIFO"),
        ("device", "is a device"),
        ("folder", "is a folder"),
        ("missing folder", "no such file"),
    ):
        assert main(["vectors", "--diagnose", str(places[kind])]) == 2
        err = capsys.readouterr().err
        assert words in err and err.count("\n") == 1, (kind, err)
    subprocess.run(
        [c_harness, "--no-diagnosis", "--rule", "span", "--record", str(places["link"]), str(VECTORS)],
        capture_output=True,
        check=False,
    )
    assert main(["vectors", "--diagnose", str(places["link"])]) == 0
    assert capsys.readouterr().out.startswith("diagnosis: the span rule for every case reproduces all 384")
