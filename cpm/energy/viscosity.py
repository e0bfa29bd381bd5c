"""Viscosity (CompuCell3D ``plugins/Viscosity``): friction between touching cells whose centres
move at different velocities.  0 before MCS 100, as CompuCell3D (``sim->getStep() < 100``).

For touching cells a, b with common surface A (NeighborTracker: first-order pixel pairs), centre
distance vector d = C_a − C_b and velocity difference w = u_a − u_b,

    e(A, w, d) = A (w_x² √(d_y² + d_z²) + w_y² √(d_z² + d_x²) + w_z² √(d_x² + d_y²)) / |d|³

with u_c = C_c − C_c^prev (COM now minus COMPrev, the COM before c's last change: CenterOfMass's
xCOMPrev; a frozen cell's is its COM after the change), all differences minimum-image
(``distanceVectorCoordinatesInvariant``).  ΔE of the copy new → p (now old) is λ times:

    − Σ_{n ∈ nb(old)} e(A, u_old − u_n, C_old − C_n)
    − Σ_{n ∈ nb(new), n ≠ old} e(A, u_new − u_n, C_new − C_n)
    + Σ_{n ∈ nb(old)} e(A', C'_old − C_old − u'_n, C'_old − C'_n)     u'_n = u_n, C'_n = C_n;
                                                     for n = new: C'_new − C_new and C'_new
    + Σ_{n ∈ nb(new), n ≠ old} e(A'', C'_new − C_new − u_n, C'_new − C_n)

over the cells' current neighbour sets (Medium skipped; a cell the copy makes a new neighbour
is not added, as in CompuCell3D), C' = the COM after the copy (``precalculateCentroid``).
With L(n) = the number of p's first-order neighbours in cell n: A' = A − L(n) (n ≠ new), or
A − L(new) + L(old) (n = new); A'' = A + L(n); both at least 0.  NaN propagates (d = 0).

State (the term's own, kept by its ``after`` hook on every write): NeighborTracker's common
surfaces (ContactLocalFlex's ``touch``; fixed-width rows widened in ``before_sweep``, rebuilt
from the lattice after an overflow outside a sweep),
COMPrev, and each cell's COM numerators after its last change (the "before" numerators
COMPrev needs).  The MCS reaches the kernel through ``on_mcs`` (multi-MCS kernel calls) and
``before_sweep``, which keep the gate ``P[1]`` (1 from MCS 100) that skips the term before.
No total energy (velocities are history): tests/energy/test_viscosity.py compares ΔE with a
recomputation from the pixels and the tracked COMPrev.
"""
from __future__ import annotations

import math

import numpy as np

from cpm.cells import TYPE, VOLUME, XCM
from cpm.energy.contact_local_flex import WIDTH, _grown, _widened, track_surfaces
from cpm.energy.external_potential import _inv_diff, _precalc
from cpm.energy.term import Term
from cpm.kernels.compose import TermKernel
from cpm.kernels.generic import Slot, F8, I8
from cpm.kernels.jit import hot
from cpm.kernels.state import CF, CI, DIMS, FIELD, FROZEN, PERIODIC
from cpm.neighbors import flat_table, interior, neighbor_at, offsets as neighbor_offsets
from cpm.trackers.neighbor import neighbor_table

NAME = "Viscosity"
START_MCS = 100                  # CompuCell3D: changeEnergy returns 0 while getStep() < 100
P_LAM, P_GATE, P_TN, P_TA, P_TCNT, P_PREV, P_LAST, P_OFF1, P_FLAT1, P_MARGIN1, P_FLAGS = range(11)


@hot
def after(idx, x, y, z, new, old, S, P):
    """CenterOfMass's COMPrev of the two cells, then NeighborTracker's common surfaces."""
    field, dims, per, ci, cf, frozen = S[FIELD], S[DIMS], S[PERIODIC], S[CI], S[CF], S[FROZEN]
    prev, last, tn, ta, tcnt, flags = P[P_PREV], P[P_LAST], P[P_TN], P[P_TA], P[P_TCNT], P[P_FLAGS]
    for c in (old, new):
        if c == 0:
            continue
        V = ci[c, VOLUME]
        for a in range(3):
            if frozen[ci[c, TYPE]]:
                prev[c, a] = cf[c, XCM + a] / V
            elif c == old:
                prev[c, a] = last[c, a] / (V + 1)
            elif V > 1:
                prev[c, a] = last[c, a] / (V - 1)
            else:
                prev[c, a] = last[c, a]
            last[c, a] = cf[c, XCM + a]
    track_surfaces(idx, x, y, z, new, old, field, dims, per, P[P_OFF1], P[P_FLAT1], P[P_MARGIN1], tn, ta, tcnt,
                   flags)


@hot
def set_mcs(mcs, S, P):
    P[P_GATE][0] = 1 if mcs >= START_MCS else 0


