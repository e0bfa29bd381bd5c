"""Curvature: junctions between cells of one cluster and the bending energy of their chain
(CompuCell3D's Curvature plugin, 4.8 semantics, re-derived from its source).

State per cell: its junction partners, kept in ascending cell id (CompuCell3D keeps a
``std::set`` ordered by the partners' CellG addresses, which follow creation order; the id is
that order here).  A cell's "right" partner is the first of its set, its "left" the last; the
neighbour of a partner X seen from Y is the last of X's first two entries that is not Y.

ΔE of copying ``new`` onto site (x, y, z), now ``old`` (as CompuCell3D's changeEnergy):

1. If ``new`` is a cell of a listed type with fewer junctions than its MaxNumberOfJunctions, the
   neighbours of the site (``new``'s type's NeighborOrder) are scanned in table order for the
   first cell of the same cluster, of a listed type with room for a junction, not yet a partner:
   then ΔE = ActivationEnergy(type new, type partner) and nothing else; the junction is made
   if the copy is accepted (``after``).
2. Otherwise, for ``old`` (a cell): its chain lll-ll-l-old-r-rr-rrr and the change of
   Σ λ(a, b) · K(a, b, c) over the triples that contain ``old`` or a partner ``new`` moved by the
   copy, K = 2 sin(angle at b) / |c − a| of the three centres of mass; the after-copy centres
   of ``old`` and ``new`` are CompuCell3D's precalculateCentroid, rounded to float32.  A cell about
   to vanish (volume 1) follows CompuCell3D's other branch literally (some terms there carry no λ).
   Only when ``old`` is Medium is ``new``'s chain priced (its three triples).
3. A vanishing cell is removed from its partners' sets (``after``).

The energy total used by tests (``total``) is Σ over cells b with two partners of
λ(left(b), b) · K(left(b), b, right(b)); CompuCell3D's ΔE equals its change for copies that
move only ``old`` (``new`` Medium) or ``old`` and one of its partners, and no junction forms.

λ and the activation energy are float in CompuCell3D (float32 here); the inverse curvature
casts |cross product| to float before dividing, as CompuCell3D does.
"""
from __future__ import annotations

import math

import numpy as np

from cpm.cells import ALIVE, CLUSTER, TYPE, VOLUME, XCM, YCM, ZCM
from cpm.energy.term import Term
from cpm.kernels.compose import TermKernel
from cpm.kernels.jit import hot
from cpm.kernels.state import CF, CI, DIMS, FIELD, PERIODIC
from cpm.neighbors import flat_table, interior, neighbor_at
from cpm.energy.focal_point_plasticity import _precalc   # precalculateCentroid, square lattice
from cpm.site_offsets import hex_precalc

NAME = "Curvature"

P_LAM, P_EA, P_TYP, P_OFF, P_FLAT, P_MARGIN, P_NB, P_NN, P_ST = range(9)
T_LISTED, T_MAXJ, T_NK = 0, 1, 2          # P_TYP columns: listed (0/1), MaxNumberOfJunctions, neighbours scanned
S_FLAG, S_PART, S_IDX, S_NEW, S_HEX = 0, 1, 2, 3, 4     # P_ST: pending junction of the last ΔE; hex flag


# ============================================================================ geometry
@hot
def _after(cf, c, V, x, y, z, inc, dims, hexf):
    """float32 centre of mass of cell c (volume V) after gaining (+1) or losing (-1) site (x, y, z)."""
    vf = np.float64(np.float32(V + inc))
    if hexf != 0:
        sx = hex_precalc(cf[c, XCM], V, x, y, z, 0, inc, dims)
        sy = hex_precalc(cf[c, YCM], V, x, y, z, 1, inc, dims)
        sz = hex_precalc(cf[c, ZCM], V, x, y, z, 2, inc, dims)
    else:
        sx = _precalc(cf[c, XCM], V, np.float64(x), inc, dims[0])
        sy = _precalc(cf[c, YCM], V, np.float64(y), inc, dims[1])
        sz = _precalc(cf[c, ZCM], V, np.float64(z), inc, dims[2])
    return np.float64(np.float32(sx / vf)), np.float64(np.float32(sy / vf)), np.float64(np.float32(sz / vf))


@hot
def _cm(cf, ci, c):
    V = np.float64(ci[c, VOLUME])
    return cf[c, XCM] / V, cf[c, YCM] / V, cf[c, ZCM] / V


