"""Cost of recording frames (``cpm run --snapshot-every N``) on the standard peer scene
(benchmarks/peer_scene.py's scene, default sampler): MCS/s of the run loop with and without a
frame every N MCS, interleaved runs (best of --reps, so load from other processes on a shared
machine hurts both sides alike), plus the time and size of one frame.

    python benchmarks/frames_cost.py [--quick] [--json out/bench/frames_cost.json]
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

from benchmarks.common import machine, peer_scene_xml, place_peer_cells, write_json
from cc3dml.parse import parse_xml_string
from cpm.io.frames import FrameWriter, Snapshots
from cpm.run import Runner
from cpm.simulation import Simulation


def scene(L, mcs, seed=1):
    sim = Simulation(parse_xml_string(peer_scene_xml(L, mcs, seed)), sampler="boundary", seed=seed)
    sim.warm_up()
    place_peer_cells(sim, L)
    for _ in range(5):
        sim.sweep()
    return sim


def loop(sim, mcs, every, out):
    snap = Snapshots(sim, out, frames_every=every) if every else None
    r = Runner(sim, [], steps=mcs, snapshot_every=every, snapshot=snap)
    t, c = time.perf_counter(), time.process_time()
    r.run()
    return mcs / (time.process_time() - c), mcs / (time.perf_counter() - t)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="fewer MCS (smoke run)")
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--json", default="out/bench/frames_cost.json")
    a = ap.parse_args(argv)
    f = 0.25 if a.quick else 1.0
    tmp = tempfile.mkdtemp(prefix="cpm-frames-cost-")
    rows = []
    try:
        for L, mcs in ((200, int(3000 * f)), (1000, int(300 * f))):
            for every in (100, 10):
                sim = scene(L, mcs)
                best = {0: (0.0, 0.0), every: (0.0, 0.0)}
                for _ in range(a.reps):
                    for e in (0, every):                          # interleaved: same conditions for both
                        out = os.path.join(tmp, f"L{L}_{e}")
                        cpu, wall = loop(sim, mcs, e, out)
                        best[e] = (max(best[e][0], cpu), max(best[e][1], wall))
                w = FrameWriter(sim, os.path.join(tmp, "one"))
                t = time.perf_counter()
                name = w(sim.mcs)
                one = time.perf_counter() - t
                size = os.path.getsize(os.path.join(tmp, "one", "frames", name))
                cost = 1 - best[every][0] / best[0][0]
                rows.append({"L": L, "every": every, "mcs": mcs, "mcs_per_s_without": best[0][0],
                             "mcs_per_s_with": best[every][0], "wall_mcs_per_s_without": best[0][1],
                             "wall_mcs_per_s_with": best[every][1], "cost_fraction": cost,
                             "frame_seconds": one, "frame_bytes": size, "cells": len(sim.cells)})
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"{'L':>5s} {'N':>4s} {'MCS':>5s} {'MCS/s without':>13s} {'MCS/s with':>10s} {'cost':>7s} "
          f"{'ms/frame':>8s} {'kB/frame':>8s}")
    for r in rows:
        print(f"{r['L']:5d} {r['every']:4d} {r['mcs']:5d} {r['mcs_per_s_without']:13.1f} {r['mcs_per_s_with']:10.1f} "
              f"{100 * r['cost_fraction']:6.1f}% {1000 * r['frame_seconds']:8.2f} {r['frame_bytes'] / 1e3:8.1f}")
    print("(MCS/s per CPU second of the run loop, best of", a.reps, "interleaved runs; cost = 1 - with/without)")
    write_json(a.json, {"benchmark": "frames_cost", "machine": machine(), "rows": rows})
    print(f"JSON: {a.json}")


if __name__ == "__main__":
    main()