@hot
def friction(A, wx, wy, wz, dx, dy, dz):
    """e(A, w, d) of the module doc."""
    dist = math.sqrt(dx * dx + dy * dy + dz * dz)
    return A * (wx * wx * math.sqrt(dy * dy + dz * dz) + wy * wy * math.sqrt(dz * dz + dx * dx)
                + wz * wz * math.sqrt(dx * dx + dy * dy)) / (dist * dist * dist)


@hot
def com(c, ci, cf):
    V = np.float64(ci[c, VOLUME])
    return cf[c, XCM] / V, cf[c, XCM + 1] / V, cf[c, XCM + 2] / V


@hot
def diff(a, b, dims):
    """distanceVectorCoordinatesInvariant(a, b)."""
    return _inv_diff(a[0], b[0], dims[0]), _inv_diff(a[1], b[1], dims[1]), _inv_diff(a[2], b[2], dims[2])


@hot
def velocity(c, ci, cf, prev, dims):
    return diff(com(c, ci, cf), (prev[c, 0], prev[c, 1], prev[c, 2]), dims)


@hot
def com_after(c, inc, x, y, z, ci, cf, dims):
    """C' of c gaining (inc = 1) or losing (inc = −1) (x, y, z): precalculateCentroid / (V ± 1)
    (/ V for a losing cell of volume 1)."""
    V = np.float64(ci[c, VOLUME])
    den = V + inc
    if inc < 0 and ci[c, VOLUME] <= 1:
        den = V
    return (_precalc(np.float64(x), cf[c, XCM], V, inc, dims[0]) / den,
            _precalc(np.float64(y), cf[c, XCM + 1], V, inc, dims[1]) / den,
            _precalc(np.float64(z), cf[c, XCM + 2], V, inc, dims[2]) / den)


@hot
def local_count(idx, x, y, z, n, field, dims, per, off1, flat1, margin1):
    """L(n): first-order neighbours of the copied pixel in cell n."""
    inner = interior(x, y, z, margin1, dims)
    m = 0
    for k in range(off1.shape[0]):
        q = neighbor_at(idx, x, y, z, k, off1, flat1, inner, dims, per)
        if q >= 0 and field[q] == n:
            m += 1
    return m


@hot
def delta(idx, x, y, z, new, old, S, P):
    if P[P_GATE][0] == 0:
        return 0.0
    field, dims, per, ci, cf = S[FIELD], S[DIMS], S[PERIODIC], S[CI], S[CF]
    prev, tn, ta, tcnt = P[P_PREV], P[P_TN], P[P_TA], P[P_TCNT]
    off1, flat1, margin1 = P[P_OFF1], P[P_FLAT1], P[P_MARGIN1]
    e = 0.0
    zero = (0.0, 0.0, 0.0)
    c_old = u_old = a_old = u2_old = c_new = u_new = a_new = u2_new = zero
    if old != 0:
        c_old = com(old, ci, cf)
        u_old = velocity(old, ci, cf, prev, dims)
        a_old = com_after(old, -1, x, y, z, ci, cf, dims)
        u2_old = diff(a_old, c_old, dims)
    if new != 0:
        c_new = com(new, ci, cf)
        u_new = velocity(new, ci, cf, prev, dims)
        a_new = com_after(new, 1, x, y, z, ci, cf, dims)
        u2_new = diff(a_new, c_new, dims)
    if old != 0:                                    # before the copy, old's pairs
        for i in range(tcnt[old]):
            n = tn[old, i]
            if n == 0:
                continue
            un = velocity(n, ci, cf, prev, dims)
            d = diff(c_old, com(n, ci, cf), dims)
            e -= friction(np.float64(ta[old, i]), u_old[0] - un[0], u_old[1] - un[1], u_old[2] - un[2],
                          d[0], d[1], d[2])
    if new != 0:                                    # before, new's other pairs
        for i in range(tcnt[new]):
            n = tn[new, i]
            if n == 0 or n == old:
                continue
            un = velocity(n, ci, cf, prev, dims)
            d = diff(c_new, com(n, ci, cf), dims)
            e -= friction(np.float64(ta[new, i]), u_new[0] - un[0], u_new[1] - un[1], u_new[2] - un[2],
                          d[0], d[1], d[2])
    if old != 0:                                    # after, old's pairs
        for i in range(tcnt[old]):
            n = tn[old, i]
            if n == 0:
                continue
            A = np.float64(ta[old, i])
            Ln = local_count(idx, x, y, z, n, field, dims, per, off1, flat1, margin1)
            if Ln > 0:
                A -= Ln
                if n == new:
                    A += local_count(idx, x, y, z, old, field, dims, per, off1, flat1, margin1)
            if A < 0.0:
                A = 0.0
            if n != new:
                un = velocity(n, ci, cf, prev, dims)
                cn = com(n, ci, cf)
            else:
                un = u2_new
                cn = a_new
            d = diff(a_old, cn, dims)
            e += friction(A, u2_old[0] - un[0], u2_old[1] - un[1], u2_old[2] - un[2], d[0], d[1], d[2])
    if new != 0:                                    # after, new's other pairs
        for i in range(tcnt[new]):
            n = tn[new, i]
            if n == 0 or n == old:
                continue
            A = np.float64(ta[new, i]) + local_count(idx, x, y, z, n, field, dims, per, off1, flat1, margin1)
            un = velocity(n, ci, cf, prev, dims)
            d = diff(a_new, com(n, ci, cf), dims)
            e += friction(A, u2_new[0] - un[0], u2_new[1] - un[1], u2_new[2] - un[2], d[0], d[1], d[2])
    return P[P_LAM][0] * e


