"""What the CLI reads and writes, tried as a hostile or unlucky user would: devices, FIFOs and
links as outputs, crafted glTF files as inputs, every target checked before any is written,
curves at the ends of float64 and float32, and arc lengths a rounding past the curve's end.

Oracles: the exit code and the one line the CLI prints, the kinds and bytes of the files
around (a device stays a device), the glTF document's own fields, hand-derived values, and
``np.nextafter`` for the roundings.
"""

from __future__ import annotations

import json
import os
import stat
import subprocess
from pathlib import Path

import numpy as np
import pytest
import warm
from helpers import ROOT

from tcbviz import TCBSpline
from tcbviz.cli import main
from tcbviz.export import ExportError, export
from tcbviz.export._gltf import GLTFError, read_gltf

KEYS = "t,x,y\n0,0,0\n1,1,1\n2,2,0\n"


@pytest.fixture
def keys(tmp_path: Path) -> Path:
    path = tmp_path / "keys.csv"
    path.write_text(KEYS)
    return path


def _error(capsys) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("tcbviz: error: "), err
    return err[0]


@pytest.mark.parametrize("kind", ["device", "fifo"])
@pytest.mark.parametrize(
    "command",
    [
        ["vectors"],
        ["export", "{keys}", "--to", "svg"],
        ["export", "{keys}", "--to", "keys-csv"],
        ["plot", "{keys}"],
    ],
    ids=["vectors", "export-svg", "export-table", "plot"],
)
def test_an_output_that_is_a_device_or_fifo_is_refused_not_replaced(tmp_path, keys, capsys, kind, command):
    """As root, renaming over /dev/null would destroy it; a device node of our own stands in."""
    target = tmp_path / ("out.png" if command[0] == "plot" else "out")
    if kind == "device":
        os.mknod(target, 0o666 | stat.S_IFCHR, os.makedev(1, 3))  # a copy of /dev/null
    else:
        os.mkfifo(target)
    argv = [a.format(keys=keys) for a in command] + ["--out", str(target)]
    assert main(argv) == 1
    message = _error(capsys)
    assert f"cannot write {target}: it is a {'device' if kind == 'device' else 'FIFO'}" in message
    assert "--out - writes to standard output" in message
    mode = os.lstat(target).st_mode
    assert stat.S_ISCHR(mode) if kind == "device" else stat.S_ISFIFO(mode), "replaced"


def test_dash_means_standard_output_for_export_and_vectors(keys, tmp_path):
    for argv in (
        ["export", str(keys), "--to", "keys-csv", "--out", "-"],
        ["vectors", "--schema", "--out", "-"],
    ):
        done = warm.run("tcbviz", *argv, cwd=tmp_path, timeout=60)
        assert done.returncode == 0 and done.stdout and not (tmp_path / "-").exists(), done.stderr
    table = warm.run("tcbviz", "export", str(keys), "--to", "keys-csv", "--out", "-", text=True, check=True)
    assert table.stdout.splitlines()[2] == "t,x,y,in_x,in_y,out_x,out_y"


@pytest.mark.parametrize(
    ("extra", "fragment"),
    [
        (["--out", "{tmp}/x.svg", "--linear-samples", "3"], "--linear-samples applies to glTF"),
        (["--out", "{tmp}/x.glb", "--y", "down"], "--y applies to SVG only"),
        (["--out", "{tmp}/x.glb", "--to", "svg"], "names a glb file, but --to is svg"),
        (["--out", "{tmp}/x.bin", "--to", "gltf", "--bin"], "the same file as --out"),
        (["--out", "-", "--to", "gltf", "--bin"], "--bin writes two files"),
        (["--out", "{tmp}/x.svg", "--bin"], "--bin applies to .gltf only"),
    ],
)
def test_an_option_for_another_format_is_refused(tmp_path, keys, capsys, extra, fragment):
    argv = ["export", str(keys), *(a.format(tmp=tmp_path) for a in extra)]
    assert main(argv) == 2
    assert fragment in _error(capsys)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keys.csv"]


def test_an_out_ending_in_a_separator_names_a_folder(tmp_path, keys, capsys):
    assert main(["export", str(keys), "--out", f"{tmp_path}/x.svg/"]) == 2
    assert "names a folder; give a file name" in capsys.readouterr().err
    assert not (tmp_path / "x.svg").exists()


def test_every_target_is_checked_before_any_is_written(tmp_path, keys, capsys):
    """A .gltf target that is a folder must not cost the .bin beside it its bytes."""
    (tmp_path / "c.gltf").mkdir()
    other = tmp_path / "c.bin"
    other.write_bytes(b"another export's buffer")
    assert main(["export", str(keys), "--out", str(tmp_path / "c.gltf"), "--bin"]) == 1
    assert "a folder of that name exists" in _error(capsys)
    assert other.read_bytes() == b"another export's buffer"


