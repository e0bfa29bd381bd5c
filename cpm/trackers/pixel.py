"""PixelTracker / BoundaryPixelTracker on demand (cc3d-semantics §5.5).

Declaring the trackers costs nothing per copy: queries are answered from the lattice.

- ``cell_pixels(sim, c)``: the cell's pixels as an (n, 3) int64 array of (x, y, z), in
  CompuCell3D's PixelTracker order (its ``std::set<Point3D>``: x, then y, then z ascending).
- ``boundary_pixels(sim, c, order=None)``: the pixels of c with at least one valid neighbour
  of shells 1..order owned by another cell or Medium (a NoFlux edge is not a boundary), as
  CompuCell3D's BoundaryPixelTracker keeps them, same order; ``order`` None (or <= 0, as
  CompuCell3D's default argument -1) means the tracker's XML NeighborOrder, default 1.
- ``PixelIndex(sim)``: one O(N) pass indexing every cell's pixels, for many queries on an
  unchanged lattice (rebuild it after the lattice changed).

A single query costs one vectorised comparison over the lattice plus work proportional to
the cell's size; build a ``PixelIndex`` when looping over many cells.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from cpm.neighbors import neighbor_index
from cpm.neighbors import offsets as neighbor_offsets


def _xyz_sorted(sim, idx: np.ndarray) -> np.ndarray:
    x, y, z = sim.lattice.coords(np.asarray(idx, dtype=np.int64))
    out = np.stack([x, y, z], axis=1).astype(np.int64) if len(idx) else np.zeros((0, 3), dtype=np.int64)
    if len(out):
        out = out[np.lexsort((out[:, 2], out[:, 1], out[:, 0]))]
    return out


def cell_pixel_indices(sim, cell_id: int) -> np.ndarray:
    """Flat indices of the cell's pixels, ascending."""
    return np.flatnonzero(sim.lattice.field == int(cell_id)).astype(np.int64)


def cell_pixels(sim, cell_id: int) -> np.ndarray:
    return _xyz_sorted(sim, cell_pixel_indices(sim, cell_id))


@njit(cache=True)
def boundary_mask(field, dims, periodic, idx, c, off):
    """For each flat index in ``idx`` (pixels of c): has a valid neighbour (offsets ``off``) ≠ c."""
    nx = dims[0]
    ny = dims[1]
    nz = dims[2]
    out = np.zeros(idx.shape[0], dtype=np.bool_)
    for i in range(idx.shape[0]):
        p = idx[i]
        x = p % nx
        y = (p // nx) % ny
        z = p // (nx * ny)
        for k in range(off.shape[0]):
            q = neighbor_index(x, y, z, off[k, 0], off[k, 1], off[k, 2], nx, ny, nz,
                               periodic[0], periodic[1], periodic[2])
            if q >= 0 and field[q] != c:
                out[i] = True
                break
    return out


def default_boundary_order(sim) -> int:
    """The BoundaryPixelTracker's NeighborOrder (or Depth) from the XML; 1 when not given."""
    p = sim.model.plugin("BoundaryPixelTracker") if hasattr(sim.model, "plugin") else None
    params = getattr(p, "params", None)
    return int(getattr(params, "neighbor_order", 1) or 1)


def _offsets(sim, order) -> np.ndarray:
    order = default_boundary_order(sim) if order is None or int(order) <= 0 else int(order)
    return neighbor_offsets(order, sim.lattice.dims).astype(np.int64)


def boundary_pixel_indices(sim, cell_id: int, order=None, idx=None) -> np.ndarray:
    idx = cell_pixel_indices(sim, cell_id) if idx is None else np.asarray(idx, dtype=np.int64)
    lat = sim.lattice
    m = boundary_mask(lat.field, lat.dims_arr, lat.periodic_arr, idx, np.int32(cell_id), _offsets(sim, order))
    return idx[m]


def boundary_pixels(sim, cell_id: int, order=None) -> np.ndarray:
    return _xyz_sorted(sim, boundary_pixel_indices(sim, cell_id, order))


class PixelIndex:
    """Every cell's pixels from one pass over the lattice (valid while the lattice is unchanged)."""

    def __init__(self, sim):
        self.sim = sim
        f = sim.lattice.field
        order = np.argsort(f, kind="stable").astype(np.int64)
        ids = f[order]
        cuts = np.flatnonzero(np.diff(ids)) + 1
        starts = np.concatenate(([0], cuts))
        ends = np.concatenate((cuts, [len(ids)]))
        self._slices = {int(ids[s]): (int(s), int(e)) for s, e in zip(starts, ends)} if len(ids) else {}
        self._order = order

    def pixel_indices(self, cell_id: int) -> np.ndarray:
        s = self._slices.get(int(cell_id))
        return self._order[s[0]:s[1]] if s else np.zeros(0, dtype=np.int64)

    def pixels(self, cell_id: int) -> np.ndarray:
        return _xyz_sorted(self.sim, self.pixel_indices(cell_id))

    def boundary(self, cell_id: int, order=None) -> np.ndarray:
        return _xyz_sorted(self.sim, boundary_pixel_indices(self.sim, cell_id, order,
                                                            idx=self.pixel_indices(cell_id)))
