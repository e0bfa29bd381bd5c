"""Per-cell neighbour-pair lists of CompuCell3D's ElasticityTracker and PlasticityTracker, and the
one ΔE loop of the Elasticity and Plasticity energies over them (cpm/energy/elasticity.py,
cpm/energy/plasticity.py).

CompuCell3D keeps, per cell, a ``std::set`` of (neighbour, λ, L0[, maxLength]) ordered by the
neighbour's *pointer*.  Here a cell's list is row ``c`` of fixed-width arrays, sorted by
neighbour id (cells are allocated in id order, so this is the order CompuCell3D's allocator
gives them in practice; the order matters only for the float32 summation and for the quirk
below):

    nb[c, k]     int64    neighbour id, k < cnt[c] (-1 beyond)
    lam[c, k]    float32  the entry's lambdaLength (0 when made by the tracker's scan)
    tgt[c, k]    float32  targetLength
    mxl[c, k]    float32  maxLengthElasticity (FLT_MAX by default; Plasticity ignores it)

An insert of a neighbour already listed changes nothing (``std::set::insert``).  Lists only
grow in Python (facade calls, between kernel calls, widening the arrays first) and in the one
initial lattice scan, for which ``before_sweep`` reserves the width (a scan that would still
overflow sets ``st[ST_OVERFLOW]`` and Python raises).

The initial scan (``scan``): CompuCell3D fills the lists on the first lattice write made at
``getStep() >= 0`` (the first accepted copy of MCS 0, or a Python write in ``start()``), from the
lattice *after* that write: every first-order neighbour pair of two different cells whose types
are both listed by ``<IncludeType>``.  Here the scan runs in the terms' ``after`` hook (``track``) of the first
write once a sweep has begun (``st[ST_ARMED]``, set by ``before_sweep``); Python writes before
the first MCS do not trigger it (a Python ``start()`` that writes pixels gets its scan at the
first accepted copy instead).  ``<ManualInitialization/>`` skips the scan.  Until the scan the
lists hold only what Python added, so the energy is that of those links (0 without any).

ΔE (``links_delta``), CompuCell3D's ``changeEnergy`` of Elasticity/Plasticity, in its float32
arithmetic: COMs before ``float(xCM / float(V))``, after from ``precalculateCentroid`` divided by
``float(V ∓ 1)`` (a disappearing old cell keeps its COM), the neighbour's COM in double,
distances ``distInvariantCM``; lBefore = float(d_before), ΔL = float(d_after − lBefore); for each
entry of old's list then of new's list (accumulated in a float32 ``energy``):

    V > 1:  λ ΔL (2 (lBefore − L0) + ΔL)        V <= 1:  −λ (lBefore − L0)²

with V the volume of the list's owner (old, or new: CompuCell3D tests the *gaining* cell too, so
a one-pixel cell growing gets −λ(lBefore − L0)² per link), 0 when lBefore >= maxLength (global:
the XML's; Elasticity local: the entry's; Plasticity local: no limit).  Global mode: λ (double),
L0, maxLength (float32) from the XML; local: the entry's float32 values with float32 arithmetic.
CompuCell3D's quirk, kept: in new's loop the entry for old is not recomputed ("already taken into
account") but is still added, with the lBefore and ΔL left from the previous entry evaluated
(0 before any).  So when new and old are linked ΔE ≠ E(after) − E(before).

After a copy that leaves ``old`` with no pixels, old is removed from every list and its own list
cleared (CompuCell3D's ElasticityTracker removes it from the lists of the cells old lists, only
for an old cell of an included type, and PlasticityTracker not at all, leaving dangling pointers;
cpm removes it in every case).
"""
from __future__ import annotations

import numpy as np

from cpm.cells import TYPE, VOLUME, XCM, YCM, ZCM
from cpm.energy.focal_point_plasticity import _precalc, dist_inv
from cpm.kernels.jit import hot
from cpm.kernels.state import CF, CI, DIMS, FIELD, PERIODIC
from cpm.neighbors import flat_table, interior, neighbor_at, offsets as neighbor_offsets