def test_a_created_folder_is_said(tmp_path, keys, capsys):
    target = tmp_path / "new" / "deeper" / "x.svg"
    assert main(["export", str(keys), "--out", str(target)]) == 0
    assert f"tcbviz: created the folder {tmp_path / 'new'}" in capsys.readouterr().err
    assert target.exists()


def test_a_folder_that_takes_no_file_says_so(keys, capsys):
    assert main(["export", str(keys), "--to", "svg", "--out", "/proc/version"]) == 1
    assert "the folder /proc takes no new file" in _error(capsys)


# ---- glTF files as input ----------------------------------------------------------------------


@pytest.fixture
def gltf(tmp_path: Path) -> dict:
    spline = TCBSpline([[0.0, 0.0], [1.0, 1.0], [2.0, 0.0]])
    return json.loads(export(spline, "gltf"))


def _write(path: Path, document: object) -> Path:
    path.write_text(json.dumps(document))
    return path


@pytest.mark.parametrize("command", ["plot", "export", "identify"])
@pytest.mark.parametrize("kind", ["fifo", "zero"])
def test_a_gltf_input_that_is_a_fifo_or_dev_zero_is_refused_at_once(tmp_path, capsys, command, kind):
    path = tmp_path / "f.glb"
    if kind == "fifo":
        os.mkfifo(path)
    else:
        path.symlink_to("/dev/zero")
    argv = {
        "plot": ["plot", str(path), "--out", str(tmp_path / "o.png")],
        "export": ["export", str(path), "--out", str(tmp_path / "o.csv"), "--to", "keys-csv"],
        "identify": ["identify", str(path)],
    }[command]
    assert main(argv) == 1  # a hang or a MemoryError never returns here
    assert f"{path}: is a {'FIFO' if kind == 'fifo' else 'device'}" in _error(capsys)


@pytest.mark.parametrize(
    ("uri", "fragment"),
    [
        ("../secret.txt", "is not a path inside the glTF file's folder"),
        ("%2e%2e/secret.txt", "is not a path inside the glTF file's folder"),
        ("/etc/passwd", "is not a path inside the glTF file's folder"),
        ("file:///etc/passwd", "names another place"),
        ("linked.bin", "is a symbolic link"),
        ("fifo.bin", "is a FIFO"),
        ("zero.bin", "is a symbolic link"),
        ("data:abc", "a data URI without a base64 payload"),
        ("data:application/octet-stream;base64,@@@", "is not valid base64"),
    ],
)
def test_a_buffer_outside_the_files_folder_is_never_read(tmp_path, gltf, capsys, uri, fragment):
    """A crafted .gltf must not make a key-table export leak another file's bytes."""
    secret = tmp_path / "secret.txt"
    secret.write_bytes(b"hunter2" * 40)
    sub = tmp_path / "sub"
    sub.mkdir()
    (sub / "linked.bin").symlink_to(secret)
    (sub / "zero.bin").symlink_to("/dev/zero")
    os.mkfifo(sub / "fifo.bin")
    gltf["buffers"][0]["uri"] = uri
    path = _write(sub / "evil.gltf", gltf)
    out = tmp_path / "leak.csv"
    assert main(["export", str(path), "--out", str(out), "--to", "keys-csv"]) == 1
    assert fragment in _error(capsys)
    assert not out.exists()


def test_a_buffer_beside_the_file_is_read(tmp_path, keys):
    assert main(["export", str(keys), "--out", str(tmp_path / "c.gltf"), "--bin"]) == 0
    times, values, *_ = read_gltf(tmp_path / "c.gltf")
    assert times.tolist() == [0.0, 1.0, 2.0] and values[1].tolist() == [1.0, 1.0]


@pytest.mark.parametrize(
    ("document", "fragment"),
    [
        ([1, 2], "the glTF document must be a JSON object; got an array"),
        ({"animations": "abc"}, "the document.animations must be an array"),
        ({"buffers": [{"uri": 5}]}, "buffers[0].uri must be a string; got a whole number 5"),
        ({"animations": [{"channels": []}]}, "animations[0] has no 'samplers'"),
        ({"animations": [{"samplers": [], "channels": [{"sampler": 3, "target": {"path": "translation"}}]}]},
         "is 3, but there are 0"),
    ],
)  # fmt: skip
def test_a_malformed_gltf_names_the_field(tmp_path, capsys, document, fragment):
    path = _write(tmp_path / "m.gltf", document)
    assert main(["plot", str(path), "--out", str(tmp_path / "o.png")]) == 1
    message = _error(capsys)
    assert fragment in message and "Traceback" not in message


