"""Per-cell float vectors of the molecule-level plugins (AdhesionFlex, ContactLocalProduct,
ContactMultiCad), as CompuCell3D keeps them: one ``std::vector<float>`` per cell, of any length.

Storage is one float32 array ``values[cell id, slot]`` (row 0 = Medium, used by AdhesionFlex
only) that the kernels read, plus each cell's vector length, kept here in Python (kernels never
need it: slots at or beyond a cell's length always hold 0, so a kernel reading the first n
slots sees CompuCell3D's values where they exist and 0 where CompuCell3D would read past the end
of a shorter vector, which is undefined behaviour there).  The array is as wide as the longest
vector ever assigned (at least ``min_width``); it grows with the cell table (``resize``) and when
a longer vector is assigned (``assign`` returns True then: the owner re-packs its kernel
parameters).  Cells given to the methods are ids.  CompuCell3D's plugin objects over these
vectors are in ``steppables/facades/`` (the engine does not import them).
"""
from __future__ import annotations

import numpy as np

from cpm.energy.term import Term


class CellVectors:
    def __init__(self, capacity: int, min_width: int, default_length: int):
        self.min_width = max(int(min_width), 1)
        self.default_length = int(default_length)
        self.values = np.zeros((max(int(capacity), 1), self.min_width), dtype=np.float32)
        self.lengths = np.full(self.values.shape[0], self.default_length, dtype=np.int64)

    @property
    def width(self) -> int:
        return self.values.shape[1]

    # ---------------------------------------------------------------- storage
    def _check(self, c: int) -> None:
        if not 0 <= c < self.values.shape[0]:
            raise IndexError(f"cell id {c} does not exist")

    def resize(self, capacity: int) -> bool:
        """Grow to ``capacity`` rows (new rows: zeros, the default length).  True if reallocated."""
        n = self.values.shape[0]
        if capacity <= n:
            return False
        v = np.zeros((capacity, self.width), dtype=np.float32)
        v[:n] = self.values
        ln = np.full(capacity, self.default_length, dtype=np.int64)
        ln[:n] = self.lengths
        self.values, self.lengths = v, ln
        return True

    def _widen(self, w: int) -> bool:
        if w <= self.width:
            return False
        v = np.zeros((self.values.shape[0], w), dtype=np.float32)
        v[:, : self.width] = self.values
        self.values = v
        return True

    # ---------------------------------------------------------------- CompuCell3D's vector operations
    def get(self, c: int) -> list[float]:
        self._check(c)
        return [float(v) for v in self.values[c, : self.lengths[c]]]

    def assign(self, c: int, vec) -> bool:
        """``vec = newVector`` (any length).  True when the array was reallocated."""
        self._check(c)
        vals = np.asarray(list(vec), dtype=np.float64).ravel()
        grown = self._widen(len(vals))
        self.values[c, :] = 0.0
        self.values[c, : len(vals)] = vals          # float32, as CompuCell3D stores them
        self.lengths[c] = len(vals)
        return grown

    def assign_value(self, c: int, pos: int, value: float) -> bool:
        """CompuCell3D's ``assignValue(pos, value)``: set slot ``pos``, growing the vector with zeros."""
        self._check(c)
        pos = int(pos)
        if pos < 0:
            raise IndexError(f"position {pos} must be >= 0")
        grown = self._widen(pos + 1)
        self.values[c, pos] = value
        self.lengths[c] = max(int(self.lengths[c]), pos + 1)
        return grown

    def value(self, c: int, pos: int, missing: float = 0.0) -> float:
        """Slot ``pos`` of cell ``c``'s vector, ``missing`` beyond its end."""
        self._check(c)
        pos = int(pos)
        if 0 <= pos < self.lengths[c]:
            return float(self.values[c, pos])
        return missing

    def set(self, c: int, pos: int, value: float) -> bool:
        """Set an existing slot; False (nothing written) when ``pos`` is outside the vector."""
        self._check(c)
        pos = int(pos)
        if not 0 <= pos < self.lengths[c]:
            return False
        self.values[c, pos] = value
        return True

    def length(self, c: int) -> int:
        self._check(c)
        return int(self.lengths[c])


