"""NeighborTracker on demand (cc3d-semantics §5.5): a cell's neighbours and common surface areas.

The common surface area with a neighbour is the number of (own pixel, neighbour pixel)
pairs at first order, with valid (in-lattice or periodic) positions only, as CompuCell3D's
NeighborTracker counts them.  Medium is neighbour 0.  Nothing is tracked per copy:

- ``neighbor_data(sim, c)``: [(neighbour id, area), ...] ascending id (Medium first), from
  the cell's pixels;
- ``neighbor_table(sim)``: the same for every cell in one vectorised pass (dict id -> list).
"""
from __future__ import annotations

import numpy as np
from numba import njit

from cpm.energy.base import neighbor_pairs
from cpm.neighbors import neighbor_index
from cpm.neighbors import offsets as neighbor_offsets
from cpm.trackers.pixel import cell_pixel_indices


@njit(cache=True)
def _foreign_neighbors(field, dims, periodic, idx, c, off):
    nx = dims[0]
    ny = dims[1]
    nz = dims[2]
    out = np.empty(idx.shape[0] * off.shape[0], dtype=np.int64)
    n = 0
    for i in range(idx.shape[0]):
        p = idx[i]
        x = p % nx
        y = (p // nx) % ny
        z = p // (nx * ny)
        for k in range(off.shape[0]):
            q = neighbor_index(x, y, z, off[k, 0], off[k, 1], off[k, 2], nx, ny, nz,
                               periodic[0], periodic[1], periodic[2])
            if q >= 0 and field[q] != c:
                out[n] = field[q]
                n += 1
    return out[:n]


def neighbor_data(sim, cell_id: int, idx=None) -> list[tuple[int, int]]:
    lat = sim.lattice
    idx = cell_pixel_indices(sim, cell_id) if idx is None else np.asarray(idx, dtype=np.int64)
    off = neighbor_offsets(1, lat.dims).astype(np.int64)
    nb = _foreign_neighbors(lat.field, lat.dims_arr, lat.periodic_arr, idx, np.int32(cell_id), off)
    ids, counts = np.unique(nb, return_counts=True)
    return [(int(i), int(n)) for i, n in zip(ids, counts)]


def neighbor_table(sim) -> dict[int, list[tuple[int, int]]]:
    """Every real cell's neighbour list (cells without neighbours are absent)."""
    lat = sim.lattice
    off = neighbor_offsets(1, lat.dims).astype(np.int64)
    a, b, _ = neighbor_pairs(lat.field, lat.dims, lat.periodic_arr, off)
    m = (a != b) & (a != 0)
    a = a[m].astype(np.int64)
    b = b[m].astype(np.int64)
    nb = int(b.max(initial=0)) + 1
    keys, counts = np.unique(a * nb + b, return_counts=True)
    table: dict[int, list[tuple[int, int]]] = {}
    for k, n in zip(keys.tolist(), counts.tolist()):
        table.setdefault(k // nb, []).append((k % nb, n))
    return table
