"""tcbviz export: the formats' own structure, round trips through tcbviz's readers, the CLI.

The real readers (glTF-Validator, three.js, Blender, svgpathtools, Chromium) are in
tests/export/test_export_readers.py; here the oracles are the formats' specifications (the GLB
header and chunk layout of glTF 2.0, section 4.4; SVG's path grammar) and TCBSpline itself.
"""

from __future__ import annotations

import json
import struct

import numpy as np
import pytest

from tcbviz import HermiteSpline, TCBSpline
from tcbviz.cli import main
from tcbviz.conformance._inputs import read_key_table
from tcbviz.export import FORMATS, ExportError, export
from tcbviz.export._gltf import read_gltf

POINTS = np.array([[0, 0], [1, 2], [3, 1], [4, 4], [6, 0.0]])
TIMES = np.array([0, 1, 3.5, 4, 7.0])


def _spline(dim=2, closed=False, **kwargs):
    points = np.column_stack([POINTS, POINTS[:, 0] * 0.5][:dim]) if dim == 3 else POINTS[:, :dim]
    times = np.append(TIMES, 8.0) if closed else TIMES
    return TCBSpline(points, times, ends="closed" if closed else "natural", rule="span", bias=0.3, **kwargs)


def test_every_format_is_deterministic_bytes():
    for to in FORMATS:
        first, again = export(_spline(), to), export(_spline(), to)
        assert first == again and len(first) > 100, to


def test_glb_layout_follows_the_specification():
    """glTF 2.0 §4.4: a 12-byte header, then 4-byte aligned JSON (space-padded) and BIN chunks."""
    blob = export(_spline(3), "glb")
    magic, version, total = struct.unpack_from("<III", blob)
    assert (magic, version, total) == (0x46546C67, 2, len(blob))
    json_length, json_kind = struct.unpack_from("<II", blob, 12)
    assert json_kind == 0x4E4F534A and json_length % 4 == 0
    document = json.loads(blob[20 : 20 + json_length])
    bin_length, bin_kind = struct.unpack_from("<II", blob, 20 + json_length)
    assert bin_kind == 0x004E4942 and bin_length % 4 == 0
    assert 20 + json_length + 8 + bin_length == len(blob)
    sampler = document["animations"][0]["samplers"][0]
    assert sampler["interpolation"] == "CUBICSPLINE"
    assert document["accessors"][sampler["output"]]["count"] == 3 * len(TIMES)  # in, value, out per key


@pytest.mark.parametrize("closed", [False, True])
@pytest.mark.parametrize("dim", [1, 2, 3])
def test_gltf_reads_back_as_the_curve_to_float32(tmp_path, dim, closed):
    spline = _spline(dim, closed)
    for to in ("glb", "gltf"):
        path = tmp_path / f"curve.{to}"
        with open(path, "wb") as handle:
            handle.write(export(spline, to, linear_samples=4))
        times, values, incoming, outgoing, is_closed = read_gltf(path)
        assert is_closed == closed and values.shape == spline.points.shape
        back = HermiteSpline(values, times, incoming=incoming, outgoing=outgoing, closed=closed)
        t = np.linspace(*spline.domain, 1001)
        size = np.abs(spline.points).max()
        assert np.abs(back(t) - spline(t)).max() <= 1e-6 * size


@pytest.mark.parametrize("closed", [False, True])
@pytest.mark.parametrize("to", ["keys-csv", "keys-json"])
def test_key_tables_read_back_as_the_same_curve_to_the_bit(tmp_path, to, closed):
    spline = _spline(3, closed)
    path = tmp_path / f"keys.{to.split('-')[1]}"
    path.write_bytes(export(spline, to))
    raw = read_key_table(path, closed=True if closed and to == "keys-csv" else None)
    back = HermiteSpline(
        raw.values, raw.times, incoming=raw.incoming, outgoing=raw.outgoing, closed=raw.closed
    )
    t = np.linspace(*spline.domain, 257)
    assert np.array_equal(back(t), spline(t))


def test_bezier_table_handles_are_a_third_of_each_interval():
    spline = _spline()
    table = json.loads(export(spline, "bezier-json"))
    t = np.array(table["t"])
    steps = np.diff(t)
    np.testing.assert_allclose(np.array(table["right_t"])[:-1], t[:-1] + steps / 3, rtol=1e-15)
    np.testing.assert_allclose(np.array(table["left_t"])[1:], t[1:] - steps / 3, rtol=1e-15)
    control = spline.bezier()
    np.testing.assert_allclose(np.array(table["right"])[:-1], control[:, 1], rtol=1e-15)
    np.testing.assert_allclose(np.array(table["left"])[1:], control[:, 2], rtol=1e-15)


