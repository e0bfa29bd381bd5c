"""The standard peer scene, both samplers: MCS/s and attempts/s of the MCS loop
(compilation reported separately), and how cost grows with L at a fixed number of cells.
Rates are per CPU second of the (single-threaded) MCS loop; wall-clock rates are in the JSON.

    python benchmarks/peer_scene.py [--quick] [--json out/bench/peer_scene.json]

Reference (docs/reference-numbers.md, same machine kind): CompuCell3D 4.8.0 ~270 MCS/s at
L = 200 (1.1e7 attempts/s), ~6 MCS/s at L = 1000; Artistoo / BoundaryWalker ~520 and 20.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import numpy as np

from benchmarks.common import machine, peer_scene_xml, place_fixed_block, place_peer_cells, write_json
from cc3dml.parse import parse_xml_string
from cpm.cells import VOLUME
from cpm.simulation import Simulation

WARM = {200: 10, 1000: 2}


def run(L, mcs, sampler, seed=1, fixed_cells=None, warm=None):
    model = parse_xml_string(peer_scene_xml(L, mcs, seed))
    t0 = time.perf_counter()
    sim = Simulation(model, sampler=sampler, seed=seed)
    sim.warm_up()
    compile_s = time.perf_counter() - t0
    if fixed_cells is None:
        n_cells = place_peer_cells(sim, L)
    else:  # the L = 200 cell block, centred in a larger lattice
        n_cells = place_fixed_block(sim, L)
    warm = WARM.get(L, 2) if warm is None else warm
    for _ in range(warm):
        sim.sweep()
    acc0 = sim.stats.accepted
    t, c = time.perf_counter(), time.process_time()
    for _ in range(mcs - warm):
        sim.sweep()
    dt, cpu = time.perf_counter() - t, time.process_time() - c
    n = mcs - warm
    vols = sim.cells.ci[sim.cells.alive_ids(), VOLUME]
    # CPU time of this single-threaded loop: robust when other processes share the machine
    return {"L": L, "sampler": sampler, "cells": n_cells, "mcs": n, "seconds": dt, "cpu_seconds": cpu,
            "mcs_per_s": n / cpu, "wall_mcs_per_s": n / dt,
            "attempts_per_s": n * L * L / cpu, "accepted": sim.stats.accepted - acc0,
            "volume_mean": float(vols.mean()), "volume_sd": float(vols.std()), "compile_or_load_s": compile_s}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="fewer MCS (smoke run)")
    ap.add_argument("--json", default="out/bench/peer_scene.json")
    a = ap.parse_args(argv)
    f = 0.1 if a.quick else 1.0
    rows = []
    for sampler in ("exact", "boundary"):
        rows.append(run(200, int(1000 * f) + 10, sampler))
        rows.append(run(1000, max(int(100 * f), 5) + 2, sampler))
    print(f"{'sampler':9s} {'L':>5s} {'cells':>5s} {'MCS':>5s} {'MCS/s':>9s} {'attempts/s':>11s} "
          f"{'accepted':>9s} {'V mean±sd':>12s} {'load s':>6s}")
    for r in rows:
        print(f"{r['sampler']:9s} {r['L']:5d} {r['cells']:5d} {r['mcs']:5d} {r['mcs_per_s']:9.1f} "
              f"{r['attempts_per_s']:11.3g} {r['accepted']:9d} {r['volume_mean']:6.1f}±{r['volume_sd']:<5.2f}"
              f" {r['compile_or_load_s']:6.2f}")
    # cost versus L with the 100 cells of L = 200 fixed
    growth = []
    for L in (200, 400, 800, 1600):
        for sampler in ("boundary", "exact"):
            if sampler == "exact" and L > 800:
                continue
            n = max(int((200 if sampler == "boundary" else 40) * f), 10)
            growth.append(run(L, n + 2, sampler, fixed_cells=100, warm=2))
    print("\ncost vs lattice size, 100 cells fixed (seconds per MCS):")
    for r in growth:
        print(f"  {r['sampler']:9s} L={r['L']:5d}  {1000 / r['mcs_per_s']:9.3f} ms/MCS  ({r['mcs_per_s']:.1f} MCS/s)")
    write_json(a.json, {"benchmark": "peer_scene", "machine": machine(), "rows": rows, "growth": growth})
    print(f"\nJSON: {a.json}")


if __name__ == "__main__":
    main()
