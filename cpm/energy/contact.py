"""Contact: E = Σ_{unordered neighbour pairs} J(τp, τq) [σp ≠ σq][not same cluster]  (§4.3).

The plugin's own neighbour order (default 1); J symmetric, unlisted pairs 0;
``WeightEnergyByDistance`` divides each pair by its distance.  "Same cluster" means
two real cells with equal clusterId (compartments) — they do not interact.
"""
from __future__ import annotations

import numpy as np

from cpm.cells import CLUSTER, TYPE
from cpm.energy.base import neighbor_pairs
from cpm.kernels.compose import TermKernel
from cpm.energy.term import Term
from cpm.kernels.generic import Slot, F8, I8
from cpm.kernels.jit import term
from cpm.kernels.pair import OTHER_CLUSTERS, pair_delta
from cpm.kernels.state import CI, DIMS, FIELD, PERIODIC
from cpm.neighbors import flat_table

NAME = "Contact"


@term
def pair(a, b, ta, tb, same, k, ci, pp):
    """J(τa, τb) · w[k]; pp = (J, w)."""
    return pp[0][ta, tb] * pp[1][k]


@term
def delta(idx, x, y, z, new, old, S, P):
    return pair_delta(idx, x, y, z, new, old, S[FIELD], S[DIMS], S[PERIODIC], S[CI], P[1], P[3], P[4],
                      OTHER_CLUSTERS, pair, (P[0], P[2]))


def type_table(energies, n_types: int) -> np.ndarray:
    """Symmetric float64[n_types, n_types] from {(a, b): J}; unlisted pairs 0."""
    J = np.zeros((n_types, n_types), dtype=np.float64)
    for (a, b), v in energies.items():
        J[a, b] = v
        J[b, a] = v
    return J


def set_type_energy(sim, table: np.ndarray, typeName1, typeName2, energy) -> None:
    """CompuCell3D's ``setContactEnergy(typeName1, typeName2, energy)``: table[a, b] = table[b, a]."""
    ids = sim.type_ids
    for n in (typeName1, typeName2):
        if n not in ids:
            raise ValueError(f"setContactEnergy: unknown cell type {n!r} (types: {', '.join(ids)})")
    a, b = ids[typeName1], ids[typeName2]
    table[a, b] = float(energy)
    table[b, a] = float(energy)


def cluster_pairs(sim, off):
    """Ordered neighbour pairs (a, b, offset row) of the lattice and a mask: distinct cells of one cluster."""
    lat = sim.lattice
    a, b, k = neighbor_pairs(lat.field, lat.dims, lat.periodic_arr, off)
    ci = sim.cells.ci
    same = (a != b) & (a != 0) & (b != 0) & (ci[a, CLUSTER] == ci[b, CLUSTER])
    return a, b, k, same


class ContactTerm(Term):
    """Contact, and the base of the type-table terms (ContactInternal, ContactCompartment):
    P = (J, off, w) + flat_table(off) unless ``_pack`` says otherwise."""
    name = NAME

    def __init__(self, params, n_types: int, column: str | None = None):
        self.params = params
        self.n_types = n_types
        self.column = column or self.name

    def _neighbourhood(self, sim):
        """(offsets, weights): 1, or 1/distance with WeightEnergyByDistance (on the hexagonal
        lattice the offsets are per parity class (k, 6, 3) and the distances CompuCell3D's
        float32 hex lengths, equal for row k in every class)."""
        off = sim.neighbor_offsets(self.params.neighbor_order)
        w = np.ones(len(off))
        if getattr(self.params, "weight_by_distance", False):
            if off.ndim == 3:
                from cpm.hex_lattice import distances
                lat = sim.lattice
                d = distances(self.params.neighbor_order, lat.dims, tuple(bool(p) for p in lat.periodic_arr))
                w = 1.0 / d[:, 0].astype(np.float64)
            else:
                w = 1.0 / np.sqrt((off.astype(np.float64) ** 2).sum(axis=1))
        return off, w

    def _pack(self, sim) -> tuple:
        off, w = self._neighbourhood(sim)
        return (type_table(self.params.energies, self.n_types), off, w) + flat_table(off, sim.lattice.dims)

    def kernel(self, sim) -> TermKernel:
        self.P = self._pack(sim)
        return TermKernel(self.column, type(self).__module__, "delta", self.P, total=self.total, owner=self)

    @staticmethod
    def _counted(a, b, same):
        """The ordered neighbour pairs the term counts (Contact: distinct cells, not one cluster)."""
        return (a != b) & ~same

    def total(self, sim) -> float:
        J, off, w = self.P[:3]
        a, b, k, same = cluster_pairs(sim, off)
        ci = sim.cells.ci
        m = self._counted(a, b, same)
        return float((J[ci[a[m], TYPE], ci[b[m], TYPE]] * w[k[m]]).sum() / 2.0)   # unordered pairs seen twice


# the generic kernel's slot(s) for this term (cpm/kernels/generic.py): the params tuple's numba type
PARAMS_TYPE = ((F8, 2), (I8, 2), (F8, 1), (I8, 1), (I8, 1))     # numba type of P (also ContactInternal's)
GENERIC_SLOTS = (Slot(__name__, "delta", PARAMS_TYPE),)


def make_term(p, sim) -> ContactTerm:
    """The term of PluginSpec ``p`` (its descriptor: cpm/model/plugins/)."""
    return ContactTerm(p.params, sim.n_types, column=p.xml_name or "Contact")