@pytest.mark.parametrize("value", [1.5, True, 0, 4])
def test_a_dimension_that_is_not_1_2_or_3_is_refused(tmp_path, gltf, value):
    gltf["nodes"][0]["extras"]["tcbviz"]["dimension"] = value
    with pytest.raises(GLTFError, match="dimension"):
        read_gltf(_write(tmp_path / "d.gltf", gltf))


def test_a_deeply_nested_gltf_is_refused(tmp_path):
    path = tmp_path / "deep.gltf"
    path.write_text("[" * 200_000)
    with pytest.raises(GLTFError, match="nested too deeply"):
        read_gltf(path)


# ---- curves at the edges -----------------------------------------------------------------------


def test_negative_key_times_shift_to_zero_and_read_back(tmp_path, capsys):
    """glTF times cannot be negative: the file starts at 0, extras record the shift, and the
    curve read back has its own times again."""
    keys = tmp_path / "neg.csv"
    keys.write_text("t,x,y\n-1.5,0,0\n1,1,1\n2,2,0\n")
    out = tmp_path / "neg.glb"
    assert main(["export", str(keys), "--out", str(out), "--linear-samples", "4"]) == 0
    assert "shifted by +1.5 to start at 0" in capsys.readouterr().err
    times, *_ = read_gltf(out)
    assert times.tolist() == [-1.5, 1.0, 2.0]
    spline = TCBSpline([[0, 0], [1, 1], [2, 0]], [-1.5, 1, 2])
    document = json.loads(export(spline, "gltf"))
    assert document["accessors"][0]["min"] == [0.0] and document["accessors"][0]["max"] == [3.5]
    assert document["nodes"][0]["extras"]["tcbviz"]["time_offset"] == -1.5


@pytest.mark.parametrize("scale", [1e-40, 1e-46])
def test_values_below_float32s_normal_range_are_refused_as_overflow_is(scale):
    spline = TCBSpline(np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 0.0]]) * scale)
    with pytest.raises(ExportError, match="below float32's normal range"):
        export(spline, "glb")


def test_a_tiny_tangent_beside_a_large_curve_is_kept():
    """Underflow that float32 could not show anyway (below its precision at the curve's
    scale) is no reason to refuse."""
    spline = TCBSpline([[0.0, 0.0], [100.0, 1e-40], [200.0, 0.0]], ends="duplicate")
    assert export(spline, "glb")[:4] == b"glTF"


HUGE_TABLE = "t,x,y,in_x,in_y,out_x,out_y\n0,1.7e308,0,0,0,3.5e307,1\n1,1.7e308,1,-3.5e307,1,0,0\n"


@pytest.mark.parametrize("to", ["svg", "blender-py", "bezier-csv", "bezier-json"])
def test_handles_beyond_float64_are_one_clear_line(tmp_path, capsys, to):
    table = tmp_path / "huge.csv"
    table.write_text(HUGE_TABLE)
    out = tmp_path / "out.x"
    assert main(["export", str(table), "--out", str(out), "--to", to]) == 1
    assert "Bézier handles" in _error(capsys) and not out.exists()


def test_plot_of_a_curve_too_large_to_draw_does_not_blame_the_title(tmp_path, capsys):
    table = tmp_path / "huge.csv"
    table.write_text(HUGE_TABLE)
    assert main(["plot", str(table), "--out", str(tmp_path / "o.png")]) == 1
    message = _error(capsys)
    assert "--title" not in message and "rescale the points" in message


@pytest.mark.parametrize("to", ["keys-csv", "keys-json", "bezier-csv", "bezier-json"])
@pytest.mark.parametrize("dim", [1, 2, 4])
def test_every_table_we_write_reads_back_as_its_curve(tmp_path, to, dim):
    rng = np.random.default_rng(dim)
    spline = TCBSpline(rng.normal(size=(5, dim)), [0, 1, 2.5, 3, 4.5], tension=rng.uniform(-1, 1, 5))
    path = tmp_path / f"table.{to.split('-')[1]}"
    path.write_bytes(export(spline, to))
    back = tmp_path / "back.json"
    assert main(["export", str(path), "--out", str(back), "--to", "keys-json"]) == 0
    table = json.loads(back.read_text())
    t = np.linspace(0, 4.5, 91)
    from tcbviz import HermiteSpline

    again = HermiteSpline(
        np.array(table["values"]), np.array(table["times"]),
        incoming=np.array(table["incoming"]), outgoing=np.array(table["outgoing"]),
    )  # fmt: skip
    # Hermite tables hold the tangents exactly; a Bézier handle divided back by its third of
    # a step is the tangent to a few roundings
    np.testing.assert_allclose(again(t), spline(t), rtol=0, atol=1e-13 * np.abs(spline.points).max())


