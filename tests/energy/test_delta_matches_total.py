"""For every term and mode: the kernel's ΔE equals E(after) − E(before), with E recomputed
from the lattice alone, on random small lattices in 2D and 3D, NoFlux and periodic."""
import zlib

import numpy as np
import pytest

from cpm.simulation import Simulation
from tests.helpers import contact, contact_compartment, contact_internal, fill_random_cells, make_model, surface, volume

GEOMS = [((14, 13, 1), ("NoFlux", "NoFlux", "NoFlux")),
         ((14, 13, 1), ("Periodic", "Periodic", "NoFlux")),
         ((7, 8, 6), ("NoFlux", "NoFlux", "NoFlux")),
         ((7, 8, 6), ("Periodic", "NoFlux", "Periodic"))]

CASES = {
    "volume-global": lambda: [volume("global")],
    "volume-by_type": lambda: [volume("by_type", by_type={1: (-12.0, 2.0), 2: (30.0, 0.7)})],
    "volume-by_cell": lambda: [volume("by_cell")],
    "surface-global": lambda: [surface("global")],
    "surface-by_type": lambda: [surface("by_type", by_type={1: (10.0, 1.0), 2: (-25.0, 0.3)}, scale=0.8)],
    "surface-by_cell-NO2": lambda: [surface("by_cell", neighbor_order=2)],
    "contact-NO1": lambda: [contact(neighbor_order=1)],
    "contact-NO3-weighted": lambda: [contact(neighbor_order=3, weight=True)],
    "all": lambda: [volume("by_cell"), surface("global"), contact(neighbor_order=2)],
    "contact+internal-NO2": lambda: [contact(neighbor_order=2), contact_internal(neighbor_order=2)],
    "internal-NO3-weighted": lambda: [contact_internal(neighbor_order=3, weight=True)],
    "compartment-NO2": lambda: [contact_compartment(neighbor_order=2)],
}
CLUSTERED = {"all", "contact+internal-NO2", "internal-NO3-weighted", "compartment-NO2"}   # cells pair up in clusters


def _check(sim, rs, n=150):
    nx, ny, nz = sim.lattice.dims
    field = sim.lattice.field
    offs = sim.copy_offsets
    done = 0
    while done < n:
        src = int(rs.randint(sim.lattice.n_sites))
        x, y, z = (int(v) for v in sim.lattice.coords(src))
        dx, dy, dz = offs[rs.randint(len(offs))]
        q = []
        for c, d, N, per in ((x, dx, nx, sim.lattice.periodic_arr[0]), (y, dy, ny, sim.lattice.periodic_arr[1]),
                             (z, dz, nz, sim.lattice.periodic_arr[2])):
            c2 = c + d
            if per:
                c2 %= N
            elif not 0 <= c2 < N:
                break
            q.append(c2)
        if len(q) < 3:
            continue
        tgt = int(sim.lattice.index(*q))
        new, old = int(field[src]), int(field[tgt])
        if new == old:
            continue
        before = sim.energy_terms()
        dE, per_term = sim.delta_energy(tgt, new)
        sim.set_pixels([tgt], new)
        after = sim.energy_terms()
        for i, tk in enumerate(sim.term_kernels):
            expect = after[tk.name] - before[tk.name]
            scale = max(1.0, abs(before[tk.name]), abs(after[tk.name]))
            # float32 per-cell volume: a few ulps of float32 on the operands
            tol = 1e-5 * scale if tk.delta == "delta_by_cell" else 1e-9 * scale
            assert per_term[i] == pytest.approx(expect, abs=tol), (tk.name, tgt, new, old)
        assert dE == pytest.approx(sum(per_term), rel=1e-12, abs=1e-9)
        done += 1


@pytest.mark.parametrize("geom", GEOMS, ids=lambda g: f"{'3D' if g[0][2] > 1 else '2D'}-{'-'.join(b[0] for b in g[1])}")
@pytest.mark.parametrize("case", list(CASES))
def test_delta_energy_equals_total_difference(case, geom):
    dims, bnd = geom
    model = make_model(dims, bnd, CASES[case](), neighbor_order=2)
    sim = Simulation(model, sampler="exact", seed=3)
    fill_random_cells(sim, n_cells=10, seed=zlib.crc32(case.encode()) % 1000, block=3, clusters=(case in CLUSTERED))
    _check(sim, np.random.RandomState(7))
