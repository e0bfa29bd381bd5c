"""ConnectivityGlobal: a hard constraint keeping cells connected (CompuCell3D's
``ConnectivityGlobalPlugin``, registered with ``registerConnectivityConstraint``).

It is not an energy term: Potts evaluates it only for a copy that passed the Metropolis
test, and vetoes the copy when the value is non-zero (the kernel template does this through
``constraint_energy``).  CompuCell3D's TestOutputGenerate also writes the value for every
recorded attempt, in the trace's last column ``Connectivity``; the value is the number of
violated checks below (each counts 1.0), so it is 0, 1, 2 (or 3).

A cell is subject to the constraint when its ``connectivityOn`` flag is set (``ci`` column
CONN_ON) or its type has a non-zero ``<Penalty Type=...>`` / a ``<ConnectivityOn Type=.../>``
entry.  Connectivity is through 1st-order neighbours (4 in 2D, 6 in 3D).

Legacy algorithm (default):
  - precheck (unless ``<DoNotPrecheckConnectivity/>``): a subject cell that is already
    fragmented is exempt (breadth-first count from one of its pixels ≠ its volume);
  - new: the pixel plus new's pixels must be connected (count from tgt through new's
    pixels = V_new + 1), else +1;
  - new is Medium: tgt must have a 1st-order Medium neighbour, else +1 for old (a hole);
  - old: from the first 1st-order neighbour of tgt (index order) that belongs to old, count
    old's pixels without tgt; ≠ V_old − 1 → +1 (no such neighbour: count 0, so only a
    1-pixel cell may vanish).
``<FastAlgorithm/>``: a local test in the 3×3 (2D) or 3×3×3 (3D) block around tgt: the
cell's pixels there (plus tgt for new, which must then touch new through a 1st-order
neighbour) must be connected among themselves through 1st-order neighbours; otherwise +1
for that cell (if subject).  An old cell without pixels in the block passes.

Legacy per-cell strength (``term.strength``; CompuCell3D's ``setConnectivityStrength(cell, s)`` is its facade,
steppables/facades/connectivity_global.py): with the legacy algorithm a cell
that is neither ``connectivityOn`` nor on by type but has a non-zero strength is subject as
the *losing* cell, its violations counting ``s`` instead of 1 (CompuCell3D never reads the
strength of the gaining cell; FastAlgorithm ignores it).
"""
from __future__ import annotations

import numpy as np

from cpm.kernels.jit import hot

from cpm.cells import CONN_ON, TYPE, VOLUME
from cpm.kernels.compose import TermKernel
from cpm.energy.term import Term
from cpm.kernels.generic import Slot, F8, I4, I8
from cpm.kernels.state import CI, COPY_OFF, DIMS, FIELD, PERIODIC
from cpm.neighbors import neighbor_index
from cpm.neighbors import offsets as neighbor_offsets

NAME = "ConnectivityGlobal"
_STAMP_MAX = 2 ** 31 - 2


@hot
def _next_stamp(P):
    st = P[5]
    s = st[0] + 1
    if s >= _STAMP_MAX:
        P[3][:] = 0
        s = 1
    st[0] = s
    return s