class ViscosityTerm(Term):
    name = NAME
    hooks = frozenset({"before_sweep", "resize"})

    def __init__(self, params, sim):
        self.params = params
        self.sim = sim
        cap = max(int(sim.cells.capacity), 1)
        self.tn = np.full((cap, WIDTH), -1, dtype=np.int64)
        self.ta = np.zeros((cap, WIDTH), dtype=np.int64)
        self.tcnt = np.zeros(cap, dtype=np.int64)
        self.prev = np.zeros((cap, 3), dtype=np.float64)
        self.last = np.zeros((cap, 3), dtype=np.float64)
        self.off1 = neighbor_offsets(1, sim.lattice.dims).astype(np.int64)      # NeighborTracker: first order
        self.flat1, self.margin1 = flat_table(self.off1, sim.lattice.dims)
        self.gate = np.zeros(1, dtype=np.int64)
        self.flags = np.zeros(1, dtype=np.int64)
        self.lam = np.array([params.lambda_], dtype=np.float64)
        self._tk = None
        self._attempts = 0

    def _pack(self):
        return (self.lam, self.gate, self.tn, self.ta, self.tcnt, self.prev, self.last, self.off1, self.flat1,
                self.margin1, self.flags)

    def kernel(self, sim) -> TermKernel:
        self.P = self._pack()
        self._tk = TermKernel(NAME, __name__, "delta", self.P, after="after", on_mcs="set_mcs",
                              trackers=frozenset({"com"}), total=None, owner=self, gate=P_GATE)
        return self._tk

    def _reshape(self, rows: int, width: int) -> None:
        self.tn = _widened(self.tn, rows, width, -1)
        self.ta = _widened(self.ta, rows, width, 0)
        self.tcnt = _grown(self.tcnt, rows)
        self.prev = _widened(self.prev, rows, 3, 0.0)
        self.last = _widened(self.last, rows, 3, 0.0)

    def resize(self, sim):
        """The cell table grew: grow the per-cell tables with it."""
        self._reshape(max(int(sim.cells.capacity), self.tn.shape[0]), self.tn.shape[1])
        self.P = self._pack()
        return self.P

    def before_sweep(self, sim):
        """The gate for this MCS; the neighbour rows: rebuilt from the lattice when one overflowed
        outside a sweep (initialisation, Python writes), an error when inside one; widened when
        half full."""
        self.gate[0] = 1 if sim.mcs >= START_MCS else 0
        swept = sim.stats.attempts != self._attempts
        self._attempts = sim.stats.attempts
        if self.flags[0]:
            if swept:
                raise RuntimeError(f"Viscosity: a cell touched more than {self.tn.shape[1]} cells within one "
                                   "sweep; its neighbour list was incomplete (a cpm limit, not CompuCell3D's)")
            self._rebuild(sim)
        elif int(self.tcnt.max(initial=0)) * 2 > self.tn.shape[1]:
            self._reshape(self.tn.shape[0], 2 * self.tn.shape[1])
            self._repack(sim)

    def _rebuild(self, sim):
        """NeighborTracker's sets from the lattice (the same counts the after hook keeps)."""
        table = neighbor_table(sim)
        width = max(WIDTH, 2 * max((len(v) for v in table.values()), default=0))
        rows = self.tn.shape[0]
        self.tn = np.full((rows, width), -1, dtype=np.int64)
        self.ta = np.zeros((rows, width), dtype=np.int64)
        self.tcnt = np.zeros(rows, dtype=np.int64)
        for c, nbs in table.items():
            self.tcnt[c] = len(nbs)
            for i, (n, a) in enumerate(nbs):
                self.tn[c, i] = n
                self.ta[c, i] = a
        self.flags[0] = 0
        self._repack(sim)

    def _repack(self, sim):
        self.P = self._pack()
        if self._tk is not None:
            self._tk.params = self.P
            sim.refresh_params()

    # ---- for tests and tools
    def neighbors(self, c: int) -> list[tuple[int, int]]:
        """(neighbour id, common surface) of cell c, by id (Medium included)."""
        return sorted((int(self.tn[c, i]), int(self.ta[c, i])) for i in range(int(self.tcnt[c])))


PARAMS_TYPE = ((F8, 1), (I8, 1), (I8, 2), (I8, 2), (I8, 1), (F8, 2), (F8, 2), (I8, 2), (I8, 1), (I8, 1),
               (I8, 1))
GENERIC_SLOTS = (Slot(__name__, "delta", PARAMS_TYPE, after="after", on_mcs="set_mcs", gate=P_GATE),)


def make_term(p, sim) -> ViscosityTerm:
    return ViscosityTerm(p.params, sim)
