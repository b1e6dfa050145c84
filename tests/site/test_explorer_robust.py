"""The explorer where it once broke: bad links, closed curves in and out, typed
values lost on a click, key files read differently from the CLI, a view that clipped the
curve, and the ``.. tcbviz-explorer::`` directive taking bad keys at build time.

Oracles: the CLI (``tcbviz plot`` and its messages) and TCBSpline for every number; the
grammar table ``tests/data/keyfile_cases.json``; geometry for the view (every drawn sample
inside the viewBox).
"""

from __future__ import annotations

import json
import urllib.parse
from pathlib import Path

import pytest
from helpers import (
    EXPLORER_PAGE,
    NOTE_KEYS,
    TESTS,
    build_site,
    key_file,
    open_page,
    page_state,
    screen_of,
    shared_site,
    sphinx,
)

from tcbviz.cli import main
from tcbviz.keyfile import KeyFileError, read_keys

CASES = json.loads((TESTS / "data" / "keyfile_cases.json").read_text(encoding="utf-8"))


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    return shared_site(tmp_path_factory, EXPLORER_PAGE)


def _keys_drawn(page) -> int:
    return page.locator(".tx-keydot").count()


BAD_LINKS = [
    ('{"tension":2}', "the link's state is not valid: tension=2.0 is outside the valid range [-1, 1]"),
    ('{"rule":"x"}', "the link's state is not valid: rule must be one of"),
    ('{"points":[[0,0]]}', "the link's state is not valid: points must hold at least 2 keys; got 1"),
    ('{"show":null}', "the link's state is not valid: show must be an object of handles, ghost, allRules"),
    ('{"show":{"handles":1}}', "show.handles must be true or false"),
    ('{"pionts":[[0,0],[1,1]]}', "unknown field 'pionts'"),
    ("[1,2]", "must be a JSON object, not an array"),
    ("not json", "the link's state is not JSON"),
    ("javascript:alert(1)", "the link's state is not JSON"),
]


@pytest.mark.parametrize(("fragment", "message"), BAD_LINKS, ids=[b[0] for b in BAD_LINKS])
def test_a_bad_link_keeps_a_working_explorer_and_says_why(browser, site, fragment, message):
    """Was a bug: the message showed but no keys were drawn and every click threw."""
    url = (site / "index.html").as_uri() + "#" + urllib.parse.quote(fragment)
    ctx, page, problems = open_page(browser, url)
    assert message in page.inner_text(".tx-error")
    assert _keys_drawn(page) == 6  # the default curve, alive
    page.mouse.click(*screen_of(page, [78, 70]))  # a click adds a key instead of throwing
    assert _keys_drawn(page) == 7
    assert problems == []
    ctx.close()


def test_a_link_with_null_times_means_uniform_times(browser, site):
    ctx, page, problems = open_page(
        browser, (site / "index.html").as_uri() + "#" + urllib.parse.quote('{"times":null}')
    )
    assert page_state(page)["times"] == [0, 1, 2, 3, 4, 5] and page.inner_text(".tx-error") == ""
    assert problems == []
    ctx.close()


def test_a_bad_state_in_one_explorer_does_not_stop_the_next(browser, tmp_path):
    pages = {"index.rst": "Two\n===\n\n.. tcbviz-explorer::\n\n.. tcbviz-explorer::\n"}
    out = build_site(tmp_path / "two", pages)
    url = (out / "index.html").as_uri() + "#" + urllib.parse.quote('{"show":null}')
    ctx, page, problems = open_page(browser, url)
    assert page.evaluate("tcbviz.explorer.instances.length") == 2
    assert page.locator(".tx-keydot").count() == 12
    assert problems == []
    ctx.close()


# -- closed curves through the key file, both ways ---------------------------------------


def _import(page, name: str, text: str) -> bool:
    return page.evaluate("([n, t]) => tcbviz.explorer.instances[0].importText(n, t)", [name, text])


