"""ContactLocalFlex: Contact with a contact energy per pair of neighbouring cells (CompuCell3D
``plugins/ContactLocalFlex``), written on the pair template (cpm/kernels/pair.py).

The XML is Contact's (``<Energy Type1= Type2=>``, NeighborOrder/Depth, WeightEnergyByDistance)
and so is the neighbour loop (pairs of two cells of one cluster skipped, each pair divided by
its distance with WeightEnergyByDistance).  The pair energy of cells a, b, with c the
non-Medium one of the two and n the other, is c's own entry for n if c holds one, else the type
table J(τa, τb) (``defaultContactEnergy``).

Entries, as CompuCell3D keeps them (``ContactLocalFlexData`` sets): every cell holds one entry
(neighbour, J) per cell it touches, Medium included, where "touches" is NeighborTracker's
first-order common surface > 0.  After every copy the entries of the copy's new and old cell
(only those two) are re-synchronised with their neighbours: a new neighbour gets an entry with
the type table's value of that moment, an entry of a cell no longer touched is dropped, every
other entry keeps its value (what Python set it to).  So a cell's entries go stale while it
does not change, and ``setContactEnergy`` changes the type table only: existing entries keep
their values.  Python reads and changes entries through
``getContactDataContainerAccessorPtr().get(cell.extraAttribPtr).contactDataContainer``.

Storage: fixed-width per-cell rows (``W`` entries; widened in ``before_sweep`` when a row is
half full, a row that overflows inside a sweep is an error): the entries ``nb``/``Jl``/``cnt``
and the NeighborTracker common-surface counts ``tn``/``ta``/``tcnt`` (cell ids, Medium = 0).
"""
from __future__ import annotations

import numpy as np

from cpm.cells import TYPE
from cpm.energy.cell_vectors import VectorContactTerm
from cpm.kernels.generic import Slot, F8, I8
from cpm.kernels.jit import hot, term
from cpm.kernels.pair import OTHER_CLUSTERS, pair_delta
from cpm.kernels.state import CI, DIMS, FIELD, PERIODIC
from cpm.neighbors import flat_table, interior, neighbor_at, offsets as neighbor_offsets

NAME = "ContactLocalFlex"
WIDTH = 16                 # initial entries per cell; doubled in before_sweep when a row is half full
P_NB, P_JL, P_CNT, P_TN, P_TA, P_TCNT, P_JT, P_OFF, P_DIST, P_FLAT, P_MARGIN, P_OFF1, P_FLAT1, P_MARGIN1, \
    P_FLAGS = range(15)


@hot
def find(rows, cnt, c, n):
    """Position of ``n`` among the first cnt[c] entries of rows[c], or -1."""
    for i in range(cnt[c]):
        if rows[c, i] == n:
            return i
    return -1


@term
def pair(a, b, ta, tb, same, k, ci, pp):
    """c's entry for n (c the non-Medium cell of a, b), else J(τa, τb); / dist[k].
    pp = (nb, Jl, cnt, Jt, dist)."""
    nb, Jl, cnt, Jt, dist = pp
    c, n = a, b
    if a == 0:
        c, n = b, a
    i = find(nb, cnt, c, n)
    if i >= 0:
        return Jl[c, i] / dist[k]
    return Jt[ta, tb] / dist[k]


@term
def delta(idx, x, y, z, new, old, S, P):
    return pair_delta(idx, x, y, z, new, old, S[FIELD], S[DIMS], S[PERIODIC], S[CI], P[P_OFF], P[P_FLAT],
                      P[P_MARGIN], OTHER_CLUSTERS, pair, (P[P_NB], P[P_JL], P[P_CNT], P[P_JT], P[P_DIST]))


@hot
def track(c, n, d, tn, ta, tcnt, flags):
    """NeighborTracker: add d (±1) to the common surface of cell c with n; drop it at 0."""
    m = tcnt[c]
    for i in range(m):
        if tn[c, i] == n:
            v = ta[c, i] + d
            if v == 0:
                tn[c, i] = tn[c, m - 1]
                ta[c, i] = ta[c, m - 1]
                tcnt[c] = m - 1
            else:
                ta[c, i] = v
            return
    if d > 0:
        if m == tn.shape[1]:
            flags[0] = 1                     # row full: reported by before_sweep / after the sweep
            return
        tn[c, m] = n
        ta[c, m] = d
        tcnt[c] = m + 1