FLT_MAX = float(np.finfo(np.float32).max)
WIDTH = 16                    # initial list width (widened as needed)

# ---- P layout shared by both terms
P_CFG, P_GL, P_ST, P_NB, P_LAM, P_TGT, P_MXL, P_CNT, P_TYPES, P_OFF1, P_FLAT1, P_MARGIN1 = range(12)
# cfg int64
C_LOCAL, C_MANUAL, C_LOCAL_MAX = 0, 1, 2          # C_LOCAL_MAX: local mode tests the entry's maxLength
NCFG = 3
# gl float64: the global λ (double), L0 and maxLength (float32 values)
G_LAM, G_TGT, G_MAX = 0, 1, 2
# st int64: scan done, armed (a sweep has begun), overflowed inserts
ST_DONE, ST_ARMED, ST_OVERFLOW = 0, 1, 2
NST = 3


# ============================================================================ list operations
@hot
def find(nb, cnt, c, n):
    """Position of neighbour n in c's list, or -1."""
    for k in range(cnt[c]):
        v = nb[c, k]
        if v == n:
            return k
        if v > n:
            return -1
    return -1


@hot
def insert(nb, lam, tgt, mxl, cnt, c, n, l, t, m):
    """std::set insert into c's list: nothing when n is listed; False when the row is full."""
    k = 0
    m_ = cnt[c]
    while k < m_ and nb[c, k] < n:
        k += 1
    if k < m_ and nb[c, k] == n:
        return True
    if m_ >= nb.shape[1]:
        return False
    j = m_
    while j > k:
        nb[c, j] = nb[c, j - 1]
        lam[c, j] = lam[c, j - 1]
        tgt[c, j] = tgt[c, j - 1]
        mxl[c, j] = mxl[c, j - 1]
        j -= 1
    nb[c, k] = n
    lam[c, k] = l
    tgt[c, k] = t
    mxl[c, k] = m
    cnt[c] = m_ + 1
    return True


@hot
def remove(nb, lam, tgt, mxl, cnt, c, n):
    """Erase neighbour n from c's list (no-op when absent)."""
    k = find(nb, cnt, c, n)
    if k < 0:
        return
    m_ = cnt[c]
    for j in range(k, m_ - 1):
        nb[c, j] = nb[c, j + 1]
        lam[c, j] = lam[c, j + 1]
        tgt[c, j] = tgt[c, j + 1]
        mxl[c, j] = mxl[c, j + 1]
    nb[c, m_ - 1] = -1
    cnt[c] = m_ - 1


@hot
def scan(field, dims, per, ci, types, off, flat, margin, nb, lam, tgt, mxl, cnt):
    """The tracker's initial scan: both directions of every first-order pair of different
    cells of included types (x, then y, then z, as CompuCell3D).  Returns failed inserts."""
    failed = 0
    nx, ny, nz = dims[0], dims[1], dims[2]
    for x in range(nx):
        for y in range(ny):
            for z in range(nz):
                idx = x + nx * (y + ny * z)
                c = field[idx]
                if c == 0 or types[ci[c, TYPE]] == 0:
                    continue
                inner = interior(x, y, z, margin, dims)
                for k in range(off.shape[0]):
                    q = neighbor_at(idx, x, y, z, k, off, flat, inner, dims, per)
                    if q < 0:
                        continue
                    n = field[q]
                    if n == 0 or n == c or types[ci[n, TYPE]] == 0:
                        continue
                    f32max = np.float32(FLT_MAX)
                    zero = np.float32(0.0)
                    if not insert(nb, lam, tgt, mxl, cnt, n, c, zero, zero, f32max):
                        failed += 1
                    if not insert(nb, lam, tgt, mxl, cnt, c, n, zero, zero, f32max):
                        failed += 1
    return failed


