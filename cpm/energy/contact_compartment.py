"""ContactCompartment: Contact and ContactInternal in one plugin.

E = Σ_{unordered neighbour pairs, σp ≠ σq} ( Jint(τp, τq) if p, q are cells of one cluster
                                             else J(τp, τq) )
Pairs with Medium, or between cells of different clusters, use J (``<Energy>``);
compartments of one cell use Jint (``<InternalEnergy>``).  Own neighbour order
(default 1); never weighted by distance (CompuCell3D does not read that option here).
"""
from __future__ import annotations

import numpy as np

from cpm.cells import TYPE
from cpm.energy.contact import ContactTerm, cluster_pairs, type_table
from cpm.kernels.generic import Slot, F8, I8
from cpm.kernels.jit import term
from cpm.kernels.pair import ALL_PAIRS, pair_delta
from cpm.kernels.state import CI, DIMS, FIELD, PERIODIC
from cpm.neighbors import flat_table

NAME = "ContactCompartment"


@term
def pair(a, b, ta, tb, same, k, ci, pp):
    """Jint(τa, τb) for compartments of one cell, else J(τa, τb); pp = (J, Jint)."""
    if same:
        return pp[1][ta, tb]
    return pp[0][ta, tb]


@term
def delta(idx, x, y, z, new, old, S, P):
    return pair_delta(idx, x, y, z, new, old, S[FIELD], S[DIMS], S[PERIODIC], S[CI], P[2], P[3], P[4],
                      ALL_PAIRS, pair, (P[0], P[1]))


class ContactCompartmentTerm(ContactTerm):
    name = NAME

    def _pack(self, sim) -> tuple:
        off, _ = self._neighbourhood(sim)          # never weighted (CompuCell3D does not read the option)
        return (type_table(self.params.energies, self.n_types),
                type_table(self.params.internal_energies, self.n_types), off) + flat_table(off, sim.lattice.dims)

    def total(self, sim) -> float:
        J, Jint, off = self.P[:3]
        a, b, _, same = cluster_pairs(sim, off)
        ci = sim.cells.ci
        ta, tb = ci[a, TYPE], ci[b, TYPE]
        e = np.where(same, Jint[ta, tb], J[ta, tb])[a != b]
        return float(e.sum() / 2.0)


# the generic kernel's slot(s) for this term (cpm/kernels/generic.py): the params tuple's numba type
GENERIC_SLOTS = (Slot(__name__, "delta", ((F8, 2), (F8, 2), (I8, 2), (I8, 1), (I8, 1))),)


def make_term(p, sim) -> ContactCompartmentTerm:
    """The term of PluginSpec ``p`` (its descriptor: cpm/model/plugins/)."""
    return ContactCompartmentTerm(p.params, sim.n_types)