@pytest.mark.parametrize(
    ("name", "text"),
    [
        (
            "loop.json",
            json.dumps(
                {
                    "points": [[0, 0], [100, 0], [100, 100], [0, 100]],
                    "times": [0, 1, 2, 3, 10],
                    "ends": "closed",
                }
            ),
        ),
        ("loop.csv", "t,x,y\n0,0,0\n1,100,0\n2,100,100\n3,0,100\n10,0,0\n"),
    ],
)
def test_a_loop_keeps_its_closing_time_in_and_out(browser, site, tmp_path, name, text):
    """Was a bug: the closing step was reset to the mean step on import, and the export of a
    closed curve was refused by tcbviz plot."""
    ctx, page, problems = open_page(browser, (site / "index.html").as_uri())
    if name.endswith(".csv"):
        page.select_option("select[aria-label='ends']", "closed")
    assert _import(page, name, text), page.inner_text(".tx-error")
    assert page_state(page)["times"] == [0, 1, 2, 3, 10]
    exported = key_file(page)
    assert exported["times"] == [0, 1, 2, 3, 10] and exported["ends"] == "closed"
    path = tmp_path / "exported.json"
    path.write_text(json.dumps(exported))
    assert main(["plot", str(path), "--out", str(tmp_path / "loop.png")]) == 0
    spline = page.evaluate("tcbviz.explorer.instances[0].spline.times")
    assert spline == [0, 1, 2, 3, 10]
    assert problems == []
    ctx.close()


# -- typed values and a click --------------------------------------------------------------


def test_a_typed_time_is_kept_when_another_key_is_clicked(browser, site):
    """Was a bug: the key's pointerdown prevented the field's blur, so the value was lost."""
    ctx, page, problems = open_page(browser, (site / "index.html").as_uri())
    page.focus(".tx-keydot >> nth=2")
    page.fill("input[aria-label='time of the selected key']", "2.5")  # no Enter
    page.evaluate("document.querySelector('.tx-canvas').scrollIntoView()")  # a scroll, not a blur
    page.mouse.click(*screen_of(page, NOTE_KEYS[4]))
    state = page_state(page)
    assert state["times"][2] == 2.5
    assert page.evaluate("tcbviz.explorer.instances[0].selected") == 4
    assert page.inner_text(".tx-key").startswith("key 4")
    assert problems == []
    ctx.close()


def test_a_typed_tension_applies_to_its_key_and_the_clicked_key_is_selected(browser, site):
    ctx, page, problems = open_page(browser, (site / "index.html").as_uri())
    page.focus(".tx-keydot >> nth=3")
    page.fill("input[aria-label='tension value']", "0.5")  # no Enter
    page.mouse.click(*screen_of(page, NOTE_KEYS[5]))
    assert page_state(page)["tension"] == [0, 0, 0, 0.5, 0, 0]
    assert page.evaluate("tcbviz.explorer.instances[0].selected") == 5
    page.fill("input[aria-label='time of the selected key']", "5.5")
    page.keyboard.press("Enter")
    assert page_state(page)["times"][5] == 5.5  # to the key now selected, not the previous one
    assert problems == []
    ctx.close()


def test_the_focused_key_keeps_the_focus_across_a_redraw(browser, site):
    ctx, page, problems = open_page(browser, (site / "index.html").as_uri())
    page.focus(".tx-keydot >> nth=2")
    page.keyboard.press("ArrowRight")  # a committed change redraws every circle
    assert page.evaluate("document.activeElement === document.querySelectorAll('.tx-keydot')[2]")
    page.keyboard.press("ArrowRight")
    assert page_state(page)["points"][2] == [144, 86]  # both presses moved key 2
    assert problems == []
    ctx.close()


# -- one key-file grammar, in the browser too ------------------------------------------------


def test_the_browser_reads_key_files_as_the_cli_does(browser, site, tmp_path):
    """Was a bug: every case of the shared table, the same value or the same message as the
    CLI's reader (tcbviz.keyfile)."""
    ctx, page, problems = open_page(browser, (site / "index.html").as_uri())
    texts = [f"t,x\n0,0\n1,{case['cell']}\n" for case in CASES["csv"]]
    got = page.evaluate(
        """(texts) => texts.map((t) => {
             try { return {ok: tcbviz.explorer.readKeyFile('k.csv', t).points[1][0]}; }
             catch (e) { return {error: e.message}; } })""",
        texts,
    )
    for case, text, js in zip(CASES["csv"], texts, got):
        path = tmp_path / "k.csv"
        path.write_text(text, encoding="utf-8")
        try:
            expected = {"ok": read_keys(path)["points"][1][0]}
        except KeyFileError as exc:
            expected = {"error": str(exc).replace(str(path), "k.csv")}
        assert js == expected, case
    # whole files: records with a quoted line break, U+2028, U+0085, form feeds, CR line ends
    whole = page.evaluate(
        """(texts) => texts.map((t) => {
             try { return {points: tcbviz.explorer.readKeyFile('k.csv', t).points}; }
             catch (e) { return {error: e.message}; } })""",
        [case["text"] for case in CASES["csv_files"]],
    )
    for case, js in zip(CASES["csv_files"], whole):
        expected = {"points": case["points"]} if "points" in case else {"error": f"k.csv {case['error']}"}
        assert js == expected, case["about"]
    for case in CASES["json"]:
        if "error" not in case:
            continue
        _import(page, "k.json", case["text"])
        assert page.inner_text(".tx-error") == f"tcbviz: error: k.json: {case['error']}", case
    assert problems == []
    ctx.close()