@hot
def track(idx, x, y, z, new, old, S, P):
    """The tracker's field3DChange: the initial scan on the first write of a sweep, then the
    removal of a cell that lost its last pixel."""
    if new == old:
        return
    field, dims, per, ci = S[FIELD], S[DIMS], S[PERIODIC], S[CI]
    st, nb, lam, tgt, mxl, cnt = P[P_ST], P[P_NB], P[P_LAM], P[P_TGT], P[P_MXL], P[P_CNT]
    if st[ST_DONE] == 0 and st[ST_ARMED] != 0 and P[P_CFG][C_MANUAL] == 0:
        st[ST_OVERFLOW] += scan(field, dims, per, ci, P[P_TYPES], P[P_OFF1], P[P_FLAT1], P[P_MARGIN1],
                                nb, lam, tgt, mxl, cnt)
        st[ST_DONE] = 1
    if old != 0 and ci[old, VOLUME] == 0:
        # every list holding old (Plasticity's lists need not be symmetric): a pass over the rows,
        # once per vanished cell
        for c in range(1, cnt.shape[0]):
            if cnt[c] > 0 and c != old:
                remove(nb, lam, tgt, mxl, cnt, c, old)
        for k in range(cnt[old]):
            nb[old, k] = -1
        cnt[old] = 0


# ============================================================================ ΔE
@hot
def _term(local, local_max, gl, lamk, tgtk, mxlk, dl, lb, V):
    """CompuCell3D's diffEnergyGlobal / diffEnergyLocal (float32 operands as declared there)."""
    if local:
        if local_max and not (lb < mxlk):
            return 0.0
        if V > 1:
            return np.float64(lamk * dl * (np.float32(2.0) * (lb - tgtk) + dl))
        return np.float64(-lamk * (lb - tgtk) * (lb - tgtk))
    t = np.float32(gl[G_TGT])
    if not (lb < np.float32(gl[G_MAX])):
        return 0.0
    if V > 1:
        return gl[G_LAM] * np.float64(dl) * np.float64(np.float32(2.0) * (lb - t) + dl)
    d = np.float64(lb - t)
    return -gl[G_LAM] * d * d


@hot
def _com_before(cf, c, V):
    vf = np.float64(np.float32(V))
    return np.float32(cf[c, XCM] / vf), np.float32(cf[c, YCM] / vf), np.float32(cf[c, ZCM] / vf)


