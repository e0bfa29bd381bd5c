"""The chemical (concentration) fields of a simulation.

CompuCell3D keeps each PDE field as ``float`` with one ghost layer around the lattice
(``Array3DContiguous``); its solvers fill the ghosts with boundary values before each
step.  Here all fields of a simulation live in one C-contiguous float32 array
``storage[n_fields, NX * NY * NZ]`` with ``NX, NY, NZ = nx + 2, ny + 2, nz + 2`` and
site (x, y, z) of field ``i`` at ``storage[i, (x + 1) + NX * ((y + 1) + NY * (z + 1))]``
(x fastest, like the cell field).  The array is allocated once, when the simulation is
built, and never replaced: energy kernels (Chemotaxis) hold it as a runtime parameter,
and steppables get numpy views of it (``view(name)``: shape (nx, ny, nz), indexed
``[x, y, z]``, slices included), so a write from Python is what the next attempt reads.
CompuCell3D's ``Field3D`` accessors on those views live in the steppable layer
(steppables/chemfields.py), not here.
A simulation without fields has an empty storage and costs nothing.
"""
from __future__ import annotations

import numpy as np


class ChemicalFields:
    def __init__(self, dims, names=()):
        self.dims = tuple(int(d) for d in dims)
        nx, ny, nz = self.dims
        self.padded_dims = (nx + 2, ny + 2, nz + 2)
        self.n_padded = (nx + 2) * (ny + 2) * (nz + 2)
        self.names: list[str] = list(names)
        if len(set(self.names)) != len(self.names):
            raise ValueError(f"chemical field names must be unique, got {self.names}")
        self.index = {n: i for i, n in enumerate(self.names)}
        self.storage = np.zeros((len(self.names), self.n_padded if self.names else 0), dtype=np.float32)
        self._views: dict[str, np.ndarray] = {}

    def __contains__(self, name) -> bool:
        return name in self.index

    def __len__(self) -> int:
        return len(self.names)

    def padded(self, name) -> np.ndarray:
        """(NX, NY, NZ) view of field ``name`` including the ghost layer (x, y, z shifted by 1)."""
        return self.storage[self.index[name]].reshape(self.padded_dims, order="F")

    def view(self, name) -> np.ndarray:
        """(nx, ny, nz) view of the lattice part of field ``name`` (no copy; steppables wrap it
        in CompuCell3D's Field3D accessors, steppables.chemfields.ConcentrationField)."""
        v = self._views.get(name)
        if v is None:
            if name not in self.index:
                raise KeyError(name)
            v = self.padded(name)[1:-1, 1:-1, 1:-1]
            self._views[name] = v
        return v

    def flat_index(self, x, y, z):
        """Index into a storage row of lattice site (x, y, z)."""
        NX, NY, _ = self.padded_dims
        return (np.asarray(x, dtype=np.int64) + 1) + NX * ((np.asarray(y, dtype=np.int64) + 1)
                                                           + NY * (np.asarray(z, dtype=np.int64) + 1))
