"""Peak resident memory of a large 3D run with the boundary sampler (issue 19 item 2): a 256^3
periodic lattice, 26-neighbour copies (NeighborOrder 3), 2,000 cells of 10^3 packed in a centred
block, Volume + Contact, T 10.  Prints the peak resident set (getrusage ru_maxrss of this
process, which holds nothing else), the pair set's bytes and the memory estimate of
``cpm validate``, and writes JSON.

    python benchmarks/memory_3d.py [--L 256] [--cells 2000] [--mcs 5] [--json docs/data/memory_3d.json]
"""
from __future__ import annotations

import argparse
import resource
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from benchmarks.common import machine, write_json
from cc3dml.parse import parse_xml_string
from cpm.model.memory import estimate
from cpm.simulation import Simulation

MiB = 1024 ** 2


def model_xml(L: int, steps: int) -> str:
    return f"""<CompuCell3D>
 <Potts><Dimensions x="{L}" y="{L}" z="{L}"/><Steps>{steps}</Steps><Temperature>10</Temperature>
  <NeighborOrder>3</NeighborOrder><Boundary_x>Periodic</Boundary_x><Boundary_y>Periodic</Boundary_y>
  <Boundary_z>Periodic</Boundary_z><RandomSeed>1</RandomSeed></Potts>
 <Plugin Name="CellType"><CellType TypeId="0" TypeName="Medium"/><CellType TypeId="1" TypeName="Cell"/></Plugin>
 <Plugin Name="Volume"><TargetVolume>1000</TargetVolume><LambdaVolume>2</LambdaVolume></Plugin>
 <Plugin Name="Contact"><Energy Type1="Medium" Type2="Medium">0</Energy>
  <Energy Type1="Cell" Type2="Cell">16</Energy><Energy Type1="Cell" Type2="Medium">16</Energy>
  <NeighborOrder>3</NeighborOrder></Plugin>
</CompuCell3D>"""


def rss() -> int:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--L", type=int, default=256)
    ap.add_argument("--cells", type=int, default=2000)
    ap.add_argument("--mcs", type=int, default=5)
    ap.add_argument("--json", default="out/bench/memory_3d.json")
    a = ap.parse_args(argv)
    L, w = a.L, 10
    model = parse_xml_string(model_xml(L, a.mcs))
    est = estimate(model)
    sim = Simulation(model, sampler="boundary", seed=1)
    sim.warm_up()
    after_build = rss()
    per = 1
    while per ** 3 < a.cells:
        per += 1
    lo = L // 2 - per * w // 2
    placed = 0
    for i in range(per):                       # a block of per^3 slots of 10^3, the first `cells` filled
        for j in range(per):
            for k in range(per):
                if placed == a.cells:
                    break
                cid = sim.create_cell(1)
                x0, y0, z0 = lo + w * i, lo + w * j, lo + w * k
                sim.set_pixels(sim.lattice.box_indices(x0, x0 + w - 1, y0, y0 + w - 1, z0, z0 + w - 1), cid)
                placed += 1
    after_cells = rss()
    pairs_cells = sim._bnd.nbytes()
    t = time.process_time()
    for _ in range(a.mcs):
        sim.sweep()
    cpu = time.process_time() - t
    ps = sim._bnd
    out = {"benchmark": "memory_3d", "machine": machine(), "L": L, "cells": placed, "cell_side": w,
           "neighbours": len(sim.copy_offsets), "mcs": a.mcs, "cpu_seconds_per_mcs": cpu / max(a.mcs, 1),
           "peak_rss_bytes": rss(), "rss_after_build_bytes": after_build, "rss_after_cells_bytes": after_cells,
           "pair_set_bytes": int(ps.nbytes()), "pair_set_bytes_after_cells": int(pairs_cells),
           "active_pairs": int(ps.count[0]), "boundary_sites": int(ps.count[3]),
           "field_bytes": int(sim.lattice.field.nbytes),
           "dense_layout_bytes": 2 * sim.lattice.n_sites * len(sim.copy_offsets) * 4,
           "estimate_boundary_bytes": est.total("boundary"), "estimate": est.describe()}
    print(f"{L}^3 periodic, {len(sim.copy_offsets)} neighbours, {placed} cells of {w}^3, {a.mcs} MCS "
          f"({out['cpu_seconds_per_mcs']:.2f} CPU s/MCS)")
    print(f"  peak resident memory      {out['peak_rss_bytes'] / MiB:8.0f} MiB "
          f"(after build {after_build / MiB:.0f}, after placing cells {after_cells / MiB:.0f})")
    print(f"  pair set                  {out['pair_set_bytes'] / MiB:8.1f} MiB "
          f"({out['boundary_sites']} boundary sites, {out['active_pairs']} active pairs)")
    print(f"  former dense layout       {out['dense_layout_bytes'] / MiB:8.0f} MiB")
    print(f"  cpm validate's estimate   {est.describe()}")
    write_json(a.json, out)
    print(f"JSON: {a.json}")


if __name__ == "__main__":
    main()