@pytest.mark.parametrize(
    "text",
    [
        "t\n0\n1\n",
        "t,y\n0,0\n1,1\n",
        "t,x,x\n0,0,0\n1,1,1\n",
        "t,time,x\n0,0,0\n1,1,1\n",
        "t;x;y\n0;0;0\n1;1;1\n",
        't,x,y\n0,0,0\n1,"1,5",1\n',
        "t,x,y\n0,0,0\n",
        "",
    ],
)
def test_bad_csv_gets_the_clis_own_line(browser, site, tmp_path, capsys, text):
    """Was a bug: a CSV without coordinates threw a JavaScript TypeError in the page."""
    path = tmp_path / "k.csv"
    path.write_text(text)
    assert main(["plot", str(path), "--out", str(tmp_path / "a.png")]) == 1
    cli = capsys.readouterr().err.strip().replace(str(path), "k.csv")
    ctx, page, problems = open_page(browser, (site / "index.html").as_uri())
    assert not _import(page, "k.csv", text)
    assert page.inner_text(".tx-error") == cli
    assert _keys_drawn(page) == 6
    assert problems == []
    ctx.close()


# -- the view holds the curve ------------------------------------------------------------------

INSIDE = """() => {
  const x = tcbviz.explorer.instances[0], vb = x.svg.viewBox.baseVal, out = [];
  x.curveLayers.forEach((l) => l.segments.forEach((g) => g.samples.forEach((q) => {
    const y = q.p[1] || 0;
    if (q.p[0] < vb.x || q.p[0] > vb.x + vb.width || y < vb.y || y > vb.y + vb.height) out.push(q.p);
  })));
  return out;
}"""


@pytest.mark.parametrize(
    "state",
    [
        {"tension": [0, 0, 0, -1, 0, 0], "ends": "natural"},
        {"times": [0, 0.2, 3, 3.2, 9, 9.1], "show": {"allRules": True}},
    ],
    ids=["slack", "uneven-all-rules"],
)
def test_the_view_fits_the_curve_not_only_the_keys(browser, site, state):
    """Was a bug: overshoot and handles were clipped (the view fitted the keys)."""
    url = (site / "index.html").as_uri() + "#" + urllib.parse.quote(json.dumps(state))
    ctx, page, problems = open_page(browser, url)
    assert page.inner_text(".tx-error") == ""
    main_only = page.evaluate(
        INSIDE.replace("x.curveLayers.forEach", "x.curveLayers.filter((l) => l.layer.main).forEach")
    )
    assert main_only == []
    assert problems == []
    ctx.close()


# -- the directive ------------------------------------------------------------------------------


def test_keys_default_per_key_and_take_the_key_file_spelling(browser, tmp_path):
    """Was a bug: any number of keys but 6 gave an empty explorer; match_speed was ignored."""
    keys = {"points": [[0, 0], [100, 50], [200, 0]], "tension": [0, 0.5, 0], "match_speed": True}
    page_text = f"Keys\n====\n\n.. tcbviz-explorer::\n   :keys: {json.dumps(keys)}\n"
    out = build_site(tmp_path / "keys", {"index.rst": page_text})
    ctx, page, problems = open_page(browser, (out / "index.html").as_uri())
    state = page_state(page)
    assert state["points"] == keys["points"] and state["times"] == [0, 1, 2]
    assert (
        state["tension"] == [0, 0.5, 0] and state["continuity"] == [0, 0, 0] and state["matchSpeed"] is True
    )
    assert _keys_drawn(page) == 3
    assert problems == []
    ctx.close()


