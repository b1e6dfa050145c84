"""Every export read by the program that reads it, not by our own reader.

Oracles, all installed by ``bash .ci/setup --tests`` (a missing reader skips these tests with that
command, and fails them under TCBVIZ_REQUIRE_READERS, as in CI):
- Khronos glTF-Validator (npm gltf-validator, .ci/node): 0 errors and 0 warnings;
- three.js (npm three): GLTFLoader and AnimationMixer play the .glb (its
  GLTFCubicSplineInterpolant), compared with TCBSpline at float32-rounded times;
- Blender 5.2 (PyPI bpy, in .venv-blender): the exported script's F-curves, evaluated by
  Blender, equal TCBSpline; Blender's own glTF importer drops the tangents (measured here);
- svgpathtools (PyPI): the SVG path's segments equal TCBSpline to 1e-12;
- Chromium: renders the SVG, and the path's getTotalLength() is the curve's length.
"""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest
import warm
from helpers import ROOT, require
from hypothesis import given, settings
from hypothesis import strategies as st
from strategies import RULE_NAMES

from tcbviz import HermiteSpline, TCBSpline
from tcbviz.export import export

NODE_DIR = ROOT / ".ci" / "node"
BLENDER_PYTHON = ROOT / ".venv-blender" / "bin" / "python"
ENDS = ("natural", "duplicate", "reflect", "closed", "tangents")


def _node_modules():
    missing = [m for m in ("three", "gltf-validator") if not (NODE_DIR / "node_modules" / m).is_dir()]
    require(not missing, f"{', '.join(missing) or 'the npm readers'} (npm ci in .ci/node)")


def _matrix():
    """One curve for every rule × end condition × match_speed, the dimension cycling 1-2-3."""
    rng = np.random.default_rng(7)
    cases = []
    for k, (rule, ends, match) in enumerate(
        (r, e, m) for r in RULE_NAMES for e in ENDS for m in (False, True)
    ):  # fmt: skip
        dim = 1 + k % 3
        n = 4 + k % 3
        points = rng.normal(size=(n, dim)) * 3
        times = np.concatenate([[0.0], np.cumsum(rng.uniform(0.3, 2.5, n - 1 + (ends == "closed")))])
        end = (rng.normal(size=dim), rng.normal(size=dim)) if ends == "tangents" else ends
        dials = {name: rng.uniform(-0.9, 0.9, n) for name in ("tension", "continuity", "bias")}
        spline = TCBSpline(points, times, rule=rule, ends=end, match_speed=match, **dials)
        cases.append((f"{rule}/{ends}/{'matched' if match else 'free'}/{dim}d", spline))
    return cases


MATRIX = _matrix()


