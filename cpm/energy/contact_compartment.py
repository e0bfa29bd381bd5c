"""ContactCompartment: Contact and ContactInternal in one plugin.

E = Σ_{unordered neighbour pairs, σp ≠ σq} ( Jint(τp, τq) if p, q are cells of one cluster
                                             else J(τp, τq) )
Pairs with Medium, or between cells of different clusters, use J (``<Energy>``);
compartments of one cell use Jint (``<InternalEnergy>``).  Own neighbour order
(default 1); never weighted by distance (CompuCell3D does not read that option here).
"""
from __future__ import annotations

import numpy as np

from cpm.cells import CLUSTER, TYPE
from cpm.energy.contact_internal import same_cluster_pairs, type_table
from cpm.kernels.compose import TermKernel
from cpm.kernels.jit import term
from cpm.neighbors import flat_table, interior, neighbor_at, offsets as neighbor_offsets

NAME = "ContactCompartment"


@term
def delta(idx, x, y, z, new, old, S, P):
    field = S[0]
    dims = S[1]
    per = S[2]
    ci = S[3]
    J = P[0]
    Jint = P[1]
    off = P[2]
    flat = P[3]
    inner = interior(x, y, z, P[4], dims)
    tn = ci[new, TYPE]
    to = ci[old, TYPE]
    cn = ci[new, CLUSTER]
    co = ci[old, CLUSTER]
    e = 0.0
    for k in range(off.shape[0]):
        q = neighbor_at(idx, x, y, z, k, off, flat, inner, dims, per)
        if q < 0:
            continue
        s = field[q]
        ts = ci[s, TYPE]
        cs = ci[s, CLUSTER]
        if s != old:
            if s != 0 and old != 0 and cs == co:
                e -= Jint[to, ts]
            else:
                e -= J[to, ts]
        if s != new:
            if s != 0 and new != 0 and cs == cn:
                e += Jint[tn, ts]
            else:
                e += J[tn, ts]
    return e


class ContactCompartmentTerm:
    name = NAME

    def __init__(self, params, n_types: int, column: str = NAME):
        self.params = params
        self.n_types = n_types
        self.column = column

    def kernel(self, sim) -> TermKernel:
        p = self.params
        off = neighbor_offsets(p.neighbor_order, sim.lattice.dims).astype(np.int64)
        self.P = (type_table(p.energies, self.n_types), type_table(p.internal_energies, self.n_types),
                  off) + flat_table(off, sim.lattice.dims)
        return TermKernel(self.column, __name__, "delta", self.P, total=self.total, owner=self)

    def total(self, sim) -> float:
        J, Jint, off = self.P[:3]
        a, b, _, same = same_cluster_pairs(sim, off)
        ci = sim.cells.ci
        ta, tb = ci[a, TYPE], ci[b, TYPE]
        e = np.where(same, Jint[ta, tb], J[ta, tb])[a != b]
        return float(e.sum() / 2.0)