def test_svg_is_one_path_of_c_commands_with_a_viewbox_around_the_overshoot():
    # bias and tension make the curve overshoot the keys' box
    spline = TCBSpline(POINTS, TIMES, tension=-0.8)
    text = export(spline, "svg").decode()
    d = text.split(' d="')[1].split('"')[0]
    assert d.startswith("M ") and d.count("C ") == len(POINTS) - 1 and "L" not in d
    box = [float(v) for v in text.split('viewBox="')[1].split('"')[0].split()]
    dense = spline(np.linspace(*spline.domain, 20001)) * [1, -1]  # y up: the file holds -y
    assert box[0] <= dense[:, 0].min() and box[0] + box[2] >= dense[:, 0].max()
    assert box[1] <= dense[:, 1].min() and box[1] + box[3] >= dense[:, 1].max()
    keys_box_y = (-POINTS[:, 1]).min()
    assert dense[:, 1].min() < keys_box_y  # the curve does overshoot the keys
    assert "y up" in text and 'data-y="up"' in text
    down = export(spline, "svg", y="down").decode()
    assert 'data-y="down"' in down and "-2.0" not in down.split(' d="')[1].split('"')[0][:20]


@pytest.mark.parametrize(
    ("spline", "to", "message"),
    [
        (_spline(3), "svg", "SVG draws 2-D curves; these keys have 3 coordinates"),
        (_spline(1), "svg", "these keys have 1 coordinate"),
        (TCBSpline(np.zeros((3, 4))), "glb", "these keys have 4"),
        (TCBSpline([[0, 0], [1e39, 0]]), "glb", "exceed float32"),
        (TCBSpline([[0, 0], [1, 0]], [1e8, 1e8 + 1]), "glb", "are the same float32"),
    ],
)
def test_what_a_format_cannot_hold_is_a_clear_error(spline, to, message):
    with pytest.raises(ExportError, match=message):
        export(spline, to)


def test_cli_exports_and_infers_the_format_from_the_suffix(tmp_path, capsys):
    keys = tmp_path / "keys.csv"
    keys.write_text("t,x,y\n0,0,0\n1,1,2\n3.5,3,1\n4,4,4\n7,6,0\n")
    for name, to in (("a.glb", "glb"), ("a.gltf", "gltf"), ("a.svg", "svg"), ("a.py", "blender-py")):
        assert main(["export", str(keys), "--out", str(tmp_path / name), "--rule", "span"]) == 0
        spline = TCBSpline(POINTS, TIMES, rule="span")
        assert (tmp_path / name).read_bytes() == export(spline, to)
    assert main(["export", str(keys), "--out", str(tmp_path / "t.csv"), "--to", "keys-csv"]) == 0
    assert (
        main(["export", str(tmp_path / "t.csv"), "--out", str(tmp_path / "back.svg")]) == 0
    )  # a key table in
    assert (
        main(["export", str(tmp_path / "a.glb"), "--out", str(tmp_path / "b.csv"), "--to", "bezier-csv"]) == 0
    )
    assert main(["export", str(keys), "--out", str(tmp_path / "c.gltf"), "--bin"]) == 0
    document = json.loads((tmp_path / "c.gltf").read_text())
    assert document["buffers"][0]["uri"] == "c.bin" and (tmp_path / "c.bin").exists()
    capsys.readouterr()


@pytest.mark.parametrize(
    ("args", "code", "message"),
    [
        (["--out", "x.csv"], 2, "say which format with --to"),
        (["--out", "x.glb", "--bin"], 2, "--bin applies to .gltf only"),
        (["--out", "x.svg", "--ends", "closed"], 1, "a spline needs at least 2"),
        (["--out", "{folder}/file/x.glb"], 1, "cannot write"),
    ],
)
def test_cli_errors_are_one_line_and_write_nothing(tmp_path, capsys, args, code, message):
    keys = tmp_path / "keys.csv"
    keys.write_text("t,x,y,z\n0,0,0,0\n1,1,2,0\n")
    (tmp_path / "file").write_text("")
    args = [a.replace("{folder}", str(tmp_path)) for a in args]
    if "closed" in args:  # a closed curve of one key: no segment at all
        keys.write_text("t,x,y\n0,0,0\n")
        args = ["--out", str(tmp_path / "x.svg"), "--ends", "closed", "--period", "1"]
    before = sorted(p.name for p in tmp_path.iterdir())
    assert main(["export", str(keys), *args]) == code
    err = capsys.readouterr().err
    assert err.startswith("tcbviz: error:") and err.count("\n") == 1, err
    assert message in err
    assert sorted(p.name for p in tmp_path.iterdir()) == before


def test_the_blender_script_is_python_with_the_keys_in_it():
    script = export(_spline(3), "blender-py").decode()
    compile(script, "curve.py", "exec")
    namespace: dict = {}
    exec(script.split("\n\ndef build")[0], namespace)
    assert namespace["DIMENSION"] == 3 and len(namespace["TIMES"]) == len(TIMES)
    assert "FREE" in script and "fcurve_ensure_for_datablock" in script
