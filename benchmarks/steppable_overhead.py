"""What calling Python steppables costs: MCS/s of the peer scene with per-cell Volume
(targets set once) without steppables, and with a steppable run every MCS that touches
every cell: reading id, type, volume and targetVolume; writing targetVolume and
lambdaVolume; reading the centre of mass with no CenterOfMass tracker compiled in (the
lattice fallback); both samplers.  Prints a table and writes JSON ("Python ms/MCS" is
the loop time outside the sweeps, per MCS).

    python benchmarks/steppable_overhead.py [--quick] [--json out/bench/steppable_overhead.json]

The steppables run through the same schedule as ``cpm run`` (cpm.run.Runner) and the
compatibility layer's cell views (steppables.cells); the kernels are the same in every
variant (the per-cell parameters are runtime arrays: no recompilation).
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from benchmarks.common import machine, peer_scene_xml, place_peer_cells, write_json
from cc3dml.parse import parse_xml_string
from cpm.simulation import Simulation
from steppables import SteppableBasePy, run_steppables


def scene_xml(L, steps, seed):
    # the peer scene with per-cell Volume (no TargetVolume/LambdaVolume: cell.targetVolume is used)
    xml = peer_scene_xml(L, steps, seed)
    return xml.replace("<TargetVolume>100</TargetVolume><LambdaVolume>2</LambdaVolume>", "")


class SetTargets(SteppableBasePy):
    """start(): every cell's targetVolume 100, lambdaVolume 2 (the peer scene's values)."""

    def start(self):
        for c in self.cell_list:
            c.targetVolume = 100.0
            c.lambdaVolume = 2.0


class TouchEveryCell(SteppableBasePy):
    """Every MCS: read each cell's volume, write its targetVolume and lambdaVolume."""

    def step(self, mcs):
        for c in self.cell_list:
            v = c.volume
            c.targetVolume = 100.0 + (0.5 if v < 100 else -0.5)
            c.lambdaVolume = 2.0


class ReadEveryCell(SteppableBasePy):
    """Every MCS: read each cell's id, type, volume and targetVolume."""

    def step(self, mcs):
        s = 0.0
        for c in self.cell_list:
            s += c.id + c.type + c.volume + c.targetVolume
        self.total = s


class ReadCOM(SteppableBasePy):
    """Every MCS: read each cell's centre of mass.  The scene has no CenterOfMass tracker, so
    this is the lattice fallback (one pass over the lattice per MCS, then cached)."""

    def step(self, mcs):
        s = 0.0
        for c in self.cell_list:
            s += c.xCOM + c.yCOM
        self.total = s


VARIANTS = {
    "no steppable": [],
    "read every cell": [ReadEveryCell],
    "write every cell": [TouchEveryCell],
    "COM, no tracker": [ReadCOM],
}


def run_variant(L, mcs, sampler, variant, seed=1, warm=5):
    sim = Simulation(parse_xml_string(scene_xml(L, mcs, seed)), sampler=sampler, seed=seed)
    sim.warm_up()
    n_cells = place_peer_cells(sim, L)
    K = sim.K
    run_steppables(sim, [SetTargets(frequency=1)] + [cls(frequency=1) for cls in VARIANTS[variant]], steps=warm)
    t0 = time.perf_counter()
    sw0 = sim.sweep_seconds
    r = run_steppables(sim, [cls(frequency=1) for cls in VARIANTS[variant]], steps=mcs)
    wall = time.perf_counter() - t0
    assert sim.K is K, "a steppable caused a new kernel"
    sweep = sim.sweep_seconds - sw0
    return {"L": L, "sampler": sampler, "variant": variant, "cells": n_cells, "mcs": r.mcs,
            "seconds": wall, "mcs_per_second": r.mcs / wall, "sweep_seconds": sweep,
            "steppable_ms_per_mcs": 1e3 * (wall - sweep) / r.mcs,
            "us_per_cell_per_mcs": 1e6 * (wall - sweep) / r.mcs / n_cells}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer MCS (a smoke run)")
    ap.add_argument("--json", default="out/bench/steppable_overhead.json")
    ap.add_argument("--sizes", default="200,400", help="lattice sizes L (cells: (L/20)^2)")
    args = ap.parse_args(argv)
    mcs = 40 if args.quick else 300
    rows = []
    for L in [int(x) for x in args.sizes.split(",")]:
        for sampler in ("boundary", "exact"):
            for variant in VARIANTS:
                rows.append(run_variant(L, mcs if L <= 200 else mcs // 3, sampler, variant))
    base = {(r["L"], r["sampler"]): r["mcs_per_second"] for r in rows if r["variant"] == "no steppable"}
    print(f"{'L':>5} {'cells':>6} {'sampler':>9} {'variant':>17} {'MCS/s':>9} {'vs none':>8} "
          f"{'Python ms/MCS':>14} {'us/cell':>8}")
    for r in rows:
        rel = r["mcs_per_second"] / base[(r["L"], r["sampler"])]
        r["relative_to_no_steppable"] = rel
        print(f"{r['L']:>5} {r['cells']:>6} {r['sampler']:>9} {r['variant']:>17} {r['mcs_per_second']:9.1f} "
              f"{rel:8.2f} {r['steppable_ms_per_mcs']:14.3f} {r['us_per_cell_per_mcs']:8.2f}")
    write_json(args.json, {"benchmark": "steppable_overhead", "machine": machine(), "quick": args.quick,
                           "rows": rows})
    print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