# ---- arc length at its ends ---------------------------------------------------------------------


def test_a_length_a_few_roundings_past_an_end_is_that_end():
    spline = TCBSpline([[0.0, 0.0], [1.0, 2.0], [3.0, -1.0], [4.0, 1.0]], [0, 1, 2.5, 3])
    total = spline.length
    above = [total]
    for _ in range(4):
        above.append(float(np.nextafter(above[-1], np.inf)))
    assert spline.time_at_length(above).tolist() == [3.0] * 5
    below = [-k * float(np.spacing(total)) for k in range(1, 5)]  # up to four roundings below 0
    assert spline.time_at_length(below).tolist() == [0.0] * 4
    assert spline.time_at_length(float(np.nextafter(0.0, -1.0))) == 0.0
    with pytest.raises(ValueError, match="is outside the curve's length range"):
        spline.time_at_length(total + 5 * np.spacing(total))
    with pytest.raises(ValueError, match="is outside the curve's length range"):
        spline.time_at_length(-5 * np.spacing(total))


def test_beads_at_every_length_never_throw_in_tcb_js(tmp_path):
    """The explorer's beads ask for total * k / (n - 1): for 2,000 curve lengths and every k,
    tcb.js answers (it threw for about 8.6 % of lengths)."""
    script = tmp_path / "beads.js"
    source = """
        const TCB = require(PATH);
        let bad = 0, asked = 0;
        for (let k = 0; k < 2000; k++) {
          const points = [[0, 0], [1 + k * 1e-4, 2], [3, -1 + k * 1e-5], [4, 1]];
          const s = TCB.build({points: points, times: [0, 1, 2.5, 3]});
          const total = s.length();
          for (let j = 0; j < 24; j++) {
            asked++;
            try { s.timeAtLength(total * j / 23); } catch (e) { bad++; }
          }
          let up = total;  // a rounding or a few above the length
          for (let j = 0; j < 4; j++) up = up + up * 1.1102230246251565e-16;
          try { s.timeAtLength(up); } catch (e) { bad++; }
        }
        console.log(JSON.stringify({bad, asked}));
    """
    script.write_text(source.replace("PATH", json.dumps(str(ROOT / "tcbviz/site/explorer/tcb.js"))))
    done = subprocess.run(["node", str(script)], capture_output=True, text=True, timeout=120, check=True)
    assert json.loads(done.stdout) == {"bad": 0, "asked": 48000}


def test_a_key_file_is_read_with_its_records_whole(tmp_path):
    """The whole-file cases of the shared table (the browser's reader is tested on the same)."""
    from tcbviz.keyfile import KeyFileError, read_keys

    cases = json.loads((ROOT / "tests/data/keyfile_cases.json").read_text(encoding="utf-8"))["csv_files"]
    for case in cases:
        path = tmp_path / "k.csv"
        path.write_bytes(case["text"].encode())
        if "points" in case:
            assert read_keys(path)["points"] == case["points"], case["about"]
        else:
            with pytest.raises(KeyFileError) as info:
                read_keys(path)
            assert str(info.value) == f"{path} {case['error']}", case["about"]


def test_too_many_beads_is_a_usage_error_not_a_memory_error(tmp_path, keys, capsys):
    assert main(["plot", str(keys), "--out", str(tmp_path / "o.png"), "--beads", "10000000000"]) == 2
    assert "expected at most 100,000 beads" in capsys.readouterr().err


def test_a_figure_name_too_long_for_a_file_system_is_refused():
    from tcbviz.regression._user import FigureNameError, check_name

    assert check_name("a" * 200) == "a" * 200
    with pytest.raises(FigureNameError, match="at most 200 characters"):
        check_name("a" * 300)


@pytest.mark.parametrize(
    ("option", "value"),
    [("--tension", "٠.٥"), ("--bias", "1_0"), ("--continuity", "nan"), ("--period", "inf")],
)
def test_option_numbers_follow_the_key_files_grammar(tmp_path, keys, capsys, option, value):
    """Python's float() takes Arabic-Indic digits, underscores, nan and inf; the key files do
    not, and neither do the options (oracle: the grammar table's refused cells)."""
    assert main(["plot", str(keys), "--out", str(tmp_path / "o.png"), f"{option}={value}"]) == 2
    assert (
        "expected a decimal number" in capsys.readouterr().err or "beyond float64" in capsys.readouterr().err
    )


def test_key_times_follow_the_grammar_too(tmp_path, capsys):
    samples = tmp_path / "s.csv"
    samples.write_text("t,x\n0,0\n1,1\n2,4\n")
    assert main(["identify", str(samples), "--key-times", "0,1_0,2"]) == 2
    assert "expected comma-separated decimal numbers" in capsys.readouterr().err