def _validate(paths: list[Path]) -> list[dict]:
    _node_modules()
    done = subprocess.run(
        ["node", str(NODE_DIR / "validate.mjs"), *map(str, paths)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    return [json.loads(line) for line in done.stdout.splitlines()]


def test_the_khronos_validator_finds_nothing_in_any_export(tmp_path):
    paths = []
    for k, (_name, spline) in enumerate(MATRIX):
        for to, options in (("glb", {}), ("gltf", {"linear_samples": 3})):
            path = tmp_path / f"{k}.{to}"
            path.write_bytes(export(spline, to, **options))
            paths.append(path)
    beside = tmp_path / "beside.gltf"
    from tcbviz.export._gltf import to_gltf_and_bin

    text, blob = to_gltf_and_bin(MATRIX[0][1], "beside.bin")
    beside.write_bytes(text)
    (tmp_path / "beside.bin").write_bytes(blob)
    paths.append(beside)
    reports = _validate(paths)
    assert len(reports) == len(paths)
    for report in reports:
        assert (report["errors"], report["warnings"], report["infos"]) == (0, 0, 0), report
    assert reports[0]["validator"].startswith("2.0.0")


@settings(max_examples=15, deadline=None)
@given(data=st.data())
def test_the_validator_over_random_curves(tmp_path_factory, data):
    n = data.draw(st.integers(2, 9))
    dim = data.draw(st.integers(1, 3))
    ends = data.draw(st.sampled_from(("natural", "duplicate", "reflect", "closed")))
    floats = st.floats(-1e6, 1e6, allow_nan=False, allow_subnormal=False)
    points = np.array(
        data.draw(st.lists(st.lists(floats, min_size=dim, max_size=dim), min_size=n, max_size=n))
    )
    steps = data.draw(st.lists(st.floats(0.01, 100), min_size=n - 1 + (ends == "closed"), max_size=n))
    times = np.concatenate([[0.0], np.cumsum(steps[: n - 1 + (ends == "closed")])])
    if np.any(np.diff(times.astype(np.float32)) <= 0):
        return  # two keys in one float32 time: export refuses (tested in test_export.py)
    spline = TCBSpline(points, times, ends=ends, rule=data.draw(st.sampled_from(RULE_NAMES)))
    path = tmp_path_factory.mktemp("v") / "curve.glb"
    path.write_bytes(export(spline, "glb", linear_samples=2))
    (report,) = _validate([path])
    assert (report["errors"], report["warnings"]) == (0, 0), report


def _three_all(jobs: list[tuple[Path, np.ndarray, int]]) -> list[dict]:
    """What three.js plays for each (file, times, animation): one node for them all."""
    _node_modules()
    folder = jobs[0][0].parent
    listing = folder / "three-jobs.json"
    listing.write_text(
        json.dumps([{"file": str(p), "times": t.tolist(), "animation": a} for p, t, a in jobs])
    )
    done = subprocess.run(
        ["node", str(NODE_DIR / "play.mjs"), "--jobs", str(listing)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    return [json.loads(line) for line in done.stdout.splitlines()]


def _three(path: Path, times: np.ndarray, animation: int = 0) -> dict:
    (played,) = _three_all([(path, times, animation)])
    return played


def test_three_js_plays_every_export_as_the_tcb_curve(tmp_path):
    """three.js r187 GLTFLoader + AnimationMixer: the node's position at 1,001 float32 times
    equals TCBSpline there to 1e-6 of the curve's size (measured: below 2e-7)."""
    worst = 0.0
    jobs = []
    for k, (_name, spline) in enumerate(MATRIX):
        path = tmp_path / f"{k}.glb"
        path.write_bytes(export(spline, "glb"))
        t = np.linspace(*spline.domain, 1001).astype(np.float32).astype(np.float64)
        jobs.append((path, np.clip(t, *spline.domain), 0))
    everything = _three_all(jobs)
    assert len(everything) == len(MATRIX)
    for (name, spline), (_path, t, _), played in zip(MATRIX, jobs, everything):
        assert played["interpolant"].endswith("GLTFCubicSpline"), played["interpolant"]
        got = np.array(played["positions"])[:, : spline.dim]
        size = np.abs(spline.points).max()
        error = float(np.abs(got - spline(t)).max() / size)
        worst = max(worst, error)
        assert error < 1e-6, (name, error)
        assert np.all(np.array(played["positions"])[:, spline.dim :] == 0)  # the padding
    print(f"three.js: largest error {worst:.3g} of the curve's size")


def test_three_js_plays_the_linear_samples_as_a_polyline_of_the_curve(tmp_path):
    spline = MATRIX[5][1]
    path = tmp_path / "linear.glb"
    path.write_bytes(export(spline, "glb", linear_samples=64))
    t = np.linspace(*spline.domain, 301).astype(np.float32).astype(np.float64)
    played = _three(path, np.clip(t, *spline.domain), animation=1)
    assert played["animation"].startswith("TCB curve (LINEAR")
    got = np.array(played["positions"])[:, : spline.dim]
    size = np.abs(spline.points).max()
    assert np.abs(got - spline(np.clip(t, *spline.domain))).max() < 1e-2 * size  # chords of 1/64 segment


BLENDER_SERVE = r"""
import json, runpy, sys, traceback
import bpy


def run(job):
    out = {}
    if job["kind"] == "script":
        ns = runpy.run_path(job["path"])
        try:
            obj = ns["build"](fps=job["fps"])
        except ValueError as exc:
            return {"refused": str(exc)}
        out["frames"] = [bpy.context.scene.frame_start, bpy.context.scene.frame_end]
        action = obj.animation_data.action
        ensure = action.fcurve_ensure_for_datablock
        curves = [ensure(obj, "location", index=i) for i in range(ns["DIMENSION"])]
        out["values"] = [[fc.evaluate(t * job["fps"]) for fc in curves] for t in job["times"]]
        out["handles"] = sorted({p.handle_left_type for fc in curves for p in fc.keyframe_points})
        return out
    # Blender's own glTF importer
    bpy.ops.import_scene.gltf(filepath=job["path"])
    obj = bpy.data.objects["TCB curve"]
    fps = bpy.context.scene.render.fps / bpy.context.scene.render.fps_base
    out["fps"] = fps
    out["values"] = []
    for t in job["times"]:
        bpy.context.scene.frame_set(int(t * fps), subframe=t * fps - int(t * fps))
        out["values"].append(list(obj.location))
    action = obj.animation_data.action
    from bpy_extras import anim_utils
    bag = anim_utils.action_get_channelbag_for_slot(action, obj.animation_data.action_slot)
    out["handles"] = sorted({p.handle_left_type for fc in bag.fcurves for p in fc.keyframe_points})
    return out


for line in sys.stdin:
    job = json.loads(line)
    # each job meets Blender as a fresh `import bpy` does (the factory scene), the importer an empty one
    bpy.ops.wm.read_factory_settings(use_empty=job["kind"] == "import")
    try:
        out = run(job)
    except Exception:
        out = {"error": traceback.format_exc()}
    sys.stdout.write("\nTCBVIZ-RESULT " + json.dumps(out) + "\n")
    sys.stdout.flush()
"""


class _Blender:
    """One Blender (bpy) for the module's jobs, each run in a freshly reset scene: starting
    Blender costs a second, a reset nothing measurable. What Blender itself prints to its
    standard output is passed over; stderr goes to a file, shown when a job fails."""

    def __init__(self, folder: Path) -> None:
        require(BLENDER_PYTHON.exists(), "Blender's bpy (.venv-blender)")
        self.log = folder / "blender-stderr.txt"
        with open(self.log, "w") as errors:
            self.process = subprocess.Popen(
                [str(BLENDER_PYTHON), "-c", BLENDER_SERVE],
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                stderr=errors,
                text=True,
            )

    def __call__(self, job: dict) -> dict:
        assert self.process.stdin is not None and self.process.stdout is not None
        self.process.stdin.write(json.dumps(job) + "\n")
        self.process.stdin.flush()
        for line in self.process.stdout:
            if line.startswith("TCBVIZ-RESULT "):
                out = json.loads(line.removeprefix("TCBVIZ-RESULT "))
                assert "error" not in out, out["error"] + self.log.read_text()[-3000:]
                return out
        raise AssertionError("Blender exited: " + self.log.read_text()[-3000:])

    def close(self) -> None:
        warm.end_server(self.process, timeout=60)


@pytest.fixture(scope="module")
def blender(tmp_path_factory):
    server = _Blender(tmp_path_factory.mktemp("blender"))
    yield server
    server.close()


@pytest.mark.parametrize("case", [0, 7, 13, 22, 30, 38], ids=lambda k: MATRIX[k][0])
def test_blender_evaluates_the_exported_f_curves_as_the_tcb_curve(blender, tmp_path, case):
    """bpy 5.2.3: fcurve.evaluate at 241 frames equals TCBSpline to 1e-5 of the size
    (Blender's F-curves are float32; measured about 2e-7)."""
    name, spline = MATRIX[case]
    path = tmp_path / "curve.py"
    path.write_bytes(export(spline, "blender-py"))
    t = np.linspace(*spline.domain, 241)
    result = blender({"kind": "script", "path": str(path), "fps": 24, "times": t.tolist()})
    assert result["handles"] == ["FREE"]
    size = np.abs(spline.points).max()
    error = np.abs(np.array(result["values"]) - spline(t)).max() / size
    assert error < 1e-5, (name, error)


IMPORTER = "io_scene_gltf2/blender/imp/animation_node.py"


def test_blenders_gltf_importer_drops_the_tangents(blender, tmp_path):
    """Blender 5.2's glTF importer keeps a CUBICSPLINE sampler's values only (the source lines
    below) and lets Blender invent AUTO handles: the imported motion is another curve. This
    test measures that, so that the docs' warning stays true; it fails if Blender fixes it."""
    source = next(
        (ROOT / ".venv-blender").glob(f"lib/python3.*/site-packages/bpy/*/scripts/addons_core/{IMPORTER}")
    )
    text = source.read_text()
    assert "# TODO manage tangent?\n            values = values[1::3]" in text
    points = np.array([[0, 0, 0], [1, 2, 0.5], [3, 1, 1], [4, 4, 0], [6, 0, 2], [7, 2, 1], [8, -1, 0.0]])
    spline = TCBSpline(points, [0, 1, 3.5, 4, 7, 8, 10], rule="span", tension=-0.5)
    path = tmp_path / "curve.glb"
    path.write_bytes(export(spline, "glb"))
    t = np.linspace(0, 10, 201)
    result = blender({"kind": "import", "path": str(path), "times": t.tolist()})
    assert result["handles"] == ["AUTO"]
    imported = np.array(result["values"])
    x, y, z = imported.T
    back = np.stack([x, z, -y], axis=1)  # Blender is z-up: its importer maps glTF (x, y, z) to (x, -z, y)
    size = np.abs(points).max()
    error = np.abs(back - spline(t)).max()
    keys_error = np.abs(back[::20][:1] - points[:1]).max()
    assert keys_error < 1e-6  # the keys themselves arrive
    assert error > 0.05 * size, error  # but not the curve between them
    assert abs(error - 2.19) < 0.01  # the number the docs quote (docs/usage/export.rst)
    print(f"Blender's glTF importer: off by {error:.3g} on a curve of size {size:.3g}")


@pytest.mark.parametrize(
    "case", [k for k, (name, s) in enumerate(MATRIX) if s.dim == 2], ids=lambda k: MATRIX[k][0]
)
def test_svgpathtools_reads_each_segment_as_the_curve(tmp_path, case):
    from svgpathtools import parse_path

    _name, spline = MATRIX[case]
    for y in ("up", "down"):
        text = export(spline, "svg", y=y).decode()
        path = parse_path(text.split(' d="')[1].split('"')[0])
        assert len(path) == len(spline.times) - 1
        sign = -1.0 if y == "up" else 1.0
        u = np.linspace(0, 1, 41)
        size = np.abs(spline.points).max()
        for i, segment in enumerate(path):
            got = np.array([segment.point(x) for x in u])
            t = spline.times[i] + u * (spline.times[i + 1] - spline.times[i])
            want = spline(np.clip(t, *spline.domain))
            np.testing.assert_allclose(got.real, want[:, 0], rtol=0, atol=1e-12 * size)
            np.testing.assert_allclose(got.imag, sign * want[:, 1], rtol=0, atol=1e-12 * size)


def test_chromium_draws_the_svg_with_the_curves_length(browser, tmp_path):
    """Debian's Chromium renders the file; SVGPathElement.getTotalLength() is the curve's arc
    length (tcbviz's, to float64 rounding) within 1e-3. The screenshot is kept for a look."""
    spline = TCBSpline([[0, 0], [1, 2], [3, 1], [4, 4], [6, 0], [7, 2.5]], [0, 1, 3.5, 4, 7, 8], bias=0.4)
    path = tmp_path / "curve.svg"
    path.write_bytes(export(spline, "svg"))
    page = browser.new_page(viewport={"width": 640, "height": 480})
    page.goto(path.as_uri())
    length = page.evaluate("document.getElementById('curve').getTotalLength()")
    box = "document.getElementById('curve').getBoundingClientRect()"
    painted = page.evaluate(f"(() => {{ const b = {box}; return [b.width, b.height]; }})()")
    page.screenshot(path=str(tmp_path / "curve.png"))
    page.close()
    assert abs(length - spline.length) <= 1e-3 * spline.length, (length, spline.length)
    assert painted[0] > 500 and painted[1] > 200  # drawn at the size of the viewBox
    shot = tmp_path / "curve.png"
    assert shot.stat().st_size > 2000
    (ROOT / ".tcbviz-results").mkdir(exist_ok=True)
    (ROOT / ".tcbviz-results" / "export-svg-in-chromium.png").write_bytes(shot.read_bytes())


def test_the_glb_round_trips_through_tcbviz_plot_and_identify(tmp_path, capsys):
    from tcbviz.cli import main

    spline = MATRIX[1][1]
    path = tmp_path / "curve.glb"
    path.write_bytes(export(spline, "glb"))
    assert main(["plot", str(path), "--out", str(tmp_path / "back.png")]) == 0
    from tcbviz.export._gltf import read_gltf

    times, values, incoming, outgoing, closed = read_gltf(path)
    back = HermiteSpline(values, times, incoming=incoming, outgoing=outgoing, closed=closed)
    t = np.linspace(*spline.domain, 513)
    assert np.abs(back(np.clip(t, *back.domain)) - spline(t)).max() < 1e-6 * np.abs(spline.points).max()
    capsys.readouterr()


def _blender_script(
    blender: _Blender, tmp_path: Path, spline: TCBSpline, t: np.ndarray, fps: float = 24
) -> dict:
    path = tmp_path / "curve.py"
    path.write_bytes(export(spline, "blender-py"))
    return blender({"kind": "script", "path": str(path), "fps": fps, "times": t.tolist()})


@pytest.mark.parametrize("scale", [1e-8, 1.0])
def test_blender_turns_a_tiny_curve_into_steps_as_the_export_warns(blender, tmp_path, scale):
    """Oracle: Blender itself. At a size of 1e-8 every segment is below FLT_EPSILON and Blender
    holds the key's value across it; the export's warning says exactly that, and says nothing
    for a curve of size 1."""
    from tcbviz.export._blender import limits

    spline = TCBSpline(np.array([[0.0, 0.0], [1.0, 2.0], [3.0, -1.0], [4.0, 1.0]]) * scale)
    middles = np.array([0.5, 1.5, 2.5])
    result = _blender_script(blender, tmp_path, spline, middles)
    held = np.allclose(np.array(result["values"]), spline.points[:3], rtol=0, atol=1e-6 * scale)
    warned = any("as constant" in line for line in limits(spline))
    assert held == warned == (scale < 1e-7)


def test_blender_keeps_a_motion_before_zero_and_starts_the_scene_at_zero(blender, tmp_path):
    spline = TCBSpline([[0.0, 0.0], [1.0, 2.0], [3.0, -1.0]], [-0.51, 1.0, 2.0])
    t = np.linspace(-0.51, 2.0, 11)
    result = _blender_script(blender, tmp_path, spline, t)
    assert result["frames"] == [0, 48]  # not int(-12.24) = -12 below the scene's minimum
    size = np.abs(spline.points).max()
    assert np.abs(np.array(result["values"]) - spline(t)).max() < 1e-5 * size  # frames < 0 kept


def test_blender_refuses_a_motion_past_its_last_frame(blender, tmp_path):
    spline = TCBSpline([[0.0], [1.0], [0.5]], [0.0, 30000.0, 50000.0])
    result = _blender_script(blender, tmp_path, spline, np.array([0.0]))
    assert "past Blender's range of -1048574 to 1048574" in result["refused"]
    assert _blender_script(blender, tmp_path, spline, np.array([0.0, 50000.0]), fps=20)["frames"] == [
        0,
        1000000,
    ]


def test_the_validator_accepts_curves_that_start_before_zero(tmp_path):
    """glTF times may not be negative; the export shifts them (ACCESSOR_ANIMATION_INPUT_NEGATIVE
    before)."""
    spline = TCBSpline([[0.0, 0.0, 1.0], [1.0, 2.0, 0.0], [3.0, -1.0, 2.0]], [-2.5, -1.0, 0.5])
    paths = []
    for to, options in (("glb", {}), ("gltf", {"linear_samples": 3})):
        path = tmp_path / f"negative.{to}"
        path.write_bytes(export(spline, to, **options))
        paths.append(path)
    for report in _validate(paths):
        assert (report["errors"], report["warnings"]) == (0, 0), report["messages"]
