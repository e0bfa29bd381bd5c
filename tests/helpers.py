"""Build small models directly as specs (no XML) and fill them with random cells."""
from __future__ import annotations

import numpy as np

from cpm.model.spec import (CellTypeSpec, ContactCompartmentParams, ContactInternalParams, ContactParams, ModelSpec, PluginSpec, PottsSpec, SurfaceParams,
                         VolumeParams)


def make_model(dims=(16, 16, 1), boundary=("NoFlux", "NoFlux", "NoFlux"), plugins=(), n_types=3,
               temperature=10.0, neighbor_order=1, frozen=(), implicit=(), **potts_kw) -> ModelSpec:
    types = [CellTypeSpec(0, "Medium")] + [CellTypeSpec(i, f"T{i}", frozen=(i in frozen))
                                           for i in range(1, n_types)]
    potts = PottsSpec(dim=tuple(dims), temperature=temperature, neighbor_order=neighbor_order,
                      boundary=tuple(boundary), **potts_kw)
    return ModelSpec(potts=potts, cell_types=types, plugins=list(plugins), implicit=list(implicit))


def volume(mode="global", target=20.0, lam=2.0, by_type=None):
    return PluginSpec("Volume", VolumeParams(mode=mode, target=target, lambda_=lam, by_type=by_type or {}))


def surface(mode="global", target=18.0, lam=1.5, by_type=None, scale=1.0, neighbor_order=None):
    return PluginSpec("Surface", SurfaceParams(mode=mode, target=target, lambda_=lam, by_type=by_type or {},
                                               scale=scale, neighbor_order=neighbor_order))


def contact(n_types=3, neighbor_order=1, weight=False, seed=0):
    rs = np.random.RandomState(seed)
    e = {}
    for a in range(n_types):
        for b in range(a, n_types):
            v = float(rs.randint(1, 30))
            e[(a, b)] = v
            e[(b, a)] = v
    return PluginSpec("Contact", ContactParams(energies=e, neighbor_order=neighbor_order, weight_by_distance=weight))


def _random_table(n_types, seed, low=1, high=30):
    rs = np.random.RandomState(seed)
    e = {}
    for a in range(n_types):
        for b in range(a, n_types):
            v = float(rs.randint(low, high))
            e[(a, b)] = v
            e[(b, a)] = v
    return e


def contact_internal(n_types=3, neighbor_order=1, weight=False, seed=1):
    return PluginSpec("ContactInternal", ContactInternalParams(energies=_random_table(n_types, seed, -10, 30),
                                                               neighbor_order=neighbor_order,
                                                               weight_by_distance=weight))


def contact_compartment(n_types=3, neighbor_order=1, seed=2):
    return PluginSpec("ContactCompartment", ContactCompartmentParams(
        energies=_random_table(n_types, seed), internal_energies=_random_table(n_types, seed + 1, -10, 30),
        neighbor_order=neighbor_order))


def fill_random_cells(sim, n_cells=8, seed=0, block=3, clusters=False):
    """Place n_cells random boxes (overlaps overwrite) through the write path."""
    rs = np.random.RandomState(seed)
    nx, ny, nz = sim.lattice.dims
    for i in range(n_cells):
        t = int(rs.randint(1, sim.n_types))
        cl = (i // 2 + 1) if clusters else None
        cid = sim.create_cell(t, cluster_id=cl)
        bz = block if nz > 1 else 1
        x0, y0, z0 = rs.randint(0, nx - block + 1), rs.randint(0, ny - block + 1), rs.randint(0, nz - bz + 1)
        sim.set_pixels(sim.lattice.box_indices(x0, x0 + block - 1, y0, y0 + block - 1, z0, z0 + bz - 1), cid)
    # per-cell parameters (read only in by_cell modes)
    for c in sim.cells.alive_ids():
        sim.cells.cp[c, 0] = rs.uniform(5, 20)      # targetVolume
        sim.cells.cp[c, 1] = rs.uniform(0.5, 3)     # lambdaVolume
        sim.cells.cp[c, 2] = rs.uniform(8, 20)      # targetSurface
        sim.cells.cp[c, 3] = rs.uniform(0.5, 3)     # lambdaSurface


def random_copy(sim, rs):
    """A random copy attempt as CompuCell3D draws one: a source site, then one of the copy offsets;
    returns (source, target) sites, or None when the target falls off a non-periodic edge."""
    nx, ny, nz = sim.lattice.dims
    src = int(rs.randint(sim.lattice.n_sites))
    x, y, z = (int(v) for v in sim.lattice.coords(src))
    offs = sim.copy_offsets
    dx, dy, dz = offs[rs.randint(len(offs))]
    q = []
    for c, d, N, per in zip((x, y, z), (dx, dy, dz), (nx, ny, nz), sim.lattice.periodic_arr):
        c2 = c + int(d)
        if per:
            c2 %= N
        elif not 0 <= c2 < N:
            return None
        q.append(c2)
    return src, int(sim.lattice.index(*q))