@hot
def sync(c, ci, nb, Jl, cnt, tn, tcnt, Jt, flags):
    """``updateContactEnergyData(c)``: an entry (type-table J) for each new neighbour, then drop
    the entries of cells c no longer touches; the others keep their values."""
    for i in range(tcnt[c]):
        n = tn[c, i]
        if find(nb, cnt, c, n) < 0:
            m = cnt[c]
            if m == nb.shape[1]:
                flags[0] = 1
                continue
            nb[c, m] = n
            Jl[c, m] = Jt[ci[n, TYPE], ci[c, TYPE]]
            cnt[c] = m + 1
    j = 0
    while j < cnt[c]:
        if find(tn, tcnt, c, nb[c, j]) >= 0:
            j += 1
        else:
            m = cnt[c] - 1
            nb[c, j] = nb[c, m]
            Jl[c, j] = Jl[c, m]
            cnt[c] = m


@hot
def touch(c, s, d, tn, ta, tcnt, flags):
    """Common surface of c and s changes by d, in both cells' sets (Medium, 0, keeps no set)."""
    if c != 0:
        track(c, s, d, tn, ta, tcnt, flags)
    if s != 0:
        track(s, c, d, tn, ta, tcnt, flags)


@hot
def track_surfaces(idx, x, y, z, new, old, field, dims, per, off1, flat1, margin1, tn, ta, tcnt, flags):
    """NeighborTracker's common surfaces after the copy old -> new at idx (field already holds new),
    over the first-order offsets off1: the same final counts as CompuCell3D's old-then-new loops
    (ContactLocalFlex and Viscosity keep these sets)."""
    inner = interior(x, y, z, margin1, dims)
    for k in range(off1.shape[0]):
        q = neighbor_at(idx, x, y, z, k, off1, flat1, inner, dims, per)
        if q < 0:
            continue
        s = field[q]
        if s != old:
            touch(old, s, -1, tn, ta, tcnt, flags)
        if s != new:
            touch(new, s, 1, tn, ta, tcnt, flags)


@hot
def after(idx, x, y, z, new, old, S, P):
    """After the copy old → new at idx (field already holds new): NeighborTracker's common
    surfaces (the same final counts as CompuCell3D's old-then-new loops; rows are unordered
    sets), then the entries of new and old."""
    field, dims, per, ci, tn, ta, tcnt = S[FIELD], S[DIMS], S[PERIODIC], S[CI], P[P_TN], P[P_TA], P[P_TCNT]
    flags, off1, flat1 = P[P_FLAGS], P[P_OFF1], P[P_FLAT1]
    track_surfaces(idx, x, y, z, new, old, field, dims, per, off1, flat1, P[P_MARGIN1], tn, ta, tcnt, flags)
    nb = P[P_NB]
    Jl = P[P_JL]
    cnt = P[P_CNT]
    Jt = P[P_JT]
    if new != 0:
        sync(new, ci, nb, Jl, cnt, tn, tcnt, Jt, flags)
    if old != 0:
        sync(old, ci, nb, Jl, cnt, tn, tcnt, Jt, flags)


def _widened(a: np.ndarray, rows: int, width: int, fill) -> np.ndarray:
    out = np.full((rows, width), fill, dtype=a.dtype)
    out[: a.shape[0], : a.shape[1]] = a
    return out


def _grown(a: np.ndarray, rows: int) -> np.ndarray:
    out = np.zeros(rows, dtype=a.dtype)
    out[: a.shape[0]] = a
    return out


