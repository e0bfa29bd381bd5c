"""Shared benchmark helpers: scene builders, timing, JSON output."""
from __future__ import annotations

import json
import os
import platform
import time

import numpy as np

# Benchmarks time the kernel specialised to their terms, never the generic first-run kernel
# (cpm/kernels/generic.py); CPM_KERNEL=generic measures that one instead.
os.environ.setdefault("CPM_KERNEL", "specialised")


def peer_scene_xml(L: int, steps: int, seed: int = 1) -> str:
    """The standard peer scene (docs/reference-numbers.md): L×L periodic, 10×10 cells filling the
    middle quarter, Volume λ 2 target 100, Contact 16, NeighborOrder 2, T 10."""
    return f"""<CompuCell3D>
 <Potts><Dimensions x="{L}" y="{L}" z="1"/><Steps>{steps}</Steps><Temperature>10</Temperature>
  <NeighborOrder>2</NeighborOrder><Boundary_x>Periodic</Boundary_x><Boundary_y>Periodic</Boundary_y>
  <RandomSeed>{seed}</RandomSeed></Potts>
 <Plugin Name="CellType"><CellType TypeId="0" TypeName="Medium"/><CellType TypeId="1" TypeName="Cell"/></Plugin>
 <Plugin Name="Volume"><TargetVolume>100</TargetVolume><LambdaVolume>2</LambdaVolume></Plugin>
 <Plugin Name="Contact"><Energy Type1="Medium" Type2="Medium">0</Energy>
  <Energy Type1="Cell" Type2="Cell">16</Energy><Energy Type1="Cell" Type2="Medium">16</Energy>
  <NeighborOrder>2</NeighborOrder></Plugin>
</CompuCell3D>"""


def place_peer_cells(sim, L: int) -> int:
    """10×10 square cells tiling the centred L/2 × L/2 square."""
    lo, n = L // 4, (L // 2) // 10
    for i in range(n):
        for j in range(n):
            cid = sim.create_cell(1)
            x0, y0 = lo + 10 * i, lo + 10 * j
            sim.set_pixels(sim.lattice.box_indices(x0, x0 + 9, y0, y0 + 9, 0, 0), cid)
    return n * n


def place_fixed_block(sim, L: int) -> int:
    """The 100 cells of the L = 200 peer scene (a 10×10 block of 10×10 px cells) centred in an
    L×L lattice: the same cells whatever the lattice size."""
    lo = L // 2 - 50
    for i in range(10):
        for j in range(10):
            cid = sim.create_cell(1)
            x0, y0 = lo + 10 * i, lo + 10 * j
            sim.set_pixels(sim.lattice.box_indices(x0, x0 + 9, y0, y0 + 9, 0, 0), cid)
    return 100


def machine() -> dict:
    return {"python": platform.python_version(), "machine": platform.machine(),
            "processor": platform.processor(), "cpus": os.cpu_count()}


def write_json(path: str, data: dict) -> None:
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w") as f:
        json.dump(data, f, indent=2)
