"""Contact: E = Σ_{unordered neighbour pairs} J(τp, τq) [σp ≠ σq][not same cluster]  (§4.3).

The plugin's own neighbour order (default 1); J symmetric, unlisted pairs 0;
``WeightEnergyByDistance`` divides each pair by its distance.  "Same cluster" means
two real cells with equal clusterId (compartments) — they do not interact.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from cpm.kernels.jit import hot, term

from cpm.cells import CLUSTER, TYPE
from cpm.energy.base import neighbor_pairs
from cpm.kernels.compose import TermKernel
from cpm.neighbors import flat_table, interior, neighbor_at, offsets as neighbor_offsets

NAME = "Contact"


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
        ts = ci[s, TYPE]
        cs = ci[s, CLUSTER]      # Medium's row holds cluster 0, cells >= 1: same cluster ⟺ cs == c != 0
        if s != old and (cs != co or cs == 0):
            e -= J[to, ts] * w[k]
        if s != new and (cs != cn or cs == 0):
            e += J[tn, ts] * w[k]
    return e


class ContactTerm:
    name = NAME

    def __init__(self, params, n_types: int, column: str = NAME):
        self.params = params
        self.n_types = n_types
        self.column = column

    def kernel(self, sim) -> TermKernel:
        p = self.params
        J = np.zeros((self.n_types, self.n_types), dtype=np.float64)
        for (a, b), v in p.energies.items():
            J[a, b] = v
            J[b, a] = v
        off = neighbor_offsets(p.neighbor_order, sim.lattice.dims).astype(np.int64)
        w = np.ones(len(off))
        if p.weight_by_distance:
            w = 1.0 / np.sqrt((off.astype(np.float64) ** 2).sum(axis=1))
        self.P = (J, off, w) + flat_table(off, sim.lattice.dims)
        return TermKernel(self.column, __name__, "delta", self.P, total=self.total, owner=self)

    def total(self, sim) -> float:
        J, off, w = self.P[:3]
        lat = sim.lattice
        a, b, k = neighbor_pairs(lat.field, lat.dims, lat.periodic_arr, off)
        ci = sim.cells.ci
        m = a != b
        same_cluster = (a != 0) & (b != 0) & (ci[a, CLUSTER] == ci[b, CLUSTER])
        m &= ~same_cluster
        e = J[ci[a[m], TYPE], ci[b[m], TYPE]] * w[k[m]]
        return float(e.sum() / 2.0)      # each unordered pair seen from both ends
