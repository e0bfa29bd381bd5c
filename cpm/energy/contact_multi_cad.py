"""ContactMultiCad: type contact energy plus per-cell cadherin binding (CompuCell3D
``plugins/ContactMultiCad``).

The neighbour loop is Contact's (own NeighborOrder/Depth, pairs of one cluster skipped,
WeightEnergyByDistance divides by the distance); the pair energy of cells a, b (a the
non-Medium one) with cadherin levels c (CompuCell3D's ``jVec``, float32; a new cell has the
one-element vector [0]) is

    cell-cell:    offset + E(τa, τb) − Σ_i Σ_j (c_a[i]·c_b[j]) · S[i][j]
    cell-Medium:  offset + E(τa, Medium)

with the products in float32 (``float`` arithmetic there), S the symmetric specificity of
the cadherins in sorted-name order and ``offset`` EnergyOffset rounded to float32.  Levels
beyond a cell's vector read 0 (CompuCell3D reads past the end: undefined behaviour).
"""
from __future__ import annotations

import numpy as np

from cpm.cells import CLUSTER, TYPE
from cpm.energy.cell_vectors import DataAccessor, VectorContactTerm
from cpm.kernels.jit import hot, term
from cpm.neighbors import interior, neighbor_at

NAME = "ContactMultiCad"


@hot
def pair_energy(a, b, ci, jv, E, Sp, ncad, offset):
    """J(a, b); a and b are never both Medium."""
    if a == 0:
        a, b = b, a
    e = offset + E[ci[a, TYPE], ci[b, TYPE]]
    if b != 0:
        for i in range(ncad):
            ca = np.float32(jv[a, i])
            for j in range(ncad):
                e -= np.float64(ca * np.float32(jv[b, j])) * Sp[i, j]
    return e


@term
def delta(idx, x, y, z, new, old, S, P):
    field = S[0]
    dims = S[1]
    per = S[2]
    ci = S[3]
    jv = P[0]
    E = P[1]
    Sp = P[2]
    off = P[3]
    dist = P[4]
    flat = P[5]
    inner = interior(x, y, z, P[6], dims)
    ncad = P[7][0]
    offset = P[8][0]
    cn = ci[new, CLUSTER]
    co = ci[old, CLUSTER]
    e = 0.0
    for k in range(off.shape[0]):
        q = neighbor_at(idx, x, y, z, k, off, flat, inner, dims, per)
        if q < 0:
            continue
        s = field[q]
        cs = ci[s, CLUSTER]      # Medium's row holds cluster 0, cells >= 1: same cluster ⟺ cs == c != 0
        if s != old and (cs != co or cs == 0):
            e -= pair_energy(old, s, ci, jv, E, Sp, ncad, offset) / dist[k]
        if s != new and (cs != cn or cs == 0):
            e += pair_energy(new, s, ci, jv, E, Sp, ncad, offset) / dist[k]
    return e


class ContactMultiCadTerm(VectorContactTerm):
    name = NAME

    def __init__(self, params, sim, column: str = NAME):
        self.cadherins = list(params.cadherins)
        self.ncad = len(self.cadherins)
        super().__init__(params, sim, min_width=max(self.ncad, 1), default_length=1, column=column)
        nt = sim.n_types
        self.E = np.zeros((nt, nt), dtype=np.float64)
        for (a, b), v in params.energies.items():
            self.E[a, b] = v
        n = max(self.ncad, 1)
        self.Sp = np.zeros((n, n), dtype=np.float64)
        for (i, j), v in params.specificity.items():
            self.Sp[i, j] = v
        self.cfg = np.array([self.ncad], dtype=np.int64)
        self.offset = np.array([float(np.float32(params.energy_offset))], dtype=np.float64)
        self.plugin = ContactMultiCadPlugin(self)

    def _pack(self):
        return (self.vec.values, self.E, self.Sp, self.off, self.dist, self.flat, self.margin, self.cfg,
                self.offset)

    def pair_energy(self, a, b, values) -> float:
        if a == 0:
            a, b = b, a
        ci = self.sim.cells.ci
        e = float(self.offset[0]) + float(self.E[int(ci[a, TYPE]), int(ci[b, TYPE])])
        if b != 0:
            for i in range(self.ncad):
                for j in range(self.ncad):
                    e -= float(np.float32(np.float32(values[a, i]) * np.float32(values[b, j]))) * float(self.Sp[i, j])
        return e


class ContactMultiCadPlugin:
    """``self.contactMultiCadPlugin``: CompuCell3D's ContactMultiCadPlugin methods; per-cell
    levels through ``getContactMultiCadDataAccessorPtr().get(cell.extraAttribPtr)``."""

    def __init__(self, term: ContactMultiCadTerm):
        self._t = term

    def __repr__(self):
        return f"<ContactMultiCadPlugin cadherins={self._t.cadherins}>"

    def getContactMultiCadDataAccessorPtr(self):
        return DataAccessor(self._t, ContactMultiCadData)

    def setContactEnergy(self, typeName1, typeName2, energy):
        """Sets the type contact energy E of two types (by name), symmetrically."""
        ids = self._t.sim.type_ids
        for n in (typeName1, typeName2):
            if n not in ids:
                raise ValueError(f"setContactEnergy: unknown cell type {n!r} (types: {', '.join(ids)})")
        a, b = ids[typeName1], ids[typeName2]
        self._t.E[a, b] = float(energy)
        self._t.E[b, a] = float(energy)

    def getCadherinNames(self):
        """cpm extension: the cadherin names in index order (sorted, as CompuCell3D orders them)."""
        return list(self._t.cadherins)


class ContactMultiCadData:
    """CompuCell3D's ContactMultiCadData of one cell: ``assignValue``, ``getValue``, ``jVec``."""

    def __init__(self, term, c):
        self._t, self._c = term, c

    def assignValue(self, _pos, _value):
        self._t.repack(self._t.vec.assign_value(self._c, int(_pos), _value))

    def getValue(self, _pos):
        return self._t.vec.value(self._c, int(_pos))

    @property
    def jVec(self):
        return self._t.vec.get(self._c)

    @jVec.setter
    def jVec(self, vec):
        self._t.repack(self._t.vec.assign(self._c, list(vec)))
