"""The HTML player in headless Chromium (Debian's ``chromium`` package; skipped when missing):
it draws the first frame, steps to the last one, and at every frame the page's decoded cell ids
(``cpmView.digests()``), the cell types read back from the canvas pixels (``readTypes()``) and the
shown field's float32 bits equal the recorded frame; no console errors.
The 3D run is checked the same way on one slice of each axis."""
import re

import numpy as np
import pytest

from cpm.io.frames import RunFrames
from cpm.viewer import write_html
from cpm.viewer.headless import Browser, find_chromium
from cpm.viewer.render import slice_of
from tests.viewer.conftest import cpm, fnv

pytestmark = pytest.mark.skipif(find_chromium() is None,
                                reason="headless Chromium not installed (apt-get install -y chromium)")


def slice_digest(a, axis, k):
    s = slice_of(a, axis, k)                  # (W, H): u fastest in the page's order
    return fnv(np.ravel(s, order="F").astype(np.uint32))


def float_digest(a, axis, k):
    s = np.ravel(slice_of(a, axis, k), order="F").astype("<f4")
    return fnv(s.view("<u4"))


def drawn(page):
    return page.eval("JSON.stringify({f: +document.body.dataset.frame, mcs: +document.body.dataset.mcs, "
                     "id: cpmView.digests().id, fld: cpmView.digests().field, "
                     "errors: +document.body.dataset.errors, types: cpmView.readTypes()})")


def check(page, fr, axis, k, with_field):
    import json
    d = json.loads(drawn(page))
    assert d["mcs"] == fr.mcs
    assert d["id"] == slice_digest(fr.cell_id, axis, k), "decoded cell ids differ from the recorded frame"
    if with_field:
        assert d["fld"] == float_digest(fr.fields["F"], axis, k), "decoded field differs from the recorded one"
    else:   # canvas pixels (no field drawn): each site's colour is its recorded type's colour
        assert d["types"]["unknown"] == 0
        assert d["types"]["digest"] == slice_digest(fr.type_field(), axis, k)
    assert d["errors"] == 0
    return d


@pytest.fixture(scope="module")
def browser():
    with Browser() as b:
        yield b


def play_through(browser, html, rf, axis, k, hash_):
    page = browser.open(f"{html.as_uri()}#{hash_}")
    page.wait_for("document.body && document.body.dataset.frame === '0'", timeout=30)
    with_field = "field=F" in hash_
    check(page, rf.load(0), axis, k, with_field)
    for i in range(1, len(rf)):
        page.eval("document.getElementById('next').click()")
        page.wait_for(f"document.body.dataset.frame === '{i}'", timeout=30)
        check(page, rf.load(i), axis, k, with_field)
    page.eval("document.getElementById('next').click()")          # past the last: stays there
    page.b.pump(0.2)
    assert page.eval("document.body.dataset.frame") == str(len(rf) - 1)
    assert page.console_errors == []
    return page


def test_player_draws_each_recorded_2d_frame(run2d, browser, tmp_path):
    html = tmp_path / "view.html"
    write_html(str(run2d.out), str(html))
    text = html.read_text()
    assert not re.search(r"""(src|href)\s*=\s*["'](?!#)""", text) and "http://" not in text \
        and "https://" not in text                                 # self-contained: nothing to fetch
    rf = RunFrames(str(run2d.out))
    page = play_through(browser, html, rf, "z", 0, "color=type")
    assert float(page.eval("document.body.dataset.firstFrameMs")) > 0
    # the last frame drawn is the simulation's final state
    assert page.eval("cpmView.digests().id") == slice_digest(run2d.final_ids, "z", 0)
    # the chemical field heatmap decodes the recorded float32 values exactly
    play_through(browser, html, rf, "z", 0, "color=type&field=F&fieldmode=only")


def test_player_slices_of_a_3d_run(run3d, browser, tmp_path):
    html = tmp_path / "view3d.html"
    p = cpm("view", run3d.out, "--out", html)                     # through the command
    assert p.returncode == 0, p.stderr
    rf = RunFrames(str(run3d.out))
    for axis, k in (("z", 5), ("y", 3), ("x", 9)):
        play_through(browser, html, rf, axis, k, f"color=type&axis={axis}&slice={k}")
    page = play_through(browser, html, rf, "y", 7, "color=volume&field=F&axis=y&slice=7")
    # hover names the cell under the pointer
    fr = rf.load(len(rf) - 1)
    d = page.eval("(() => { const c = document.getElementById('lattice'), r = c.getBoundingClientRect();"
                  " const W = +document.body.dataset.w, H = +document.body.dataset.h;"
                  " c.dispatchEvent(new MouseEvent('mousemove', {clientX: r.left + (4.5 / W) * r.width,"
                  " clientY: r.top + (1 - 4.5 / H) * r.height})); return document.getElementById('tip').textContent; })()")
    cid = int(fr.cell_id[4, 7, 4])
    assert f"site (4, 7, 4)" in d
    assert (f"cell {cid}" in d) if cid else ("Medium" in d)