@hot
def inverse_curvature(L, M, R):
    """CompuCell3D's calculateInverseCurvatureSquare: 2 |sin(angle LMR)| / |R − L| (its arithmetic)."""
    sx = R[0] - L[0]
    sy = R[1] - L[1]
    sz = R[2] - L[2]
    seg = math.sqrt(sx * sx + sy * sy + sz * sz)
    ax = L[0] - M[0]
    ay = L[1] - M[1]
    az = L[2] - M[2]
    bx = R[0] - M[0]
    by = R[1] - M[1]
    bz = R[2] - M[2]
    cx = ay * bz - by * az
    cy = az * bx - bz * ax
    cz = ax * by - bx * ay
    cross = np.float64(np.float32(math.sqrt(cx * cx + cy * cy + cz * cz)))
    s = abs(cross / (math.sqrt(ax * ax + ay * ay + az * az) * math.sqrt(bx * bx + by * by + bz * bz)))
    return 2.0 * s / seg


# ============================================================================ junction sets
@hot
def _right(nb, nn, c):
    return nb[c, 0] if nn[c] > 0 else 0


@hot
def _left(nb, nn, c):
    return nb[c, nn[c] - 1] if nn[c] > 1 else 0


@hot
def _next(nb, nn, c, exclude):
    """The last of c's first two partners that is not ``exclude`` (0: none)."""
    out = 0
    for i in range(min(nn[c], 2)):
        if nb[c, i] != exclude:
            out = nb[c, i]
    return out


@hot
def _has(nb, nn, c, p):
    for i in range(nn[c]):
        if nb[c, i] == p:
            return True
    return False


@hot
def _insert(nb, nn, c, p):
    """Add p to c's ascending set (no-op if present or full)."""
    n = nn[c]
    if n >= nb.shape[1] or _has(nb, nn, c, p):
        return
    i = n
    while i > 0 and nb[c, i - 1] > p:
        nb[c, i] = nb[c, i - 1]
        i -= 1
    nb[c, i] = p
    nn[c] = n + 1


@hot
def _erase(nb, nn, c, p):
    n = nn[c]
    j = 0
    for i in range(n):
        if nb[c, i] != p:
            nb[c, j] = nb[c, i]
            j += 1
    for i in range(j, n):
        nb[c, i] = -1
    nn[c] = j


# ============================================================================ ΔE
@hot
def _try_junction(idx, x, y, z, new, S, P):
    """The partner a copy of ``new`` onto (x, y, z) would make a junction with, or 0."""
    ci, field, dims, per = S[CI], S[FIELD], S[DIMS], S[PERIODIC]
    typ, nb, nn = P[P_TYP], P[P_NB], P[P_NN]
    tn = ci[new, TYPE]
    if typ[tn, T_LISTED] == 0 or nn[new] >= typ[tn, T_MAXJ]:
        return 0
    off, flat = P[P_OFF], P[P_FLAT]
    inner = interior(x, y, z, P[P_MARGIN], dims)
    for k in range(typ[tn, T_NK]):
        q = neighbor_at(idx, x, y, z, k, off, flat, inner, dims, per)
        if q < 0:
            continue
        c = field[q]
        if c == 0 or c == new or ci[c, CLUSTER] != ci[new, CLUSTER]:
            continue
        tc = ci[c, TYPE]
        if typ[tc, T_LISTED] == 0 or typ[tc, T_MAXJ] == 0:
            continue
        if nn[c] >= typ[tc, T_MAXJ] or nn[new] >= typ[tn, T_MAXJ]:
            continue
        if not _has(nb, nn, new, c):
            return c
    return 0


@hot
def _k(lam, ta, tb, L, M, R):
    return lam[ta, tb] * inverse_curvature(L, M, R)