@hot
def bfs_count(start, cell, skip, S, first, mark, queue, stamp):
    """Pixels reached from ``start`` through 1st-order neighbours owned by ``cell`` (never
    entering ``skip``), ``start`` included."""
    field, dims, per = S[FIELD], S[DIMS], S[PERIODIC]
    nx = dims[0]
    ny = dims[1]
    mark[start] = stamp
    queue[0] = start
    head = 0
    tail = 1
    while head < tail:
        p = queue[head]
        head += 1
        x = p % nx
        y = (p // nx) % ny
        z = p // (nx * ny)
        for k in range(first.shape[0]):
            q = neighbor_index(x, y, z, first[k, 0], first[k, 1], first[k, 2], nx, ny, dims[2],
                               per[0], per[1], per[2])
            if q < 0 or q == skip or field[q] != cell or mark[q] == stamp:
                continue
            mark[q] = stamp
            queue[tail] = q
            tail += 1
    return tail


@hot
def _subject(c, ci, by_type):
    if c == 0:
        return False
    return ci[c, CONN_ON] != 0 or by_type[ci[c, TYPE]] != 0.0


@hot
def _first_neighbor_of(idx, cell, S, offs):
    field, dims, per = S[FIELD], S[DIMS], S[PERIODIC]
    nx = dims[0]
    ny = dims[1]
    x = idx % nx
    y = (idx // nx) % ny
    z = idx // (nx * ny)
    for k in range(offs.shape[0]):
        q = neighbor_index(x, y, z, offs[k, 0], offs[k, 1], offs[k, 2], nx, ny, dims[2],
                           per[0], per[1], per[2])
        if q >= 0 and field[q] == cell:
            return q
    return -1


@hot
def _fragmented(cell, seed, S, P):
    stamp = _next_stamp(P)
    n = bfs_count(seed, cell, -1, S, P[2], P[3], P[4], stamp)
    return n != S[CI][cell, VOLUME]


@hot
def constraint_legacy(idx, new, old, S, P):
    ci, field, by_type, g, first = S[CI], S[FIELD], P[0], P[1], P[2]
    sub_old = _subject(old, ci, by_type)
    pen_old = 1.0
    if old != 0 and ci[old, CONN_ON] == 0:
        st = P[7][old]
        if st != 0.0:
            sub_old = True
            pen_old = st
    sub_new = _subject(new, ci, by_type)
    old_frag = False
    new_frag = False
    if g[1] == 0:
        if sub_old:
            old_frag = _fragmented(old, idx, S, P)
        if sub_new:
            # CompuCell3D starts from the copy source; any pixel of new gives the same answer
            seed = _first_neighbor_of(idx, new, S, S[COPY_OFF])
            if seed < 0:
                for p in range(field.shape[0]):
                    if field[p] == new:
                        seed = p
                        break
            if seed >= 0:
                new_frag = _fragmented(new, seed, S, P)
    pen = 0.0
    if sub_new and not new_frag:
        stamp = _next_stamp(P)
        n = bfs_count(idx, new, -1, S, first, P[3], P[4], stamp)
        if n != ci[new, VOLUME] + 1:
            pen += 1.0
    if sub_old and not old_frag:
        if new == 0 and _first_neighbor_of(idx, 0, S, first) < 0:
            pen += pen_old
        start = _first_neighbor_of(idx, old, S, first)
        n = 0
        if start >= 0:
            stamp = _next_stamp(P)
            n = bfs_count(start, old, idx, S, first, P[3], P[4], stamp)
        if n != ci[old, VOLUME] - 1:
            pen += pen_old
    return pen


@hot
def local_connected(idx, cell, add_pt, S, first, local):
    """CompuCell3D's ``check_local_connectivity`` (FastAlgorithm)."""
    field, dims, per = S[FIELD], S[DIMS], S[PERIODIC]
    nx = dims[0]
    ny = dims[1]
    nz = dims[2]
    x = idx % nx
    y = (idx // nx) % ny
    z = idx // (nx * ny)
    members = np.empty(local.shape[0] + 1, dtype=np.int64)
    n = 0
    for k in range(local.shape[0]):
        q = neighbor_index(x, y, z, local[k, 0], local[k, 1], local[k, 2], nx, ny, nz, per[0], per[1], per[2])
        if q < 0 or field[q] != cell:
            continue
        dup = False
        for j in range(n):
            if members[j] == q:
                dup = True
                break
        if not dup:
            members[n] = q
            n += 1
    if add_pt:
        if _first_neighbor_of(idx, cell, S, first) < 0:
            return False
        members[n] = idx
        n += 1
    if n == 0:
        return True
    seen = np.zeros(n, dtype=np.uint8)
    queue = np.empty(n, dtype=np.int64)
    seen[0] = 1
    queue[0] = 0
    head = 0
    tail = 1
    while head < tail:
        p = members[queue[head]]
        head += 1
        px = p % nx
        py = (p // nx) % ny
        pz = p // (nx * ny)
        for k in range(first.shape[0]):
            q = neighbor_index(px, py, pz, first[k, 0], first[k, 1], first[k, 2], nx, ny, nz,
                               per[0], per[1], per[2])
            if q < 0:
                continue
            for j in range(n):
                if members[j] == q and seen[j] == 0:
                    seen[j] = 1
                    queue[tail] = j
                    tail += 1
    return tail == n


@hot
def constraint_fast(idx, new, old, S, P):
    ci, by_type, first, local = S[CI], P[0], P[2], P[6]
    pen = 0.0
    if new != 0:
        if not local_connected(idx, new, True, S, first, local) and _subject(new, ci, by_type):
            pen += 1.0
    if old != 0:
        if not local_connected(idx, old, False, S, first, local) and _subject(old, ci, by_type):
            pen += 1.0
    return pen


@hot
def delta(idx, x, y, z, new, old, S, P):
    return 0.0


class ConnectivityGlobalTerm(Term):
    """The constraint; ``name`` is used only in messages (the trace column is "Connectivity")."""
    name = NAME
    hooks = frozenset({"resize"})

    def __init__(self, params, n_types: int, dims, n_sites: int):
        self.params = params
        self.n_types = n_types
        by_type = np.zeros(n_types, dtype=np.float64)
        fast = False
        no_pre = False
        if params is not None:
            for t, v in params.by_type.items():
                by_type[t] = abs(float(v))
            fast = bool(params.fast)
            no_pre = bool(params.do_not_precheck)
        self.by_type = by_type
        self.fast = fast
        self.g = np.array([1 if fast else 0, 1 if no_pre else 0], dtype=np.int64)
        self.first = neighbor_offsets(1, dims).astype(np.int64)
        flat = any(d == 1 for d in dims)
        self.local = neighbor_offsets(2 if flat else 3, dims).astype(np.int64)
        self.mark = np.zeros(n_sites if not fast else 1, dtype=np.int32)
        self.queue = np.zeros(n_sites if not fast else 1, dtype=np.int64)
        self.stamp = np.zeros(1, dtype=np.int64)

    def kernel(self, sim) -> TermKernel:
        self.sim = sim
        self.strength = np.zeros(sim.cells.capacity, dtype=np.float64)
        self.P = (self.by_type, self.g, self.first, self.mark, self.queue, self.stamp, self.local,
                  self.strength)
        fn = "constraint_fast" if self.fast else "constraint_legacy"
        return TermKernel(NAME, __name__, "delta", self.P, constraint=fn, in_sum=False,
                          total=None, owner=self)

    def resize(self, sim):
        if self.strength.shape[0] < sim.cells.capacity:
            st = np.zeros(sim.cells.capacity, dtype=np.float64)
            st[: self.strength.shape[0]] = self.strength
            self.strength = st
            self.P = self.P[:7] + (st,)
        return self.P

    # Python side
    def is_subject(self, sim, cell_id: int) -> bool:
        """connectivityOn or on by type (the legacy strength aside)."""
        return bool(_subject(int(cell_id), sim.cells.ci, self.by_type))


# the generic kernel's slot(s) for this term (cpm/kernels/generic.py): the params tuple's numba type
_P = ((F8, 1), (I8, 1), (I8, 2), (I4, 1), (I8, 1), (I8, 1), (I8, 2), (F8, 1))
GENERIC_SLOTS = (Slot(__name__, "delta", _P, constraint="constraint_fast", in_sum=False),
                 Slot(__name__, "delta", _P, constraint="constraint_legacy", in_sum=False))


def make_term(p, sim) -> ConnectivityGlobalTerm:
    """The term of PluginSpec ``p`` (its descriptor: cpm/model/plugins/)."""
    return ConnectivityGlobalTerm(p.params, sim.n_types, sim.lattice.dims, sim.lattice.n_sites)