@hot
def links_delta(idx, x, y, z, new, old, S, P):
    """ΔE of copying ``new`` onto (x, y, z) (now ``old``): see the module doc."""
    cnt = P[P_CNT]
    has_o = old != 0 and cnt[old] > 0
    has_n = new != 0 and cnt[new] > 0
    if not has_o and not has_n:
        return 0.0
    dims, per, ci, cf = S[DIMS], S[PERIODIC], S[CI], S[CF]
    nb, lam, tgt, mxl, gl, cfg = P[P_NB], P[P_LAM], P[P_TGT], P[P_MXL], P[P_GL], P[P_CFG]
    local = cfg[C_LOCAL] != 0
    local_max = cfg[C_LOCAL_MAX] != 0
    zero = np.float32(0.0)
    obx, oby, obz = zero, zero, zero
    oax, oay, oaz = zero, zero, zero
    nbx, nby, nbz = zero, zero, zero
    nax, nay, naz = zero, zero, zero
    Vo = np.int64(0)
    Vn = np.int64(0)
    if old != 0:
        Vo = ci[old, VOLUME]
        obx, oby, obz = _com_before(cf, old, Vo)
        if Vo > 1:
            vm = np.float64(np.float32(Vo - 1))
            oax = np.float32(_precalc(cf[old, XCM], Vo, np.float64(x), -1, dims[0]) / vm)
            oay = np.float32(_precalc(cf[old, YCM], Vo, np.float64(y), -1, dims[1]) / vm)
            oaz = np.float32(_precalc(cf[old, ZCM], Vo, np.float64(z), -1, dims[2]) / vm)
        else:
            oax, oay, oaz = obx, oby, obz
    if new != 0:
        Vn = ci[new, VOLUME]
        nbx, nby, nbz = _com_before(cf, new, Vn)
        vp = np.float64(np.float32(Vn + 1))
        nax = np.float32(_precalc(cf[new, XCM], Vn, np.float64(x), 1, dims[0]) / vp)
        nay = np.float32(_precalc(cf[new, YCM], Vn, np.float64(y), 1, dims[1]) / vp)
        naz = np.float32(_precalc(cf[new, ZCM], Vn, np.float64(z), 1, dims[2]) / vp)
    energy = np.float32(0.0)
    lb = np.float32(0.0)           # CompuCell3D's lBefore / deltaL, carried across entries
    dl = np.float32(0.0)
    if has_o:
        bx, by, bz = np.float64(obx), np.float64(oby), np.float64(obz)
        ax, ay, az = np.float64(oax), np.float64(oay), np.float64(oaz)
        for k in range(cnt[old]):
            n = nb[old, k]
            if n != new:
                vn = np.float64(np.float32(ci[n, VOLUME]))
                px = cf[n, XCM] / vn
                py = cf[n, YCM] / vn
                pz = cf[n, ZCM] / vn
                lb = np.float32(dist_inv(bx, by, bz, px, py, pz, dims, per))
                dl = np.float32(dist_inv(ax, ay, az, px, py, pz, dims, per) - np.float64(lb))
            else:
                lb = np.float32(dist_inv(bx, by, bz, np.float64(nbx), np.float64(nby), np.float64(nbz), dims, per))
                dl = np.float32(dist_inv(ax, ay, az, np.float64(nax), np.float64(nay), np.float64(naz), dims, per)
                                - np.float64(lb))
            energy = np.float32(np.float64(energy)
                                + _term(local, local_max, gl, lam[old, k], tgt[old, k], mxl[old, k], dl, lb, Vo))
    if has_n:
        bx, by, bz = np.float64(nbx), np.float64(nby), np.float64(nbz)
        ax, ay, az = np.float64(nax), np.float64(nay), np.float64(naz)
        for k in range(cnt[new]):
            n = nb[new, k]
            if n != old:
                vn = np.float64(np.float32(ci[n, VOLUME]))
                px = cf[n, XCM] / vn
                py = cf[n, YCM] / vn
                pz = cf[n, ZCM] / vn
                lb = np.float32(dist_inv(bx, by, bz, px, py, pz, dims, per))
                dl = np.float32(dist_inv(ax, ay, az, px, py, pz, dims, per) - np.float64(lb))
            energy = np.float32(np.float64(energy)
                                + _term(local, local_max, gl, lam[new, k], tgt[new, k], mxl[new, k], dl, lb, Vn))
    return np.float64(energy)