@hot
def _old_chain(x, y, z, new, old, S, P, newA):
    """ΔE of ``old``'s chain (CompuCell3D's oldCell branch); newA: ``new``'s float32 centre after."""
    ci, cf = S[CI], S[CF]
    lam, nb, nn = P[P_LAM], P[P_NB], P[P_NN]
    hexf = P[P_ST][S_HEX]
    Vo = ci[old, VOLUME]
    m = _cm(cf, ci, old)
    if Vo > 1:
        mA = _after(cf, old, Vo, x, y, z, -1, S[DIMS], hexf)
    else:
        mA = (np.float64(np.float32(m[0])), np.float64(np.float32(m[1])), np.float64(np.float32(m[2])))
    r = _right(nb, nn, old)
    l_ = _left(nb, nn, old)
    rr = _next(nb, nn, r, old) if r != 0 else 0
    rrr = _next(nb, nn, rr, r) if rr != 0 else 0
    ll = _next(nb, nn, l_, old) if l_ != 0 else 0
    lll = _next(nb, nn, ll, l_) if ll != 0 else 0
    zero = (0.0, 0.0, 0.0)
    rB = _cm(cf, ci, r) if r != 0 else zero
    rA = (newA if r == new else rB) if r != 0 else zero
    lB = _cm(cf, ci, l_) if l_ != 0 else zero
    lA = (newA if l_ == new else lB) if l_ != 0 else zero
    llB = _cm(cf, ci, ll) if ll != 0 else zero
    lllB = _cm(cf, ci, lll) if lll != 0 else zero
    rrB = _cm(cf, ci, rr) if rr != 0 else zero
    rrrB = _cm(cf, ci, rrr) if rrr != 0 else zero
    e = 0.0
    if Vo > 1:
        if lll != 0 and ll != 0 and l_ != 0:
            e += lam[ci[lll, TYPE], ci[ll, TYPE]] * (inverse_curvature(lllB, llB, lA) - inverse_curvature(lllB, llB, lB))
        if ll != 0 and l_ != 0:
            e += lam[ci[ll, TYPE], ci[l_, TYPE]] * (inverse_curvature(llB, lA, mA) - inverse_curvature(llB, lB, m))
        if l_ != 0 and r != 0:
            e += lam[ci[l_, TYPE], ci[old, TYPE]] * (inverse_curvature(lA, mA, rA) - inverse_curvature(lB, m, rB))
        if r != 0 and rr != 0:
            e += lam[ci[old, TYPE], ci[r, TYPE]] * (inverse_curvature(mA, rA, rrB) - inverse_curvature(m, rB, rrB))
        if r != 0 and rr != 0 and rrr != 0:
            e += lam[ci[r, TYPE], ci[rr, TYPE]] * (inverse_curvature(rA, rrB, rrrB) - inverse_curvature(rB, rrB, rrrB))
        return e
    # old is about to vanish: CompuCell3D's branch as written
    if lll != 0 and ll != 0 and l_ != 0:
        e += lam[ci[lll, TYPE], ci[ll, TYPE]] * (inverse_curvature(lllB, llB, lA) - inverse_curvature(lllB, llB, lB))
    if ll != 0 and l_ != 0:
        e -= _k(lam, ci[ll, TYPE], ci[l_, TYPE], llB, lB, m)
        if r != 0:
            e += inverse_curvature(llB, lA, rA)
    if l_ != 0 and r != 0:
        e -= _k(lam, ci[l_, TYPE], ci[old, TYPE], lB, m, rB)
        if rr != 0:
            e += inverse_curvature(lA, rA, rrB)
    elif r != 0 and rr != 0:
        e -= _k(lam, ci[old, TYPE], ci[r, TYPE], m, rB, rrB)
        if l_ != 0:
            e += inverse_curvature(lA, rA, rrB)
    if r != 0 and rr != 0 and rrr != 0:
        e += lam[ci[old, TYPE], ci[r, TYPE]] * (inverse_curvature(mA, rA, rrB) - inverse_curvature(m, rB, rrB))
    return e


@hot
def _new_chain(new, S, P, mA):
    """ΔE of ``new``'s chain when ``old`` is Medium (CompuCell3D's newCell && !oldCell branch)."""
    ci, cf = S[CI], S[CF]
    lam, nb, nn = P[P_LAM], P[P_NB], P[P_NN]
    m = _cm(cf, ci, new)
    r = _right(nb, nn, new)
    l_ = _left(nb, nn, new)
    rr = _next(nb, nn, r, new) if r != 0 else 0
    ll = _next(nb, nn, l_, new) if l_ != 0 else 0
    zero = (0.0, 0.0, 0.0)
    rB = _cm(cf, ci, r) if r != 0 else zero
    lB = _cm(cf, ci, l_) if l_ != 0 else zero
    llB = _cm(cf, ci, ll) if ll != 0 else zero
    rrB = _cm(cf, ci, rr) if rr != 0 else zero
    e = 0.0
    if ll != 0 and l_ != 0:
        e += lam[ci[ll, TYPE], ci[l_, TYPE]] * (inverse_curvature(llB, lB, mA) - inverse_curvature(llB, lB, m))
    if l_ != 0 and r != 0:
        e += lam[ci[l_, TYPE], ci[new, TYPE]] * (inverse_curvature(lB, mA, rB) - inverse_curvature(lB, m, rB))
    if r != 0 and rr != 0:
        e += lam[ci[new, TYPE], ci[r, TYPE]] * (inverse_curvature(mA, rB, rrB) - inverse_curvature(m, rB, rrB))
    return e


@hot
def delta(idx, x, y, z, new, old, S, P):
    if new == old:
        return 0.0
    st = P[P_ST]
    st[S_FLAG] = 0
    if new != 0:
        p = _try_junction(idx, x, y, z, new, S, P)
        if p != 0:
            st[S_FLAG] = 1
            st[S_PART] = p
            st[S_IDX] = idx
            st[S_NEW] = new
            ci = S[CI]
            return P[P_EA][ci[new, TYPE], ci[p, TYPE]]
    ci, cf = S[CI], S[CF]
    newA = (0.0, 0.0, 0.0)
    if new != 0:
        newA = _after(cf, new, ci[new, VOLUME], x, y, z, 1, S[DIMS], st[S_HEX])
    if old != 0:
        return _old_chain(x, y, z, new, old, S, P, newA)
    if new != 0:
        return _new_chain(new, S, P, newA)
    return 0.0