class ContactLocalFlexTerm(VectorContactTerm):
    """The neighbourhood, re-packing and the total over neighbour pairs are VectorContactTerm's
    (its per-cell float vectors are unused here: one zero column)."""
    name = NAME
    hooks = VectorContactTerm.hooks | frozenset({"before_sweep", "resize"})

    def __init__(self, params, sim, column: str = NAME):
        super().__init__(params, sim, min_width=1, default_length=0, column=column)
        nt = sim.n_types
        self.Jt = np.zeros((nt, nt), dtype=np.float64)
        for (a, b), v in params.energies.items():
            self.Jt[a, b] = v
            self.Jt[b, a] = v
        self.off1 = neighbor_offsets(1, sim.lattice.dims).astype(np.int64)       # NeighborTracker: first order
        self.flat1, self.margin1 = flat_table(self.off1, sim.lattice.dims)
        cap = max(int(sim.cells.capacity), 1)
        self.nb = np.full((cap, WIDTH), -1, dtype=np.int64)
        self.Jl = np.zeros((cap, WIDTH), dtype=np.float64)
        self.cnt = np.zeros(cap, dtype=np.int64)
        self.tn = np.full((cap, WIDTH), -1, dtype=np.int64)
        self.ta = np.zeros((cap, WIDTH), dtype=np.int64)
        self.tcnt = np.zeros(cap, dtype=np.int64)
        self.flags = np.zeros(1, dtype=np.int64)

    # ---------------------------------------------------------------- kernel parameters
    def _pack(self):
        return (self.nb, self.Jl, self.cnt, self.tn, self.ta, self.tcnt, self.Jt, self.off, self.dist, self.flat,
                self.margin, self.off1, self.flat1, self.margin1, self.flags)

    def kernel(self, sim):
        tk = super().kernel(sim)
        tk.after = "after"
        return tk

    def _reshape(self, rows: int, width: int) -> None:
        self.nb = _widened(self.nb, rows, width, -1)
        self.Jl = _widened(self.Jl, rows, width, 0.0)
        self.tn = _widened(self.tn, rows, width, -1)
        self.ta = _widened(self.ta, rows, width, 0)
        self.cnt = _grown(self.cnt, rows)
        self.tcnt = _grown(self.tcnt, rows)

    def resize(self, sim):
        """Simulation._on_cells_grown: the cell table grew (the caller refreshes params)."""
        self._reshape(max(int(sim.cells.capacity), self.nb.shape[0]), self.nb.shape[1])
        return super().resize(sim)

    def before_sweep(self, sim):
        """Check no row overflowed, and widen the rows while every cell has room to double."""
        if self.flags[0]:
            raise RuntimeError(f"ContactLocalFlex: a cell touched more than {self.nb.shape[1]} cells within one "
                               "kernel call; its neighbour entries are incomplete (a cpm limit, not CompuCell3D's)")
        w = self.nb.shape[1]
        if max(int(self.cnt.max(initial=0)), int(self.tcnt.max(initial=0))) * 2 > w:
            self._reshape(self.nb.shape[0], 2 * w)
            self.repack()

    # ---------------------------------------------------------------- reference energies (Python)
    def pair_energy(self, a: int, b: int, values=None) -> float:
        """``contactEnergy(a, b)`` without distance weighting (``values``: unused)."""
        c, n = (a, b) if a != 0 else (b, a)
        for i in range(int(self.cnt[c])):
            if int(self.nb[c, i]) == n:
                return float(self.Jl[c, i])
        ci = self.sim.cells.ci
        return float(self.Jt[int(ci[a, TYPE]), int(ci[b, TYPE])])

    # ---------------------------------------------------------------- entries (for the plugin facade)
    def entries(self, c: int) -> list[tuple[int, float]]:
        """(neighbour id, J) of cell c's entries, by neighbour id."""
        return sorted((int(self.nb[c, i]), float(self.Jl[c, i])) for i in range(int(self.cnt[c])))

    def entry_index(self, c: int, n: int) -> int:
        for i in range(int(self.cnt[c])):
            if int(self.nb[c, i]) == n:
                return i
        return -1


# the generic kernel's slot(s) for this term (cpm/kernels/generic.py): the params tuple's numba type
GENERIC_SLOTS = (Slot(__name__, "delta", ((I8, 2), (F8, 2), (I8, 1), (I8, 2), (I8, 2), (I8, 1), (F8, 2), (I8, 2),
                                         (F8, 1), (I8, 1), (I8, 1), (I8, 2), (I8, 1), (I8, 1), (I8, 1)),
                      after="after"),)


def make_term(p, sim) -> ContactLocalFlexTerm:
    """The term of PluginSpec ``p`` (its descriptor: cpm/model/plugins/)."""
    return ContactLocalFlexTerm(p.params, sim, column=p.xml_name or "ContactLocalFlex")
