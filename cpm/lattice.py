"""The cell field: one int32 cell id per site, Medium = 0.

Layout (fixed; kernels depend on it): the flat index of site (x, y, z) is
``x + nx * (y + ny * z)`` (x fastest), always computed in int64 so lattices beyond
2**31 sites index correctly.  ``field`` is the flat array; ``grid`` is a Fortran-order
(nx, ny, nz) view of the same memory, so ``grid[x, y, z]`` reads a site.

Writes must go through the simulation's ``set_pixel`` path (trackers), never into
these arrays directly.
"""
from __future__ import annotations

import numpy as np

NOFLUX, PERIODIC = "NoFlux", "Periodic"


class Lattice:
    def __init__(self, dims, boundary=(NOFLUX, NOFLUX, NOFLUX)):
        nx, ny, nz = (int(d) for d in dims)
        if min(nx, ny, nz) < 1:
            raise ValueError(f"lattice dimensions must be >= 1, got {dims}")
        self.dims = (nx, ny, nz)
        self.boundary = tuple(boundary)
        self.n_sites = nx * ny * nz
        self.field = np.zeros(self.n_sites, dtype=np.int32)
        self.dims_arr = np.array(self.dims, dtype=np.int64)
        self.periodic_arr = np.array([b == PERIODIC for b in self.boundary], dtype=np.int64)

    @property
    def grid(self) -> np.ndarray:
        """(nx, ny, nz) read-only view of the field."""
        v = self.field.reshape(self.dims, order="F")
        v.flags.writeable = False
        return v

    @property
    def is_2d(self) -> bool:
        return sum(d > 1 for d in self.dims) <= 2

    def index(self, x, y, z=0):
        nx, ny, _ = self.dims
        return np.int64(x) + np.int64(nx) * (np.int64(y) + np.int64(ny) * np.int64(z))

    def coords(self, idx):
        nx, ny, _ = self.dims
        idx = np.asarray(idx, dtype=np.int64)
        return idx % nx, (idx // nx) % ny, idx // (nx * ny)

    def box_indices(self, x0, x1, y0, y1, z0, z1) -> np.ndarray:
        """Flat indices of the inclusive box, in z, y, x loop order (x innermost), as PIF does."""
        zs, ys, xs = np.meshgrid(np.arange(z0, z1 + 1), np.arange(y0, y1 + 1),
                                 np.arange(x0, x1 + 1), indexing="ij")
        return self.index(xs.ravel(), ys.ravel(), zs.ravel()).astype(np.int64)
