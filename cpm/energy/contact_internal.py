"""ContactInternal: E = Σ_{unordered neighbour pairs} Jint(τp, τq) [σp ≠ σq, both cells, same cluster].

The adhesion between compartments of one cell (cells sharing a clusterId), which
Contact leaves out.  Medium never takes part.  Own neighbour order (default 1);
``WeightEnergyByDistance`` divides each pair by its distance, as CompuCell3D's
ContactInternal does.
"""
from __future__ import annotations

from cpm.energy.contact import ContactTerm, pair
from cpm.kernels.generic import Slot
from cpm.energy.contact import PARAMS_TYPE
from cpm.kernels.jit import term
from cpm.kernels.pair import SAME_CLUSTER, pair_delta
from cpm.kernels.state import CI, DIMS, FIELD, PERIODIC

NAME = "ContactInternal"


@term
def delta(idx, x, y, z, new, old, S, P):
    return pair_delta(idx, x, y, z, new, old, S[FIELD], S[DIMS], S[PERIODIC], S[CI], P[1], P[3], P[4],
                      SAME_CLUSTER, pair, (P[0], P[2]))


class ContactInternalTerm(ContactTerm):
    """P = (Jint, off, w) + flat_table(off); the pair function is Contact's (J · w[k])."""
    name = NAME

    @staticmethod
    def _counted(a, b, same):
        return same


# the generic kernel's slot(s) for this term (cpm/kernels/generic.py): the params tuple's numba type
GENERIC_SLOTS = (Slot(__name__, "delta", PARAMS_TYPE),)


def make_term(p, sim) -> ContactInternalTerm:
    """The term of PluginSpec ``p`` (its descriptor: cpm/model/plugins/)."""
    return ContactInternalTerm(p.params, sim.n_types)