# ============================================================================ after a copy
@hot
def after(idx, x, y, z, new, old, S, P):
    """Make the junction the accepted copy's ΔE found; drop a vanished cell from its partners."""
    st, ci = P[P_ST], S[CI]
    nb, nn = P[P_NB], P[P_NN]
    pending = st[S_FLAG] != 0 and st[S_IDX] == idx and st[S_NEW] == new
    st[S_FLAG] = 0
    if pending:
        p = st[S_PART]
        _insert(nb, nn, new, p)
        _insert(nb, nn, p, new)
        return
    if old != 0 and ci[old, VOLUME] == 0:
        for i in range(nn[old]):
            _erase(nb, nn, nb[old, i], old)


# ============================================================================ Python side
class CurvatureTerm(Term):
    name = NAME
    hooks = frozenset({"resize"})

    def __init__(self, params, sim):
        self.params = params
        T = sim.n_types
        lam = np.zeros((T, T))
        ea = np.zeros((T, T))
        for (a, b), p in params.internal.items():
            lam[a, b] = float(np.float32(p.lambda_))
            ea[a, b] = float(np.float32(p.activation_energy))
        typ = np.zeros((T, 3), dtype=np.int64)
        order = 1
        for t, tp in params.types.items():
            order = max(order, tp.neighbor_order)
        self.off = sim.neighbor_offsets(order)
        from cpm import neighbors, hex_lattice
        lat = sim.lattice
        for t, tp in params.types.items():
            if getattr(sim, "hexagonal", False):
                nk = hex_lattice.max_neighbor_index(tp.neighbor_order, lat.dims,
                                                    tuple(bool(v) for v in lat.periodic_arr)) + 1
            else:
                nk = neighbors.max_neighbor_index(tp.neighbor_order, lat.dims) + 1
            typ[t] = (1, tp.max_junctions, nk)
        self.lam, self.ea, self.typ = lam, ea, typ
        self.flat, self.margin = flat_table(self.off, lat.dims)
        self.width = max([1] + [min(tp.max_junctions, 64) for tp in params.types.values()])
        cap = sim.cells.capacity
        self.nb = np.full((cap, self.width), -1, dtype=np.int64)
        self.nn = np.zeros(cap, dtype=np.int64)
        self.st = np.zeros(5, dtype=np.int64)
        self.st[S_HEX] = 1 if getattr(sim, "hexagonal", False) else 0

    def _pack(self):
        return (self.lam, self.ea, self.typ, self.off, self.flat, self.margin, self.nb, self.nn, self.st)

    def kernel(self, sim) -> TermKernel:
        self.P = self._pack()
        return TermKernel(NAME, __name__, "delta", self.P, after="after", trackers=frozenset({"com"}),
                          total=self.total, owner=self)

    def resize(self, sim):
        cap = sim.cells.capacity
        nb = np.full((cap, self.width), -1, dtype=np.int64)
        nn = np.zeros(cap, dtype=np.int64)
        nb[:len(self.nb)] = self.nb
        nn[:len(self.nn)] = self.nn
        self.nb, self.nn = nb, nn
        self.P = self._pack()
        return self.P

    # ---------------------------------------------------------------- queries
    def partners(self, cell_id: int) -> list[int]:
        """The cell's junction partners, in CompuCell3D's set order."""
        return [int(v) for v in self.nb[cell_id, :self.nn[cell_id]]]

    def total(self, sim) -> float:
        """Σ over cells with two or more partners: λ(left, cell) K(left, cell, right) from the
        lattice's centres of mass (see the module docstring for when ΔE equals its change)."""
        ci = sim.cells.ci
        e = 0.0
        for b in sim.cells.alive_ids():
            b = int(b)
            if self.nn[b] < 2:
                continue
            r, l_ = int(self.nb[b, 0]), int(self.nb[b, self.nn[b] - 1])
            cm = [np.array(sim.com(c), dtype=np.float64) for c in (l_, b, r)]
            e += self.lam[ci[l_, TYPE], ci[b, TYPE]] * inverse_curvature.py_func(*[tuple(v) for v in cm])
        return float(e)


def make_term(p, sim) -> CurvatureTerm:
    """The term of PluginSpec ``p`` (its descriptor: cpm/model/plugins/curvature.py)."""
    return CurvatureTerm(p.params, sim)


# no generic-kernel slot: a model with Curvature runs on its specialised kernel (docs/engine-internals.md)
GENERIC_SLOTS = ()
