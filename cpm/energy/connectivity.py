"""Connectivity (2D, local): a soft penalty against locally splitting a cell (cc3d-semantics §4.7).

An ordinary energy term (CSV column "Connectivity").  For the copy tgt: old → new:

- old is Medium → 0;
- rule 1: no 1st-order neighbour of tgt (NoFlux-invalid ones skipped) belongs to new →
  penalty;
- rule 2: walk the 8 pixels around tgt in CompuCell3D's ring order (for z = 1:
  (0,−1) (−1,−1) (−1,0) (−1,+1) (0,+1) (+1,+1) (+1,0) (+1,−1); the same ring in the y–z or
  x–z plane when x = 1 or y = 1) and count the i in 0..7 with
  (σ(n_i) == old or σ(n_{i+1}) == old) and σ(n_i) ≠ σ(n_{i+1}); the copy costs nothing iff
  the count is exactly 2 (old's ring pixels form one contiguous arc), else penalty.
  A ring position outside a NoFlux lattice keeps CompuCell3D's default point (0,0,0), so
  the cell at the origin is read there (a CompuCell3D quirk at the edges, reproduced).

The penalty is the XML ``<Penalty>`` for projects of CompuCell3D < 4.7 and the constant 64
from 4.7 on (``Semantics.connectivity_fixed_penalty``); ``ConnectivityTerm(penalty=...)``
or ``set_penalty`` overrides either at any time (no recompilation).  The plugin exists only
for 2D lattices: one dimension must be 1.
"""
from __future__ import annotations

import numpy as np

from cpm.kernels.jit import hot, term

from cpm.kernels.compose import TermKernel
from cpm.energy.term import Term
from cpm.kernels.generic import Slot, F8, I8
from cpm.kernels.state import DIMS, FIELD, PERIODIC
from cpm.neighbors import flat_table, interior, neighbor_at
from cpm.neighbors import offsets as neighbor_offsets

NAME = "Connectivity"
FIXED_PENALTY = 64.0

# ring offsets in CompuCell3D's order for each flat axis (the axis of size 1)
_RINGS = {
    2: [(0, -1, 0), (-1, -1, 0), (-1, 0, 0), (-1, 1, 0), (0, 1, 0), (1, 1, 0), (1, 0, 0), (1, -1, 0)],
    1: [(0, 0, -1), (-1, 0, -1), (-1, 0, 0), (-1, 0, 1), (0, 0, 1), (1, 0, 1), (1, 0, 0), (1, 0, -1)],
    0: [(0, 0, -1), (0, -1, -1), (0, -1, 0), (0, -1, 1), (0, 0, 1), (0, 1, 1), (0, 1, 0), (0, 1, -1)],
}


def ring_offsets(dims) -> np.ndarray:
    """The 8-ring in CompuCell3D's order for a 2D lattice (raises for 3D)."""
    nx, ny, nz = dims
    if nx > 1 and ny > 1 and nz > 1:
        raise ValueError(f"the Connectivity plugin works only on 2D lattices (one dimension equal to 1); "
                         f"this lattice is {nx}x{ny}x{nz}. Use ConnectivityGlobal in 3D")
    # CompuCell3D tests x == 1, then y == 1, then z == 1, each overwriting the previous choice
    axis = 2 if nz == 1 else (1 if ny == 1 else 0)
    return np.array(_RINGS[axis], dtype=np.int64)


@hot
def violates(idx, x, y, z, new, old, S, P):
    """True when CompuCell3D's Connectivity plugin would charge its penalty (old != Medium).
    Away from the lattice edges (``interior``) neighbours are idx + a flat offset, else
    ``neighbor_index`` (-1 outside a NoFlux lattice: skipped in rule 1, the origin's cell in
    the ring)."""
    field, dims, per, ring, first, ring_flat = S[FIELD], S[DIMS], S[PERIODIC], P[1], P[2], P[3]
    first_flat = P[4]
    inner = interior(x, y, z, P[5], dims)
    touch = False
    for k in range(first.shape[0]):
        q = neighbor_at(idx, x, y, z, k, first, first_flat, inner, dims, per)
        if q >= 0 and field[q] == new:
            touch = True
            break
    if not touch:
        return True
    s0 = 0
    prev = 0
    count = 0
    for i in range(9):
        if i == 8:
            s = s0
        else:
            q = neighbor_at(idx, x, y, z, i, ring, ring_flat, inner, dims, per)
            s = field[q] if q >= 0 else field[0]
            if i == 0:
                s0 = s
        if i > 0 and (prev == old or s == old) and prev != s:
            count += 1
        prev = s
    return count != 2


@term
def delta(idx, x, y, z, new, old, S, P):
    if old == 0:
        return 0.0
    if violates(idx, x, y, z, new, old, S, P):
        return P[0][0]
    return 0.0


class ConnectivityTerm(Term):
    name = NAME

    def __init__(self, params, dims, fixed_penalty: bool, penalty=None, column: str = NAME):
        self.params = params
        self.column = column
        self.ring = ring_offsets(dims)
        self.first = neighbor_offsets(1, dims).astype(np.int64)
        if penalty is None:
            if fixed_penalty:
                penalty = FIXED_PENALTY
            else:
                penalty = None if params is None else params.penalty
                if penalty is None:
                    raise ValueError("Connectivity needs <Penalty> for CompuCell3D versions before 4.7 "
                                     "(from 4.7 on it adds a fixed 64)")
        self.pen = np.array([float(penalty)], dtype=np.float64)

    @property
    def penalty(self) -> float:
        return float(self.pen[0])

    def set_penalty(self, value: float) -> None:
        """Change the penalty of a running simulation (read by the kernel at every attempt)."""
        self.pen[0] = float(value)

    def kernel(self, sim) -> TermKernel:
        dims = sim.lattice.dims
        ring_flat, margin = flat_table(self.ring, dims)
        first_flat, _ = flat_table(self.first, dims)     # first ⊂ ring: the ring's margin covers both
        self.P = (self.pen, self.ring, self.first, ring_flat, first_flat, margin)
        return TermKernel(self.column, __name__, "delta", self.P, total=None, owner=self)


# the generic kernel's slot(s) for this term (cpm/kernels/generic.py): the params tuple's numba type
GENERIC_SLOTS = (Slot(__name__, "delta", ((F8, 1), (I8, 2), (I8, 2), (I8, 1), (I8, 1), (I8, 1))),)


def make_term(p, sim) -> ConnectivityTerm:
    """The term of PluginSpec ``p`` (its descriptor: cpm/model/plugins/)."""
    return ConnectivityTerm(p.params, sim.lattice.dims, sim.semantics.connectivity_fixed_penalty,
                            penalty=getattr(p.params, "override", None))