class VectorContactTerm(Term):
    """Python side shared by the three terms: the plugin's neighbourhood (offsets, distances,
    flat table), the per-cell vectors, re-packing the kernel parameters when an array is
    reallocated, and the plain-numpy total over neighbour pairs.

    Subclasses define ``name``, ``_pack() -> P`` (the kernel parameter tuple) and
    ``pair_energy(a, b, values) -> float`` (the plugin's J of cells a, b, evaluated in Python:
    the reference the kernels are tested against).  The neighbour loop is CompuCell3D's
    ``changeEnergy`` of these plugins (the same as Contact's): pairs of two cells of one
    cluster do not interact; ``WeightEnergyByDistance`` divides each pair by its distance.
    """
    name = ""
    hooks = frozenset({"resize"})

    def __init__(self, params, sim, min_width: int, default_length: int, column: str):
        from cpm.neighbors import flat_table, offsets as neighbor_offsets
        self.params = params
        self.sim = sim
        self.column = column or self.name
        self.n_types = sim.n_types
        self.vec = CellVectors(sim.cells.capacity, min_width, default_length)
        dims = sim.lattice.dims
        self.off = neighbor_offsets(params.neighbor_order, dims).astype(np.int64)
        self.dist = np.ones(len(self.off))
        if params.weight_by_distance:
            self.dist = np.sqrt((self.off.astype(np.float64) ** 2).sum(axis=1))
        self.flat, self.margin = flat_table(self.off, dims)
        self._tk = None
        self.P = None

    # ---------------------------------------------------------------- kernel parameters
    def _pack(self) -> tuple:
        raise NotImplementedError

    def kernel(self, sim):
        from cpm.kernels.compose import TermKernel
        self.P = self._pack()
        self._tk = TermKernel(self.column, type(self).__module__, "delta", self.P, total=self.total, owner=self)
        return self._tk

    def resize(self, sim):
        """Simulation._on_cells_grown: the cell table grew (the caller refreshes params)."""
        self.vec.resize(sim.cells.capacity)
        self.P = self._pack()
        return self.P

    def repack(self, changed: bool = True) -> None:
        """After a write that reallocated an array: push the new parameter tuple to the kernel."""
        if not changed:
            return
        self.vec.resize(self.sim.cells.capacity)
        self.P = self._pack()
        if self._tk is not None:
            self._tk.params = self.P
            self.sim.refresh_params()

    # ---------------------------------------------------------------- energy from scratch
    def pair_energy(self, a: int, b: int, values) -> float:
        raise NotImplementedError

    def effective_values(self, sim):
        """The per-cell values the next energy evaluation will use (AdhesionFlex: after its
        deferred initialisation)."""
        return self.vec.values

    def total(self, sim) -> float:
        """½ Σ over ordered neighbour pairs (p, q) with σp ≠ σq, not one cluster, of
        J(σp, σq) / d(p, q) (with a symmetric J: Σ over unordered pairs)."""
        from cpm.cells import CLUSTER
        from cpm.energy.base import neighbor_pairs
        lat = sim.lattice
        a, b, k = neighbor_pairs(lat.field, lat.dims, lat.periodic_arr, self.off)
        ci = sim.cells.ci
        m = a != b
        m &= ~((a != 0) & (b != 0) & (ci[a, CLUSTER] == ci[b, CLUSTER]))
        a, b, k = a[m].astype(np.int64), b[m].astype(np.int64), k[m]
        if not len(a):
            return 0.0
        n = int(max(a.max(), b.max())) + 1
        keys, inv = np.unique(a * n + b, return_inverse=True)
        weights = np.bincount(inv.ravel(), weights=1.0 / self.dist[k])
        values = self.effective_values(sim)
        e = 0.0
        for key, w in zip(keys.tolist(), weights.tolist()):
            e += self.pair_energy(key // n, key % n, values) * w
        return float(e / 2.0)
