"""The explorer's export buttons: the same bytes as ``tcbviz export`` for the same state.

Oracle: tcbviz's own writers (tcbviz.export) and the command line run on the explorer's
key file. export.js is a port; here it is held to the Python bytes on 60 random curves
under node, and its buttons, clicked in headless Chromium, to the CLI.
"""

from __future__ import annotations

import base64
import json
import subprocess
import urllib.parse
from importlib.resources import files
from pathlib import Path

import numpy as np
import pytest
import warm
from helpers import EXPLORER_PAGE, open_page, shared_site

import tcbviz
from tcbviz import TCBSpline
from tcbviz.export import export

EXPLORER = files("tcbviz") / "site" / "explorer"
HARNESS = r"""
const TCB = require(process.argv[1] + "/tcb.js");
const EX = require(process.argv[1] + "/export.js");
const cases = JSON.parse(require("fs").readFileSync(0, "utf8"));
const out = cases.map((c) => {
  const s = TCB.build(c);
  const r = { version: EX.VERSION, csv: EX.keysCsv(s) };
  try { r.glb = Buffer.from(EX.glb(s)).toString("base64"); } catch (e) { r.glb = "error: " + e.message; }
  try { r.svg = EX.svg(s, c.y); } catch (e) { r.svg = "error: " + e.message; }
  return r;
});
process.stdout.write(JSON.stringify(out));
"""
RULES = ("eberly", "kochanek-bartels", "span", "barry-goldman")


def _cases():
    rng = np.random.default_rng(3)
    cases = []
    for k in range(60):
        dim, n = 1 + k % 3, 2 + k % 6
        ends = ("natural", "duplicate", "reflect", "closed")[k % 4]
        cases.append(
            {
                "points": (rng.normal(size=(n, dim)) * 10 ** rng.uniform(-3, 3)).tolist(),
                "times": np.cumsum(rng.uniform(0.1, 3, n + (ends == "closed"))).tolist(),
                "rule": RULES[(k // 4) % 4],
                "ends": ends,
                "tension": rng.uniform(-1, 1, n).tolist(),
                "continuity": rng.uniform(-1, 1, n).tolist(),
                "bias": rng.uniform(-1, 1, n).tolist(),
                "matchSpeed": k % 5 == 0,
                "y": ("up", "down")[k % 2],
            }
        )
    return cases


def test_export_js_writes_pythons_bytes():
    cases = _cases()
    done = subprocess.run(
        ["node", "-e", HARNESS, str(EXPLORER)],
        input=json.dumps(cases),
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    compared = 0
    for case, js in zip(cases, json.loads(done.stdout)):
        assert js["version"] == tcbviz.__version__
        dials = {name: case[name] for name in ("tension", "continuity", "bias")}
        spline = TCBSpline(
            case["points"],
            case["times"],
            rule=case["rule"],
            ends=case["ends"],
            match_speed=case["matchSpeed"],
            **dials,
        )
        assert base64.b64decode(js["glb"]) == export(spline, "glb")
        assert js["csv"].encode() == export(spline, "keys-csv")
        if spline.dim == 2:
            assert js["svg"].encode() == export(spline, "svg", y=case["y"])
            compared += 1
        else:
            assert js["svg"].startswith("error: SVG draws 2-D curves")
    assert compared >= 15


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    return shared_site(tmp_path_factory, EXPLORER_PAGE)


@pytest.mark.parametrize(
    "state",
    [
        {"times": [0, 1, 3.5, 4, 7, 8], "rule": "span", "tension": [0.2] * 6, "bias": [-0.4] * 6},
        {"ends": "closed", "times": [0, 1, 2, 4, 5, 6, 7], "matchSpeed": True, "yDown": True},
    ],
    ids=["open-span", "closed-y-down"],
)
def test_the_buttons_download_what_the_cli_writes(browser, site, tmp_path, state):
    url = (site / "index.html").as_uri() + "#" + urllib.parse.quote(json.dumps(state))
    ctx, page, problems = open_page(browser, url)
    page.click("summary:has-text('export, code and files')")
    got = {}
    for kind in ("glb", "svg"):
        with page.expect_download() as info:
            page.click(f"button:has-text('download .{kind}')")
        download = info.value
        assert download.suggested_filename == f"tcb-curve.{kind}"
        got[kind] = Path(download.path()).read_bytes()
    page.click("button:has-text('copy key table')")
    got["csv"] = page.input_value("textarea[aria-label='Hermite key table (CSV)']").encode()
    keys = tmp_path / "keys.json"
    keys.write_text(page.input_value("textarea[aria-label='key file for tcbviz plot']"))
    y = "down" if state.get("yDown") else "up"
    for kind, extra in (("glb", []), ("svg", ["--y", y]), ("csv", ["--to", "keys-csv"])):
        out = tmp_path / f"cli.{kind}"
        done = warm.run("tcbviz", "export", str(keys), "--out", str(out), *extra, text=True)
        assert done.returncode == 0, done.stderr
        assert got[kind] == out.read_bytes(), kind
    # blob: URLs are the downloads themselves, not a request off the page
    assert [p for p in problems if not p.startswith("blob:")] == []
    ctx.close()


@pytest.mark.parametrize(
    "text",
    [
        "t,x,y\n0,0,0\n1,4,3\n2.5,9,1\n4,12,5\n",  # a CSV file never says the rule or the ends
        '{"points": [[0, 0], [4, 3], [9, 1], [12, 5]], "times": [0, 1, 2.5, 4], "rule": "span"}',
        '{"points": [[0, 0], [4, 3], [9, 1]], "rule": "span", "ends": "reflect", "match_speed": false}',
    ],
    ids=["csv", "json-with-rule", "json-with-everything"],
)
def test_an_imported_file_downloads_what_tcbviz_export_writes_with_the_options_it_names(
    browser, site, tmp_path, text
):
    """Was a bug: the page applied its own ends (duplicate) to a file that names none and said
    nothing, while the CLI applies natural. The page's settings stand for what a file leaves
    out, as tcbviz export's options do, and the page names them as those options: with them
    the command line writes the same bytes."""
    import shlex

    ctx, page, problems = open_page(browser, (site / "index.html").as_uri())
    name = "keys.csv" if text.startswith("t,") else "keys.json"
    page.evaluate("([n, t]) => tcbviz.explorer.instances[0].importText(n, t)", [name, text])
    note = page.inner_text(".tx-error >> nth=0")
    options: list[str] = []
    if "ends" not in text:
        assert note.startswith(f"tcbviz: note: {name} gives no ") and "--ends duplicate" in note, note
        options = shlex.split(note.split(f"tcbviz export {name} ", 1)[1].split(" writes", 1)[0])
        said = page.evaluate("() => tcbviz.explorer.instances[0].live.textContent")
        assert " ".join(options) in said, said
    else:
        assert note == "", note  # the file says everything: nothing to announce
    page.click("summary:has-text('export, code and files')")
    with page.expect_download() as info:
        page.click("button:has-text('download .glb')")
    glb = Path(info.value.path()).read_bytes()
    source = tmp_path / name
    source.write_text(text)
    out = tmp_path / "cli.glb"
    done = warm.run("tcbviz", "export", str(source), *options, "--out", str(out), text=True)
    assert done.returncode == 0, done.stderr
    assert glb == out.read_bytes()
    assert [p for p in problems if not p.startswith("blob:")] == []
    ctx.close()
