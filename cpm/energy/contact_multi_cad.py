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

from cpm.cells import TYPE
from cpm.energy.cell_vectors import VectorContactTerm
from cpm.kernels.generic import Slot, F4, F8, I8
from cpm.kernels.jit import hot, term
from cpm.kernels.pair import OTHER_CLUSTERS, pair_delta
from cpm.kernels.state import CI, DIMS, FIELD, PERIODIC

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
def pair(a, b, ta, tb, same, k, ci, pp):
    """pair_energy(a, b) / dist[k]; pp = (jv, E, Sp, dist, ncad[1], offset[1])."""
    return pair_energy(a, b, ci, pp[0], pp[1], pp[2], pp[4][0], pp[5][0]) / pp[3][k]


@term
def delta(idx, x, y, z, new, old, S, P):
    return pair_delta(idx, x, y, z, new, old, S[FIELD], S[DIMS], S[PERIODIC], S[CI], P[3], P[5], P[6],
                      OTHER_CLUSTERS, pair, (P[0], P[1], P[2], P[4], P[7], P[8]))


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


# the generic kernel's slot(s) for this term (cpm/kernels/generic.py): the params tuple's numba type
GENERIC_SLOTS = (Slot(__name__, "delta", ((F4, 2), (F8, 2), (F8, 2), (I8, 2), (F8, 1), (I8, 1), (I8, 1), (I8, 1),
                                         (F8, 1))),)


def make_term(p, sim) -> ContactMultiCadTerm:
    """The term of PluginSpec ``p`` (its descriptor: cpm/model/plugins/)."""
    return ContactMultiCadTerm(p.params, sim, column=p.xml_name or "ContactMultiCad")