# ============================================================================ Python side
class PairLinks:
    """The lists of one tracker (see the module doc) and the ``P`` tuple the kernels read."""

    def __init__(self, sim, include_types, manual: bool, local: bool, local_max: bool,
                 lambda_: float, target: float, max_length: float):
        self.sim = sim
        cap = max(int(sim.cells.capacity), 1)
        self.nb = np.full((cap, WIDTH), -1, dtype=np.int64)
        self.lam = np.zeros((cap, WIDTH), dtype=np.float32)
        self.tgt = np.zeros((cap, WIDTH), dtype=np.float32)
        self.mxl = np.full((cap, WIDTH), FLT_MAX, dtype=np.float32)
        self.cnt = np.zeros(cap, dtype=np.int64)
        self.types = np.zeros(max(sim.n_types, 1), dtype=np.uint8)
        for t in include_types:
            self.types[int(t)] = 1
        self.cfg = np.zeros(NCFG, dtype=np.int64)
        self.cfg[C_LOCAL] = 1 if local else 0
        self.cfg[C_MANUAL] = 1 if manual else 0
        self.cfg[C_LOCAL_MAX] = 1 if local_max else 0
        # CompuCell3D: λ double; L0 and maxLength float members
        self.gl = np.array([lambda_, np.float32(target), np.float32(max_length)], dtype=np.float64)
        self.st = np.zeros(NST, dtype=np.int64)
        dims = sim.lattice.dims
        self.off1 = neighbor_offsets(1, dims, sim.lattice.periodic_arr).astype(np.int64)
        self.flat1, self.margin1 = flat_table(self.off1, dims)
        self.on_repack = None          # callable: the owner pushes the new tuple to the kernels
        self.pack()

    def pack(self):
        self.P = (self.cfg, self.gl, self.st, self.nb, self.lam, self.tgt, self.mxl, self.cnt, self.types,
                  self.off1, self.flat1, self.margin1)
        return self.P

    # ---------------------------------------------------------------- storage
    def _reshape(self, rows: int, width: int) -> bool:
        r0, w0 = self.nb.shape
        if rows <= r0 and width <= w0:
            return False
        rows, width = max(rows, r0), max(width, w0)

        def grown(a, fill):
            b = np.full((rows, width), fill, dtype=a.dtype)
            b[:r0, :w0] = a
            return b
        self.nb = grown(self.nb, -1)
        self.lam = grown(self.lam, 0.0)
        self.tgt = grown(self.tgt, 0.0)
        self.mxl = grown(self.mxl, FLT_MAX)
        cnt = np.zeros(rows, dtype=np.int64)
        cnt[:r0] = self.cnt
        self.cnt = cnt
        self.pack()
        return True

    def resize(self, sim):
        self._reshape(int(sim.cells.capacity), self.nb.shape[1])
        return self.pack()

    def _repack(self):
        self.pack()
        if self.on_repack is not None:
            self.on_repack()

    def reserve(self, extra: int = 1) -> None:
        """Room for ``extra`` more entries in every row (Python inserts, between kernel calls)."""
        need = int(self.cnt.max(initial=0)) + extra
        if need > self.nb.shape[1] or self.nb.shape[0] < self.sim.cells.capacity:
            self._reshape(int(self.sim.cells.capacity), max(need, 2 * self.nb.shape[1]))
            self._repack()

    def before_sweep(self, sim) -> None:
        if self.st[ST_OVERFLOW]:
            n = int(self.st[ST_OVERFLOW])
            self.st[ST_OVERFLOW] = 0
            raise RuntimeError(f"{n} neighbour-list insert(s) of the initial scan found no room; this is a "
                               "bug in cpm (the width is reserved before the sweep), please report it")
        if not self.st[ST_DONE] and not self.cfg[C_MANUAL]:
            # the scan may run in this call: room for every pair of the current lattice, plus the
            # pairs one first-order pixel change can add (a cell's own new neighbours, <= k)
            per_cell = self.scan_counts(sim)
            need = int((self.cnt[:len(per_cell)] + per_cell).max(initial=0)) + len(self.off1) + 1
            if need > self.nb.shape[1]:
                self._reshape(int(sim.cells.capacity), need)
                self._repack()
        self.st[ST_ARMED] = 1

    def scan_counts(self, sim) -> np.ndarray:
        """Per cell id: the number of distinct included-type first-order neighbour cells now."""
        field = sim.lattice.field.reshape(sim.lattice.dims[::-1])          # [z, y, x]
        ci = sim.cells.ci
        pairs = []
        for dx, dy, dz in self.off1:
            if not (dx > 0 or (dx == 0 and (dy > 0 or (dy == 0 and dz > 0)))):
                continue                    # each direction once
            b = field
            for ax, d in ((2, dx), (1, dy), (0, dz)):
                if d:
                    b = np.roll(b, -d, axis=ax)
            a = field
            valid = np.ones(field.shape, dtype=bool)
            per = sim.lattice.periodic_arr
            for ax, d, p in ((2, dx, per[0]), (1, dy, per[1]), (0, dz, per[2])):
                if d and not p:
                    sl = [slice(None)] * 3
                    n = field.shape[ax]
                    sl[ax] = slice(n - d, n) if d > 0 else slice(0, -d)
                    valid[tuple(sl)] = False
            m = valid & (a != b) & (a != 0) & (b != 0)
            pairs.append(np.stack([a[m], b[m]], 1))
        counts = np.zeros(int(sim.cells.next_id), dtype=np.int64)
        if not pairs:
            return counts
        pr = np.concatenate(pairs).astype(np.int64)
        if len(pr) == 0:
            return counts
        ok = (self.types[ci[pr[:, 0], TYPE]] != 0) & (self.types[ci[pr[:, 1], TYPE]] != 0)
        pr = np.sort(pr[ok], axis=1)
        pr = np.unique(pr, axis=0) if len(pr) else pr
        np.add.at(counts, pr[:, 0], 1)
        np.add.at(counts, pr[:, 1], 1)
        return counts

    # ---------------------------------------------------------------- CompuCell3D's tracker methods
    def entries(self, c: int) -> list[int]:
        """Neighbour ids of c's list, in the list's order."""
        return [int(v) for v in self.nb[c, :self.cnt[c]]] if 0 <= c < self.nb.shape[0] else []

    def position(self, c: int, n: int) -> int:
        if not (0 <= c < self.nb.shape[0]):
            return -1
        return int(find(self.nb, self.cnt, np.int64(c), np.int64(n)))

    def add(self, a: int, b: int, lam: float = 0.0, target: float = 0.0, max_length: float = FLT_MAX) -> None:
        """Insert (a, b) in both lists (an existing entry keeps its values, as std::set::insert)."""
        if a <= 0 or b <= 0:
            return
        self.reserve(1)
        for c, n in ((a, b), (b, a)):
            insert(self.nb, self.lam, self.tgt, self.mxl, self.cnt, np.int64(c), np.int64(n),
                   np.float32(lam), np.float32(target), np.float32(max_length))

    def drop(self, a: int, b: int) -> None:
        if a <= 0 or b <= 0:
            return
        for c, n in ((a, b), (b, a)):
            remove(self.nb, self.lam, self.tgt, self.mxl, self.cnt, np.int64(c), np.int64(n))

    # ---------------------------------------------------------------- energy from scratch (tests)
    def total(self, sim) -> float:
        """Σ over listed pairs (a < b, a's entry) of λ(L − L0)² for L < maxLength, from the current
        COMs (double): the energy whose differences ΔE is, except where the module doc says not."""
        ci, cf = sim.cells.ci, sim.cells.cf
        dims, per = sim.lattice.dims_arr, sim.lattice.periodic_arr
        local = bool(self.cfg[C_LOCAL])
        e = 0.0
        for a in range(1, min(self.nb.shape[0], int(sim.cells.next_id))):
            for k in range(int(self.cnt[a])):
                b = int(self.nb[a, k])
                if b < a:
                    continue
                va, vb = float(ci[a, VOLUME]), float(ci[b, VOLUME])
                d = float(dist_inv(cf[a, XCM] / va, cf[a, YCM] / va, cf[a, ZCM] / va,
                                   cf[b, XCM] / vb, cf[b, YCM] / vb, cf[b, ZCM] / vb, dims, per))
                if local:
                    lam, l0, mx = float(self.lam[a, k]), float(self.tgt[a, k]), float(self.mxl[a, k])
                    if not self.cfg[C_LOCAL_MAX]:
                        mx = np.inf
                else:
                    lam, l0, mx = float(self.gl[G_LAM]), float(self.gl[G_TGT]), float(self.gl[G_MAX])
                if d < mx:
                    e += lam * (d - l0) ** 2
        return e
