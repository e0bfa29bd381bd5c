"""Size and responsiveness of ``cpm view`` pages for large runs: a 400x400 run of 500 frames and
a 100^3 run of 50 frames (peer-scene dynamics: Volume + Contact, T 10, the default sampler; a
frame every 2 MCS in 2D, every MCS in 3D), recorded as ``cpm run --snapshot-every`` records them.
Measured in headless Chromium (cpm/viewer/headless.py): HTML size, encoding seconds, time to the
first drawn frame (from navigation start), milliseconds per step forward (decode + draw, timed in
the page), and a seek to the middle of the run (decodes forward from the previous key frame).

    python benchmarks/viewer_size.py [--quick] [--json out/bench/viewer_size.json]
"""
from __future__ import annotations

import argparse
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from benchmarks.common import machine, peer_scene_xml, write_json
from cc3dml.parse import parse_xml_string
from cpm.io.frames import FrameWriter
from cpm.simulation import Simulation
from cpm.viewer import write_html
from cpm.viewer.headless import Browser, find_chromium


def scene_3d(L, seed=1):
    xml = f"""<CompuCell3D>
 <Potts><Dimensions x="{L}" y="{L}" z="{L}"/><Steps>1</Steps><Temperature>10</Temperature>
  <NeighborOrder>1</NeighborOrder><RandomSeed>{seed}</RandomSeed></Potts>
 <Plugin Name="CellType"><CellType TypeId="0" TypeName="Medium"/><CellType TypeId="1" TypeName="A"/>
  <CellType TypeId="2" TypeName="B"/></Plugin>
 <Plugin Name="Volume"><TargetVolume>1000</TargetVolume><LambdaVolume>2</LambdaVolume></Plugin>
 <Plugin Name="Contact"><Energy Type1="Medium" Type2="Medium">0</Energy><Energy Type1="A" Type2="A">8</Energy>
  <Energy Type1="B" Type2="B">8</Energy><Energy Type1="A" Type2="B">16</Energy>
  <Energy Type1="A" Type2="Medium">16</Energy><Energy Type1="B" Type2="Medium">16</Energy>
  <NeighborOrder>1</NeighborOrder></Plugin>
</CompuCell3D>"""
    sim = Simulation(parse_xml_string(xml), sampler="boundary", seed=seed)
    sim.warm_up()
    lo, w = L // 4, 10
    n = (L // 2) // w
    for i in range(n):
        for j in range(n):
            for k in range(n):
                cid = sim.create_cell(1 + (i + j + k) % 2)
                x0, y0, z0 = lo + w * i, lo + w * j, lo + w * k
                sim.set_pixels(sim.lattice.box_indices(x0, x0 + w - 1, y0, y0 + w - 1, z0, z0 + w - 1), cid)
    return sim


def scene_2d(L, seed=1):
    sim = Simulation(parse_xml_string(peer_scene_xml(L, 1, seed)), sampler="boundary", seed=seed)
    sim.warm_up()
    lo, n = L // 4, (L // 2) // 10
    for i in range(n):
        for j in range(n):
            cid = sim.create_cell(1)
            x0, y0 = lo + 10 * i, lo + 10 * j
            sim.set_pixels(sim.lattice.box_indices(x0, x0 + 9, y0, y0 + 9, 0, 0), cid)
    return sim


def record(sim, out, frames, every):
    w = FrameWriter(sim, out)
    t = time.perf_counter()
    for f in range(frames):
        sim.sweeps(every)
        w((f + 1) * every)
    w.close()
    return time.perf_counter() - t


def measure(browser, html, n_frames, steps=20):
    """(first frame ms, ms per forward step, ms of a seek, console errors), timed inside the page
    (performance.now around cpmView.setFrame: decoding and drawing, no driver round trips)."""
    page = browser.open(Path(html).resolve().as_uri())
    page.wait_for("document.body && document.body.dataset.firstFrameMs", timeout=300)
    first = float(page.eval("document.body.dataset.firstFrameMs"))
    steps = min(steps, n_frames - 1)
    mid = min(n_frames - 1, (n_frames // 2) // 25 * 25 + 12)   # 12 frames after a key frame (every 25)
    step_ms, seek_ms = page.eval(f"""(async () => {{
        let t = performance.now();
        for (let i = 1; i <= {steps}; i++) await cpmView.setFrame(i);
        const step = (performance.now() - t) / {steps};
        t = performance.now();
        await cpmView.setFrame({mid});
        return [step, performance.now() - t]; }})()""", await_promise=True, timeout=300)
    assert page.eval("document.body.dataset.frame") == str(mid)
    return first, step_ms, seek_ms, list(page.console_errors)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="a tenth of the frames (smoke run)")
    ap.add_argument("--json", default="out/bench/viewer_size.json")
    a = ap.parse_args(argv)
    if find_chromium() is None:
        sys.exit("needs a chromium executable (apt-get install -y chromium)")
    cases = [("2D 400x400", lambda: scene_2d(400), 500, 2), ("3D 100^3", lambda: scene_3d(100), 50, 1)]
    if a.quick:
        cases = [(n, s, max(f // 10, 5), e) for n, s, f, e in cases]
    tmp = tempfile.mkdtemp(prefix="cpm-viewer-size-")
    rows = []
    try:
        with Browser() as browser:
            for name, make, n_frames, every in cases:
                sim = make()
                run = os.path.join(tmp, name.split()[0])
                rec_s = record(sim, run, n_frames, every)
                frames_bytes = sum(os.path.getsize(os.path.join(run, "frames", f))
                                   for f in os.listdir(os.path.join(run, "frames")))
                html = os.path.join(run, "view.html")
                t = time.perf_counter()
                write_html(run, html)
                enc_s = time.perf_counter() - t
                first, step_ms, seek_ms, errors = measure(browser, html, n_frames)
                rows.append({"case": name, "dims": list(sim.lattice.dims), "frames": n_frames, "cells": len(sim.cells),
                             "record_seconds": rec_s, "frames_bytes": frames_bytes,
                             "html_bytes": os.path.getsize(html), "encode_seconds": enc_s,
                             "first_frame_ms": first, "step_ms": step_ms, "seek_ms": seek_ms,
                             "console_errors": errors})
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"{'case':12s} {'frames':>6s} {'cells':>5s} {'frames MB':>9s} {'HTML MB':>8s} {'encode s':>8s} "
          f"{'first frame ms':>14s} {'step ms':>8s} {'seek ms':>8s}")
    for r in rows:
        print(f"{r['case']:12s} {r['frames']:6d} {r['cells']:5d} {r['frames_bytes'] / 1e6:9.2f} "
              f"{r['html_bytes'] / 1e6:8.2f} {r['encode_seconds']:8.2f} {r['first_frame_ms']:14.0f} "
              f"{r['step_ms']:8.1f} {r['seek_ms']:8.1f}" + ("  ERRORS" if r["console_errors"] else ""))
    print("(headless Chromium; first frame: from navigation start to the first frame drawn; step: decode and "
          "draw the next frame; seek: to 12 frames after a key frame; timed in the page)")
    write_json(a.json, {"benchmark": "viewer_size", "machine": machine(), "rows": rows})
    print(f"JSON: {a.json}")


if __name__ == "__main__":
    main()
