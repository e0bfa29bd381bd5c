"""ContactInternal: E = Σ_{unordered neighbour pairs} Jint(τp, τq) [σp ≠ σq, both cells, same cluster].

The adhesion between compartments of one cell (cells sharing a clusterId), which
Contact leaves out.  Medium never takes part.  Own neighbour order (default 1);
``WeightEnergyByDistance`` divides each pair by its distance, as CompuCell3D's
ContactInternal does.
"""
from __future__ import annotations

import numpy as np

from cpm.cells import CLUSTER, TYPE
from cpm.energy.base import neighbor_pairs
from cpm.kernels.compose import TermKernel
from cpm.kernels.jit import term
from cpm.neighbors import flat_table, interior, neighbor_at, offsets as neighbor_offsets

NAME = "ContactInternal"


@term
def delta(idx, x, y, z, new, old, S, P):
    field = S[0]
    dims = S[1]
    per = S[2]
    ci = S[3]
    J = P[0]
    off = P[1]
    w = P[2]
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
        if s == 0:
            continue
        ts = ci[s, TYPE]
        cs = ci[s, CLUSTER]
        if s != old and old != 0 and cs == co:
            e -= J[to, ts] * w[k]
        if s != new and new != 0 and cs == cn:
            e += J[tn, ts] * w[k]
    return e


def type_table(energies, n_types: int) -> np.ndarray:
    """Symmetric float64[n_types, n_types] from {(a, b): J}; unlisted pairs 0."""
    J = np.zeros((n_types, n_types), dtype=np.float64)
    for (a, b), v in energies.items():
        J[a, b] = v
        J[b, a] = v
    return J


def same_cluster_pairs(sim, off):
    """Ordered neighbour pairs (a, b, offset row) of the lattice and a mask: distinct cells of one cluster."""
    lat = sim.lattice
    a, b, k = neighbor_pairs(lat.field, lat.dims, lat.periodic_arr, off)
    ci = sim.cells.ci
    same = (a != b) & (a != 0) & (b != 0) & (ci[a, CLUSTER] == ci[b, CLUSTER])
    return a, b, k, same


class ContactInternalTerm:
    name = NAME

    def __init__(self, params, n_types: int, column: str = NAME):
        self.params = params
        self.n_types = n_types
        self.column = column

    def kernel(self, sim) -> TermKernel:
        p = self.params
        off = neighbor_offsets(p.neighbor_order, sim.lattice.dims).astype(np.int64)
        w = np.ones(len(off))
        if p.weight_by_distance:
            w = 1.0 / np.sqrt((off.astype(np.float64) ** 2).sum(axis=1))
        self.P = (type_table(p.energies, self.n_types), off, w) + flat_table(off, sim.lattice.dims)
        return TermKernel(self.column, __name__, "delta", self.P, total=self.total, owner=self)

    def total(self, sim) -> float:
        J, off, w = self.P[:3]
        a, b, k, m = same_cluster_pairs(sim, off)
        ci = sim.cells.ci
        return float((J[ci[a[m], TYPE], ci[b[m], TYPE]] * w[k[m]]).sum() / 2.0)
