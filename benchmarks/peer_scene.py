"""The standard peer scene, both samplers: MCS/s and attempts/s of the MCS loop
(compilation reported separately), and how cost grows with L at a fixed number of cells.
Rates are per CPU second of the (single-threaded) MCS loop; wall-clock rates are in the JSON.

    python benchmarks/peer_scene.py [--quick] [--json out/bench/peer_scene.json]
    python benchmarks/peer_scene.py --3d [--quick] [--json docs/data/peer_scene_3d.json]

``--3d``: the 3D peer scene (L^3 periodic, 5x5x5 cells filling the middle eighth: 1,000 cells at
L = 100; Volume lambda 2 target 125, Contact 16/16, NeighborOrder 3 = 26 neighbours for copies
and contact, T 10): MCS/s of both samplers at L = 100 and 200, the peak resident memory of
each run (each in its own process: getrusage's ru_maxrss), and cost versus L with the 1,000
cells of L = 100 fixed.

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


def peer_scene_3d_xml(L: int, steps: int, seed: int = 1) -> str:
    """The 3D peer scene's model (cells are placed by ``place_3d_cells``)."""
    return f"""<CompuCell3D>
 <Potts><Dimensions x="{L}" y="{L}" z="{L}"/><Steps>{steps}</Steps><Temperature>10</Temperature>
  <NeighborOrder>3</NeighborOrder><Boundary_x>Periodic</Boundary_x><Boundary_y>Periodic</Boundary_y>
  <Boundary_z>Periodic</Boundary_z><RandomSeed>{seed}</RandomSeed></Potts>
 <Plugin Name="CellType"><CellType TypeId="0" TypeName="Medium"/><CellType TypeId="1" TypeName="Cell"/></Plugin>
 <Plugin Name="Volume"><TargetVolume>125</TargetVolume><LambdaVolume>2</LambdaVolume></Plugin>
 <Plugin Name="Contact"><Energy Type1="Medium" Type2="Medium">0</Energy>
  <Energy Type1="Cell" Type2="Cell">16</Energy><Energy Type1="Cell" Type2="Medium">16</Energy>
  <NeighborOrder>3</NeighborOrder></Plugin>
</CompuCell3D>"""


def place_3d_cells(sim, L: int, block: int | None = None) -> int:
    """5x5x5 cells tiling the centred cube of side ``block`` (default L/2: the middle eighth)."""
    side = L // 2 if block is None else block
    n, lo = side // 5, L // 2 - side // 2
    for i in range(n):
        for j in range(n):
            for k in range(n):
                cid = sim.create_cell(1)
                x0, y0, z0 = lo + 5 * i, lo + 5 * j, lo + 5 * k
                sim.set_pixels(sim.lattice.box_indices(x0, x0 + 4, y0, y0 + 4, z0, z0 + 4), cid)
    return n ** 3


def run_3d(L, mcs, sampler, block=None, warm=2, seed=1):
    """One 3D run in this process: rates per CPU second, peak resident memory, pair-set bytes."""
    import resource
    model = parse_xml_string(peer_scene_3d_xml(L, mcs, seed))
    t0 = time.perf_counter()
    sim = Simulation(model, sampler=sampler, seed=seed)
    sim.warm_up()
    compile_s = time.perf_counter() - t0
    n_cells = place_3d_cells(sim, L, block)
    for _ in range(warm):
        sim.sweep()
    acc0 = sim.stats.accepted
    t, c = time.perf_counter(), time.process_time()
    for _ in range(mcs - warm):
        sim.sweep()
    dt, cpu = time.perf_counter() - t, time.process_time() - c
    n = mcs - warm
    vols = sim.cells.ci[sim.cells.alive_ids(), VOLUME]
    return {"L": L, "sampler": sampler, "cells": n_cells, "mcs": n, "seconds": dt, "cpu_seconds": cpu,
            "mcs_per_s": n / cpu, "wall_mcs_per_s": n / dt, "attempts_per_s": n * L ** 3 / cpu,
            "accepted": sim.stats.accepted - acc0, "volume_mean": float(vols.mean()),
            "volume_sd": float(vols.std()), "compile_or_load_s": compile_s,
            "pair_set_bytes": int(sim._bnd.nbytes()), "active_pairs": int(sim._bnd.count[0]),
            "boundary_sites": int(sim._bnd.count[3]),
            "peak_rss_bytes": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024}


def _in_subprocess(L, mcs, sampler, block=None) -> dict:
    """``run_3d`` in a fresh process, so that its peak resident memory is its own."""
    import json
    import subprocess
    cmd = [sys.executable, str(Path(__file__).resolve()), "--one-3d", json.dumps([L, mcs, sampler, block])]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def main_3d(a) -> None:
    f = 0.25 if a.quick else 1.0
    mib = 1024 ** 2
    rows = []
    for L, n_b, n_e in ((100, 30, 8), (200, 12, 3)):
        for sampler, n in (("boundary", n_b), ("exact", n_e)):
            rows.append(_in_subprocess(L, max(int(n * f), 1) + 2, sampler))
    print(f"{'sampler':9s} {'L':>4s} {'cells':>5s} {'MCS':>4s} {'MCS/s':>8s} {'attempts/s':>11s} {'accepted':>9s} "
          f"{'V mean±sd':>12s} {'peak RSS':>9s} {'pair set':>9s}")
    for r in rows:
        print(f"{r['sampler']:9s} {r['L']:4d} {r['cells']:5d} {r['mcs']:4d} {r['mcs_per_s']:8.2f} "
              f"{r['attempts_per_s']:11.3g} {r['accepted']:9d} {r['volume_mean']:6.1f}±{r['volume_sd']:<5.2f} "
              f"{r['peak_rss_bytes'] / mib:7.0f} M {r['pair_set_bytes'] / mib:7.1f} M")
    growth = []                                # the 1,000 cells of L = 100 in larger lattices
    for L in (100, 200, 300):
        for sampler in ("boundary", "exact"):
            if sampler == "exact" and L > 200:
                continue
            n = max(int((20 if sampler == "boundary" else 3) * f), 1)
            growth.append(_in_subprocess(L, n + 2, sampler, block=50))
    print("\ncost vs lattice size, 1,000 cells fixed (seconds per MCS, peak RSS):")
    for r in growth:
        print(f"  {r['sampler']:9s} L={r['L']:4d}  {1 / r['mcs_per_s']:8.3f} s/MCS  ({r['mcs_per_s']:.2f} MCS/s)  "
              f"{r['peak_rss_bytes'] / mib:6.0f} MiB  pair set {r['pair_set_bytes'] / mib:.1f} MiB")
    write_json(a.json, {"benchmark": "peer_scene_3d", "machine": machine(), "rows": rows, "growth": growth})
    print(f"\nJSON: {a.json}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="fewer MCS (smoke run)")
    ap.add_argument("--3d", dest="three_d", action="store_true", help="the 3D peer scene")
    ap.add_argument("--one-3d", help=argparse.SUPPRESS)        # internal: one 3D run, JSON on stdout
    ap.add_argument("--json", default=None)
    a = ap.parse_args(argv)
    if a.one_3d:
        import json
        print(json.dumps(run_3d(*json.loads(a.one_3d))))
        return
    if a.three_d:
        a.json = a.json or "out/bench/peer_scene_3d.json"
        main_3d(a)
        return
    a.json = a.json or "out/bench/peer_scene.json"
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