@pytest.mark.parametrize(
    ("keys", "message"),
    [
        ('{"pionts": [[0, 0], [1, 1]]}', ":keys:: unknown field 'pionts'"),
        ('{"points": [[0, 0], [1, NaN]]}', ":keys:: not valid JSON: NaN is not a JSON number"),
        (
            '{"points": [[0, 0], [1, 1]], "tension": 5}',
            ":keys: tension=5.0 is outside the valid range [-1, 1]",
        ),
        ('{"points": [[0, 0], [1, 1]], "rule": "nope"}', ":keys: rule must be one of"),
        ("5", ":keys: must be a JSON object with a 'points' field; got a JSON number"),
        ("[1, 2]", ":keys: must be a JSON object with a 'points' field; got a JSON array"),
        ('"abc"', ":keys: must be a JSON object with a 'points' field; got a JSON string"),
        ("abc", ":keys: line 1 column 1: not valid JSON"),
    ],
)
def test_bad_keys_are_a_sphinx_error_with_file_and_line(tmp_path, keys, message):
    """Was a bug: bad keys silently became the default curve, or crashed Sphinx."""
    project = tmp_path / "bad"
    project.mkdir()
    (project / "conf.py").write_text('extensions = ["tcbviz.site.sphinxext"]\nproject = "t"\n')
    (project / "index.rst").write_text(f"Bad\n===\n\nText.\n\n.. tcbviz-explorer::\n   :keys: {keys}\n")
    done = sphinx("-W", "-q", "-b", "html", str(project), str(project / "_build"))
    assert done.returncode != 0
    assert "Traceback" not in done.stderr and "report this" not in done.stderr, done.stderr
    assert f"index.rst:6: ERROR: {message}" in done.stderr, done.stderr


def test_explorer_assets_only_on_pages_with_an_explorer(tmp_path):
    """Was a bug: every page loaded explorer.js and explorer.css."""
    pages = {
        "index.rst": "Home\n====\n\n.. toctree::\n\n   explore\n   plain\n",
        "explore.rst": "Explore\n=======\n\n.. tcbviz-explorer::\n",
        "plain.rst": "Plain\n=====\n\nNo explorer here.\n",
    }
    out = build_site(tmp_path / "assets", pages)
    for name, wanted in (("explore", True), ("plain", False), ("index", False)):
        html = (out / f"{name}.html").read_text()
        assert ("explorer.js" in html) is wanted and ("tcb.js" in html) is wanted, name
        assert ("explorer.css" in html) is wanted, name


# -- arc length in the explorer (issue 17) --------------------------------------------------


def _note_spline():
    from tcbviz import TCBSpline

    return TCBSpline(NOTE_KEYS, ends="duplicate")


def test_beads_sit_at_equal_arc_length_as_python_puts_them(browser, site):
    """Oracle: TCBSpline.time_at_length (tested against mpmath)."""
    import numpy as np

    url = (site / "index.html").as_uri() + "#" + urllib.parse.quote('{"show":{"beads":true}}')
    ctx, page, problems = open_page(browser, url)
    assert page.locator(".tx-bead").count() == 24
    times = page.evaluate("tcbviz.explorer.instances[0].beadTimes")
    spline = _note_spline()
    expected = spline.time_at_length(np.linspace(0, spline.length, 24))
    np.testing.assert_allclose(times, expected, atol=1e-9)
    assert page.inner_text(".tx-length") == f"length {float(f'{spline.length:.6g}')!r}"
    assert problems == []
    ctx.close()


def test_constant_speed_play_follows_the_arc_length(browser, site):
    """With 'constant speed' the dot covers equal lengths in equal times: its curve time is
    Python's time_at_length of the played fraction of the length (on Playwright's clock)."""
    ctx, page, problems = open_page(browser, (site / "index.html").as_uri(), clock=True)
    page.check("input[aria-label='play at constant speed']")
    assert "played at constant speed" in page.inner_text(".tx-length")
    page.click('text="play"')
    page.clock.run_for(1500)
    page.click("text=pause")
    fraction, played = page.evaluate(
        "[tcbviz.explorer.instances[0].playFraction, tcbviz.explorer.instances[0].playTime]"
    )
    spline = _note_spline()
    assert 0.25 <= fraction <= 0.31
    assert abs(played - float(spline.time_at_length(fraction * spline.length))) <= 1e-9
    page.uncheck("input[aria-label='play at constant speed']")
    page.fill("input[aria-label='scrub the time']", "0.5")
    assert page.evaluate("tcbviz.explorer.instances[0].playTime") == 2.5  # the key times' own clock
    assert problems == []
    ctx.close()
