"""BoundaryMonitor: CompuCell3D's per-site boundary flags, kept on every pixel write.

``boundary[site]`` (uint8, flat index as the lattice) is 1 when the site is a boundary site:
some valid first-order neighbour (in the lattice, or wrapped on a periodic axis) holds a
different cell (Medium counts as a cell here, so Medium sites next to cells are boundary
sites too); else 0.  CompuCell3D's field3DChange, run after every write of a site ``pt`` with a
cell different from the one it had: ``pt`` is 1 iff a neighbour differs from the new cell, and
every neighbour ``n`` of ``pt`` is recomputed the same way from its own neighbours (the loop
stops at the first difference).  Only those sites can change status, and the array starts at
0 on the all-Medium lattice before the initializers (whose writes pass here too), so the
array always equals that rule applied to the lattice (tests/trackers/test_boundary_monitor.py
checks it after random copies).  Kept in ``after`` (inside ``set_pixel``, after the trackers:
the lattice holds the new cell).

Not reproduced: CompuCell3D's shift of the array on a lattice resize (resize_and_shift_lattice
is not supported with BoundaryMonitor: the array would keep the old size).

No energy: the term takes no part in ΔE (``in_sum`` False, no column in traces).  Python:
``self.boundaryMonitorPlugin.getBoundaryArray().get(pt)`` (steppables/facades/boundary_monitor.py).
"""
from __future__ import annotations

import numpy as np

from cpm.energy.term import Term
from cpm.kernels.compose import TermKernel
from cpm.kernels.jit import hot
from cpm.kernels.state import DIMS, FIELD, PERIODIC
from cpm.neighbors import neighbor_index
from cpm.neighbors import offsets as neighbor_offsets

NAME = "BoundaryMonitor"


@hot
def _differs(q, qx, qy, qz, field, dims, per, off):
    """Whether some valid first-order neighbour of site q = (qx, qy, qz) holds another cell."""
    c = field[q]
    for k in range(off.shape[0]):
        r = neighbor_index(qx, qy, qz, off[k, 0], off[k, 1], off[k, 2], dims[0], dims[1], dims[2],
                           per[0], per[1], per[2])
        if r >= 0 and field[r] != c:
            return True
    return False


@hot
def after(idx, x, y, z, new, old, S, P):
    """The site written (now ``new``) and its first-order neighbours get their status anew."""
    field, dims, per = S[FIELD], S[DIMS], S[PERIODIC]
    boundary, off = P[0], P[1]
    nx = dims[0]
    ny = dims[1]
    boundary[idx] = 1 if _differs(idx, x, y, z, field, dims, per, off) else 0
    for k in range(off.shape[0]):
        q = neighbor_index(x, y, z, off[k, 0], off[k, 1], off[k, 2], nx, ny, dims[2], per[0], per[1], per[2])
        if q < 0:
            continue
        qx = q % nx
        qy = (q // nx) % ny
        qz = q // (nx * ny)
        boundary[q] = 1 if _differs(q, qx, qy, qz, field, dims, per, off) else 0


@hot
def delta(idx, x, y, z, new, old, S, P):
    """No energy (never called: the term is not in the sum)."""
    return 0.0


class BoundaryMonitorTerm(Term):
    name = NAME

    def __init__(self, sim):
        lat = sim.lattice
        self.sim_dims = tuple(int(d) for d in lat.dims)
        self.boundary = np.zeros(lat.n_sites, dtype=np.uint8)      # all Medium: no boundary
        self.offsets = neighbor_offsets(1, lat.dims, lat.periodic_arr).astype(np.int64)

    def kernel(self, sim) -> TermKernel:
        self.P = (self.boundary, self.offsets)
        return TermKernel(NAME, __name__, "delta", self.P, after="after", total=None, owner=self, in_sum=False)


# no generic-kernel slot: a model with this term runs on its specialised kernel
GENERIC_SLOTS = ()


def make_term(p, sim) -> BoundaryMonitorTerm:
    """The tracker of PluginSpec ``p`` (its descriptor: cpm/model/plugins/)."""
    return BoundaryMonitorTerm(sim)
