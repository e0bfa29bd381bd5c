"""FocalPointPlasticity: elastic links between cell centres of mass (cc3d-semantics §4.5).

Links join two cells (regular: different clusters; internal: same cluster) or a cell and
a fixed point (anchors).  Each link stores CompuCell3D's float32 λ, L0 and maxDistance,
its activation energy, junction limit and neighbour order copied from the XML pair, the
MCS it was made, and (anchors) its point and id.

ΔE of copying ``new`` onto ``idx`` (``old`` there), exactly as ``changeEnergy``:

* formation first, only by the expanding cell: internal (same cluster) then regular.  The
  FPP-NeighborOrder neighbours of ``idx`` are scanned (unshuffled under
  ``<TestRun/>``/``<TestOutputGenerate/>``, as CompuCell3D; otherwise in a random order:
  CompuCell3D shuffles with ``rand()``, here one draw from the term's own xoshiro stream
  picks a uniformly random qualifying position, the same distribution); the first cell of a
  listed pair with free capacity (``new``'s total < maxTotal(type), both cells' links to
  the other's type < n(pair)) and no link yet is the partner, and the attempt's FPP ΔE is
  *only* that pair's ActivationEnergy.  The decision is remembered with (idx, new) and
  consumed by ``after`` only for that same copy.
* otherwise Σ over links of old, then of new (not the old–new link twice) of
  ``law(d_after) − law(d_before)``, or ``−law(d_before)`` when that cell's volume is ≤ 1
  (CompuCell3D applies the test to the gaining cell too), in float32 as CompuCell3D:
  before-COMs ``float(xCM / float(V))``, after-COMs from ``precalculateCentroid`` (shift to
  the lattice centre, wrap once, on every axis), partner COMs in double, distances with
  ``distInvariantCM`` (§1.4), lengths float32, law float32 (elastic) or the custom
  LinkConstituentLaw (double, as muParser) evaluated by a small stack machine.
  Without ``<Local/>`` λ and L0 come from the XML table at the cells' current types;
  anchors always use their own values (CompuCell3D dereferences a null cell there).

After an accepted copy (``after``, inside ``set_pixel``, post-copy V and COM): a cell
whose volume reached 0 loses every link; a pending junction for this very copy becomes a
link (and nothing breaks); else for new then old: the first anchor, else the first
regular link, farther than ``int(maxDistance)`` is deleted, and independently the first
such internal link.

Storage (all in ``P``; the kernel never allocates): a link table with a free-slot stack,
and per cell and kind a singly linked list threaded through the table (insertion order).
Capacity is kept at ``live links + ½ × cell capacity × max links a type can gain``, which
bounds what any kernel call can create; Python-side creation grows the arrays between
kernel calls.  CompuCell3D's Python API over these tables (links, inventories) is
steppables/facades/focal_point_plasticity.py (the engine does not import it).
"""
from __future__ import annotations

import math
import warnings

import numpy as np
from numba import njit

from cpm.cells import ALIVE, CLUSTER, TYPE, VOLUME, XCM, YCM, ZCM
from cpm.kernels.compose import TermKernel
from cpm.energy.term import Term
from cpm.kernels.generic import Slot, F4, F8, I8, U8
from cpm.kernels.expr import evaluate
from cpm.kernels.jit import OPTIONS, hot
from cpm.kernels.state import CF, CI, DIMS, FIELD, PERIODIC
from cpm.neighbors import flat_table, interior, neighbor_at, offsets as neighbor_offsets
from cpm.rng import fast_integer, fast_new
from cpm.site_offsets import hex_precalc

# The big helpers take the state and parameter tuples; a real call passes every array in
# them (hundreds of words) and costs more than the work, so they are inlined at numba-IR
# level into delta/after, which stay ordinary functions (compiled once, cached, shared by
# every kernel).
_inline = njit(inline="always", **OPTIONS)

NAME = "FocalPointPlasticity"

# ---- P layout
P_CFG, P_ST, P_LI, P_LF, P_FREE, P_HEAD, P_CNT, P_TABF, P_TABI, P_TYP = range(10)
P_OFF, P_CAND, P_RNG, P_CODE, P_CONST, P_STACK = range(10, 16)
P_FLAT, P_MARGIN = 16, 17          # flat offsets and margin of P_OFF (cpm.neighbors.flat_table)
# cfg int64
C_LOCAL, C_SHUFFLE, C_LAW, C_HEX = 0, 1, 2, 3      # C_HEX: the hexagonal lattice (positions: HexCoord)
NCFG = 4
# st int64: pending junction (kind or -1, idx, new, partner), live links, free slots, overflow, serial, mcs
S_JKIND, S_JIDX, S_JNEW, S_JPART, S_LIVE, S_NFREE, S_OVERFLOW, S_SERIAL, S_MCS = range(9)
NST = 9
# link table li int64
L_A, L_B, L_KIND, L_MCS, L_MAXNJ, L_NORDER, L_ANCHOR, L_NXA, L_NXB, L_SERIAL, L_ALIVE = range(11)
NLI = 11
# link table lf float32
F_LAM, F_L0, F_MAXD, F_EA, F_AX, F_AY, F_AZ = range(7)
NLF = 7
# kinds
K_REG, K_INT, K_ANC = 0, 1, 2
# type-pair tables: tabf float32[2, nt, nt, 4], tabi int64[2, nt, nt, 2], typ int64[2, nt, 2]
T_LAM, T_L0, T_MAXD, T_EA = 0, 1, 2, 3
T_LISTED, T_N = 0, 1
Y_LISTED, Y_TOTAL = 0, 1
INT_MAX = 2147483647



# ============================================================================ link lists
@hot
def _next(li, l, c):
    """Next link of cell c (an end of link l) after l.  Branch-free: which end c is varies from
    link to link, so a branch here is mispredicted about half the time (L_NXB = L_NXA + 1)."""
    return li[l, L_NXA + np.int64(li[l, L_A] != c)]


@hot
def _set_next(li, l, c, v):
    if li[l, L_A] == c:
        li[l, L_NXA] = v
    else:
        li[l, L_NXB] = v


@hot
def _other(li, l, c):
    """The other end of link l (c is one of its ends; -1 for an anchor).  Branch-free, as _next."""
    return li[l, L_A] + li[l, L_B] - c


@hot
def _append(li, head, cnt, kind, c, l):
    h = head[c, kind]
    if h < 0:
        head[c, kind] = l
    else:
        while True:
            n = _next(li, h, c)
            if n < 0:
                break
            h = n
        _set_next(li, h, c, l)
    cnt[c, kind] += 1


@hot
def _unlink(li, head, cnt, kind, c, l):
    prev = -1
    h = head[c, kind]
    while h >= 0 and h != l:
        prev = h
        h = _next(li, h, c)
    if h < 0:
        return
    n = _next(li, l, c)
    if prev < 0:
        head[c, kind] = n
    else:
        _set_next(li, prev, c, n)
    cnt[c, kind] -= 1


@hot
def link_find(P, kind, a, b):
    """Slot of the link of ``kind`` between cells a and b (either order), or -1."""
    return _find(P[P_LI], P[P_HEAD], P[P_CNT], kind, a, b)


@hot
def _find(li, head, cnt, kind, a, b):
    c, o = a, b
    if cnt[b, kind] < cnt[a, kind]:
        c, o = b, a
    l = head[c, kind]
    while l >= 0:
        if _other(li, l, c) == o:
            return l
        l = _next(li, l, c)
    return -1


@hot
def anchor_find(P, c, anchor_id):
    li = P[P_LI]
    l = P[P_HEAD][c, K_ANC]
    while l >= 0:
        if li[l, L_ANCHOR] == anchor_id:
            return l
        l = li[l, L_NXA]
    return -1


@hot
def link_add(P, kind, a, b, lam, l0, maxd, ea, maxnj, norder, anchor_id, ax, ay, az, mcs):
    """Create a link (b = -1 for an anchor); returns its slot, or -1 when the table is full
    (counted in st[S_OVERFLOW]; the capacity rule makes this unreachable from the kernel)."""
    st, li, lf, free, head, cnt = P[P_ST], P[P_LI], P[P_LF], P[P_FREE], P[P_HEAD], P[P_CNT]
    nf = st[S_NFREE]
    if nf == 0:
        st[S_OVERFLOW] += 1
        return -1
    nf -= 1
    l = free[nf]
    st[S_NFREE] = nf
    li[l, L_A] = a
    li[l, L_B] = b
    li[l, L_KIND] = kind
    li[l, L_MCS] = mcs
    li[l, L_MAXNJ] = maxnj
    li[l, L_NORDER] = norder
    li[l, L_ANCHOR] = anchor_id
    li[l, L_NXA] = -1
    li[l, L_NXB] = -1
    li[l, L_SERIAL] = st[S_SERIAL]
    st[S_SERIAL] += 1
    li[l, L_ALIVE] = 1
    lf[l, F_LAM] = lam
    lf[l, F_L0] = l0
    lf[l, F_MAXD] = maxd
    lf[l, F_EA] = ea
    lf[l, F_AX] = ax
    lf[l, F_AY] = ay
    lf[l, F_AZ] = az
    _append(li, head, cnt, kind, a, l)
    if b >= 0:
        _append(li, head, cnt, kind, b, l)
    st[S_LIVE] += 1
    return l


@hot
def link_remove(P, l):
    st, li, free, head, cnt = P[P_ST], P[P_LI], P[P_FREE], P[P_HEAD], P[P_CNT]
    if li[l, L_ALIVE] == 0:
        return
    kind = li[l, L_KIND]
    _unlink(li, head, cnt, kind, li[l, L_A], l)
    if li[l, L_B] >= 0:
        _unlink(li, head, cnt, kind, li[l, L_B], l)
    li[l, L_ALIVE] = 0
    free[st[S_NFREE]] = l
    st[S_NFREE] += 1
    st[S_LIVE] -= 1


@hot
def remove_cell_links(P, c, kind):
    head = P[P_HEAD]
    while head[c, kind] >= 0:
        link_remove(P, head[c, kind])


@hot
def _count_to_type(li, head, ci, kind, c, t):
    n = 0
    l = head[c, kind]
    while l >= 0:
        if ci[_other(li, l, c), TYPE] == t:
            n += 1
        l = _next(li, l, c)
    return n


# ============================================================================ geometry
@hot
def _wrap1(v, n):
    if v < 0.0:
        return v + n
    if v > n - 1:
        return v - n
    return v


@hot
def dist_inv(x0, y0, z0, x1, y1, z1, dims, per):
    """CompuCell3D's distInvariantCM: shift point 0 to the lattice centre on periodic axes,
    move point 1 alike, wrap it once (on every axis), Euclidean length of the difference."""
    nx = np.float64(dims[0])
    ny = np.float64(dims[1])
    nz = np.float64(dims[2])
    sx = (x0 - (dims[0] // 2)) * per[0]
    sy = (y0 - (dims[1] // 2)) * per[1]
    sz = (z0 - (dims[2] // 2)) * per[2]
    dx = _wrap1(x1 - sx, nx) - (x0 - sx)
    dy = _wrap1(y1 - sy, ny) - (y0 - sy)
    if dims[2] == 1:             # 2D: z0 = z1 = 0, so dz = 0 exactly; skipping it changes no bit
        return math.sqrt(dx * dx + dy * dy)
    dz = _wrap1(z1 - sz, nz) - (z0 - sz)
    return math.sqrt(dx * dx + dy * dy + dz * dz)


@hot
def _precalc(sum_, V, p, inc, n):
    """One axis of CompuCell3D's precalculateCentroid (applied on every axis): the CM sum
    after adding (inc = +1) or removing (-1) coordinate p."""
    s = sum_ / V - ((n - 1) // 2)
    xs = sum_ - s * V
    sp = p - s
    if sp < 0.0:
        sp += n
    elif sp > n - 1:
        sp -= n
    if inc > 0:
        xs += sp
    else:
        xs -= sp
    return xs + s * (V + inc)


@_inline
def _centroid(P, sum_, V, x, y, z, axis, inc, dims):
    """precalculateCentroid along ``axis`` for site (x, y, z): the square lattice's integer
    coordinate, or HexCoord's position on the hexagonal lattice (cpm.site_offsets.hex_precalc)."""
    if P[P_CFG][C_HEX] != 0:
        return hex_precalc(sum_, V, x, y, z, axis, inc, dims)
    c = x if axis == 0 else (y if axis == 1 else z)
    return _precalc(sum_, V, np.float64(c), inc, dims[axis])


# ============================================================================ the law
@hot
def _elastic(lam, length, target):
    """CompuCell3D's elasticLinkConstituentLaw: λ(L−L0)² with float32 operands and arithmetic."""
    d = length - target
    return np.float64(lam * d * d)


@hot
def law(P, lam, length, target):
    """The constituent law of float32 (λ, L, L0): elastic, or the custom LinkConstituentLaw (double)."""
    if P[P_CFG][C_LAW] != 0:
        st = P[P_STACK]
        return evaluate(P[P_CODE], P[P_CONST], st, st, np.float64(lam), np.float64(length), np.float64(target))
    return _elastic(lam, length, target)


# ============================================================================ ΔE
@_inline
def _try_junction(P, S, x, y, z, new, kind):
    """The partner a copy of ``new`` onto (x, y, z) would link to (kind 0 regular, 1 internal), or -1.

    CompuCell3D scans the neighbour positions in a random order (unshuffled in test modes)
    and takes the first qualifying one.  Unshuffled: the first in index order.  Shuffled:
    the first qualifying position of a uniformly random permutation is a uniformly random
    qualifying position, so one draw (and only when two different cells qualify) gives the
    same distribution as the full shuffle."""
    field, dims, per, ci, cfg, li, head = S[FIELD], S[DIMS], S[PERIODIC], S[CI], P[P_CFG], P[P_LI], P[P_HEAD]
    cnt, tabi, typ, off, cand, flat = P[P_CNT], P[P_TABI], P[P_TYP], P[P_OFF], P[P_CAND], P[P_FLAT]
    inner = interior(x, y, z, P[P_MARGIN], dims)
    idx = x + dims[0] * (y + dims[1] * z)
    tn = ci[new, TYPE]
    if typ[kind, tn, Y_LISTED] == 0:
        return -1
    total = typ[kind, tn, Y_TOTAL]
    if cnt[new, kind] >= total:
        return -1
    shuffle = cfg[C_SHUFFLE] != 0
    cl = ci[new, CLUSTER]
    nq = 0
    distinct = False
    last = -1
    last_ok = False
    for k in range(off.shape[0]):
        q = neighbor_at(idx, x, y, z, k, off, flat, inner, dims, per)
        if q < 0:
            continue
        c = field[q]
        if c == 0 or c == new:
            continue
        if c != last:
            last = c
            last_ok = False
            same = ci[c, CLUSTER] == cl
            if (kind == K_REG and not same) or (kind == K_INT and same):
                tc = ci[c, TYPE]
                if tabi[kind, tn, tc, T_LISTED] != 0:
                    n = tabi[kind, tn, tc, T_N]
                    # an existing link (the common case: neighbours are linked) first:
                    # one short list walk instead of three; the conditions have no side effects
                    if (_find(li, head, cnt, kind, new, c) < 0
                            and _count_to_type(li, head, ci, kind, c, tn) < n
                            and _count_to_type(li, head, ci, kind, new, tc) < n):
                        last_ok = True
        if last_ok:
            if not shuffle:
                return c
            if nq > 0 and cand[0] != c:
                distinct = True
            cand[nq] = c
            nq += 1
    if nq == 0:
        return -1
    if not distinct:
        return cand[0]
    return cand[fast_integer(P[P_RNG], 0, nq - 1)]


@_inline
def _links_delta(P, S, X, skip, V, bx, by, bz, ax, ay, az, other_b, other_a):
    """Σ over X's regular, internal and anchor links (partner ``skip`` left out) of
    law(d_after) − law(d_before), or −law(d_before) when V <= 1 (CompuCell3D's diffEnergy).
    (bx..) / (ax..): X's COM before / after (float32); other_b / other_a: the float32 COMs
    of the other cell of the copy (its id in [3]).  λ, L0: the link's own values with
    <Local/> and for anchors, else the table at [type(partner)][type(X)]."""
    dims, per, ci, cf, cfg, li, lf = S[DIMS], S[PERIODIC], S[CI], S[CF], P[P_CFG], P[P_LI], P[P_LF]
    head, tabf, code, consts, stack = P[P_HEAD], P[P_TABF], P[P_CODE], P[P_CONST], P[P_STACK]
    local = cfg[C_LOCAL] != 0
    custom = cfg[C_LAW] != 0
    tx = ci[X, TYPE]
    bx64 = np.float64(bx)
    by64 = np.float64(by)
    bz64 = np.float64(bz)
    ax64 = np.float64(ax)
    ay64 = np.float64(ay)
    az64 = np.float64(az)
    e = 0.0
    for kind in range(3):
        l = head[X, kind]
        while l >= 0:
            if kind == K_ANC:
                px = np.float64(lf[l, F_AX])
                py = np.float64(lf[l, F_AY])
                pz = np.float64(lf[l, F_AZ])
                qx, qy, qz = px, py, pz
                partner = np.int64(-1)
            else:
                partner = _other(li, l, X)
                if partner == skip:
                    l = _next(li, l, X)
                    continue
                if partner == other_b[3]:
                    px = np.float64(other_b[0])
                    py = np.float64(other_b[1])
                    pz = np.float64(other_b[2])
                    qx = np.float64(other_a[0])
                    qy = np.float64(other_a[1])
                    qz = np.float64(other_a[2])
                else:
                    vp = np.float64(np.float32(ci[partner, VOLUME]))
                    px = cf[partner, XCM] / vp
                    py = cf[partner, YCM] / vp
                    pz = cf[partner, ZCM] / vp
                    qx, qy, qz = px, py, pz
            lb = np.float32(dist_inv(bx64, by64, bz64, px, py, pz, dims, per))
            dl = np.float32(dist_inv(ax64, ay64, az64, qx, qy, qz, dims, per) - np.float64(lb))
            if local or kind == K_ANC:
                lam = lf[l, F_LAM]
                l0 = lf[l, F_L0]
            else:
                tp = ci[partner, TYPE]
                lam = tabf[kind, tp, tx, T_LAM]
                l0 = tabf[kind, tp, tx, T_L0]
            if custom:
                lam64, l064 = np.float64(lam), np.float64(l0)
                eb = evaluate(code, consts, stack, stack, lam64, np.float64(lb), l064)
                if V > 1:
                    e += evaluate(code, consts, stack, stack, lam64, np.float64(lb + dl), l064) - eb
                else:
                    e -= eb
            else:
                eb = _elastic(lam, lb, l0)
                if V > 1:
                    e += _elastic(lam, lb + dl, l0) - eb
                else:
                    e -= eb
            l = _next(li, l, X)
    return e


@hot
def delta(idx, x, y, z, new, old, S, P):
    if new == old:
        return 0.0
    st = P[P_ST]
    st[S_JKIND] = -1
    if new != 0:
        for kind in (K_INT, K_REG):
            p = _try_junction(P, S, x, y, z, new, kind)
            if p >= 0:
                ci = S[CI]
                st[S_JKIND] = kind
                st[S_JIDX] = idx
                st[S_JNEW] = new
                st[S_JPART] = p
                return np.float64(P[P_TABF][kind, ci[new, TYPE], ci[p, TYPE], T_EA])
    head = P[P_HEAD]
    has_o = old != 0 and (head[old, 0] >= 0 or head[old, 1] >= 0 or head[old, 2] >= 0)
    has_n = new != 0 and (head[new, 0] >= 0 or head[new, 1] >= 0 or head[new, 2] >= 0)
    if not has_o and not has_n:
        return 0.0
    dims, ci, cf = S[DIMS], S[CI], S[CF]
    # COMs before / after (float32), CompuCell3D's arithmetic
    ob = (np.float32(0.0), np.float32(0.0), np.float32(0.0), np.int64(-1))
    oa = ob
    nb = ob
    na = ob
    Vo = np.int64(0)
    Vn = np.int64(0)
    flat = dims[2] == 1          # 2D: every z sum and coordinate is 0, so every z COM is exactly 0
    zero = np.float32(0.0)
    if old != 0:
        Vo = ci[old, VOLUME]
        vf = np.float64(np.float32(Vo))
        ob = (np.float32(cf[old, XCM] / vf), np.float32(cf[old, YCM] / vf),
              zero if flat else np.float32(cf[old, ZCM] / vf), np.int64(old))
        if Vo > 1:
            vm = np.float64(np.float32(Vo) - np.float32(1.0))
            oa = (np.float32(_centroid(P, cf[old, XCM], Vo, x, y, z, 0, -1, dims) / vm),
                  np.float32(_centroid(P, cf[old, YCM], Vo, x, y, z, 1, -1, dims) / vm),
                  zero if flat else np.float32(_centroid(P, cf[old, ZCM], Vo, x, y, z, 2, -1, dims) / vm),
                  np.int64(old))
        else:
            oa = ob
    if new != 0:
        Vn = ci[new, VOLUME]
        vf = np.float64(np.float32(Vn))
        nb = (np.float32(cf[new, XCM] / vf), np.float32(cf[new, YCM] / vf),
              zero if flat else np.float32(cf[new, ZCM] / vf), np.int64(new))
        vp = np.float64(np.float32(Vn) + np.float32(1.0))
        na = (np.float32(_centroid(P, cf[new, XCM], Vn, x, y, z, 0, 1, dims) / vp),
              np.float32(_centroid(P, cf[new, YCM], Vn, x, y, z, 1, 1, dims) / vp),
              zero if flat else np.float32(_centroid(P, cf[new, ZCM], Vn, x, y, z, 2, 1, dims) / vp),
              np.int64(new))
    e = 0.0
    if has_o:
        e += _links_delta(P, S, old, np.int64(-2), Vo, ob[0], ob[1], ob[2], oa[0], oa[1], oa[2], nb, na)
    if has_n:
        e += _links_delta(P, S, new, np.int64(old), Vn, nb[0], nb[1], nb[2], na[0], na[1], na[2], ob, oa)
    return e


# ============================================================================ after a copy
@_inline
def _break_one(P, S, X):
    """Delete X's first anchor beyond int(maxDistance), else its first such regular link;
    independently its first such internal link (post-copy COMs in double)."""
    dims, per, ci, cf, li, lf, head = S[DIMS], S[PERIODIC], S[CI], S[CF], P[P_LI], P[P_LF], P[P_HEAD]
    V = ci[X, VOLUME]
    if V == 0:
        return
    vf = np.float64(np.float32(V))
    x0 = cf[X, XCM] / vf
    y0 = cf[X, YCM] / vf
    z0 = cf[X, ZCM] / vf
    removed = False
    l = head[X, K_ANC]
    while l >= 0:
        d = dist_inv(x0, y0, z0, np.float64(lf[l, F_AX]), np.float64(lf[l, F_AY]), np.float64(lf[l, F_AZ]),
                     dims, per)
        if d > _imax(lf[l, F_MAXD]):
            link_remove(P, l)
            removed = True
            break
        l = li[l, L_NXA]
    for kind in (K_REG, K_INT):
        if kind == K_REG and removed:
            continue
        l = head[X, kind]
        while l >= 0:
            p = _other(li, l, X)
            vp = np.float64(np.float32(ci[p, VOLUME]))
            d = dist_inv(x0, y0, z0, cf[p, XCM] / vp, cf[p, YCM] / vp, cf[p, ZCM] / vp, dims, per)
            if d > _imax(lf[l, F_MAXD]):
                link_remove(P, l)
                break
            l = _next(li, l, X)


@hot
def _imax(v):
    """C++ int(float): truncation toward zero (clamped to the int range)."""
    if v >= 2147483647.0:
        return np.int64(INT_MAX)
    if v <= -2147483648.0:
        return np.int64(-INT_MAX - 1)
    return np.int64(v)


@hot
def after(idx, x, y, z, new, old, S, P):
    st, ci = P[P_ST], S[CI]
    jk = st[S_JKIND]
    match = jk >= 0 and st[S_JIDX] == idx and st[S_JNEW] == new
    st[S_JKIND] = -1
    if old != 0 and ci[old, VOLUME] == 0:
        for kind in range(3):
            remove_cell_links(P, old, kind)
    if match and new != 0:
        p = st[S_JPART]
        if ci[p, ALIVE] != 0 and ci[p, VOLUME] > 0 and link_find(P, jk, new, p) < 0:
            tabf, tabi = P[P_TABF], P[P_TABI]
            tn = ci[new, TYPE]
            tp = ci[p, TYPE]
            link_add(P, jk, new, p, tabf[jk, tn, tp, T_LAM], tabf[jk, tn, tp, T_L0], tabf[jk, tn, tp, T_MAXD],
                     tabf[jk, tn, tp, T_EA], tabi[jk, tn, tp, T_N], np.int64(1), np.int64(0),
                     np.float32(0.0), np.float32(0.0), np.float32(0.0), st[S_MCS])
        return
    if new != 0:
        _break_one(P, S, new)
    if old != 0:
        _break_one(P, S, old)


@hot
def set_mcs(mcs, S, P):
    """The MCS new links record (multi-MCS kernel calls; ``before_sweep`` sets it otherwise)."""
    P[P_ST][S_MCS] = mcs


# ============================================================================ Python side
def _law_program(params):
    from cpm.model.expr import compile_law
    if params.law_expression is None:
        return np.zeros((0, 2), dtype=np.int64), np.zeros(1), np.zeros(1)
    prog, consts, depth = compile_law(params.law_expression, params.law_variables)
    return (np.array(prog, dtype=np.int64).reshape(-1, 2), np.array(consts + [0.0], dtype=np.float64),
            np.zeros(depth + 1, dtype=np.float64))


class FocalPointPlasticityTerm(Term):
    name = NAME
    hooks = frozenset({"before_sweep", "resize"})

    def __init__(self, params, sim, column: str = NAME):
        self.params = params
        self.column = column
        nt = sim.n_types
        self.n_types = nt
        tabf = np.zeros((2, nt, nt, 4), dtype=np.float32)
        tabi = np.zeros((2, nt, nt, 2), dtype=np.int64)
        typ = np.zeros((2, nt, 2), dtype=np.int64)
        for kind, pairs, over in ((K_REG, params.pairs, params.max_total_links),
                                  (K_INT, params.internal_pairs, params.internal_max_total_links)):
            for (a, b), p in pairs.items():
                tabf[kind, a, b] = (p.lambda_, p.target_distance, p.max_distance, p.activation_energy)
                tabi[kind, a, b] = (1, p.max_junctions)
                typ[kind, a, Y_LISTED] = 1
            for a in range(nt):
                typ[kind, a, Y_TOTAL] = int(tabi[kind, a, :, T_N].sum())
            for a, m in over.items():
                typ[kind, a, Y_TOTAL] = m
        self.tabf, self.tabi, self.typ = tabf, tabi, typ
        # links a cell of a type can gain in one kernel call (bounds the table, see module doc)
        self.max_gain = int(np.clip(tabi[:, :, :, T_N], 0, None).sum(axis=(0, 2)).max(initial=0))
        potts = sim.model.potts
        dims = sim.lattice.dims
        if getattr(sim, "hexagonal", False):     # per-class table (k, 6, 3): cpm/hex_lattice.py
            self.offsets = sim.neighbor_offsets(params.neighbor_order)
        else:
            self.offsets = neighbor_offsets(params.neighbor_order, dims, sim.lattice.periodic_arr).astype(np.int64)
        self.flat, self.margin = flat_table(self.offsets, dims)
        test_mode = bool(potts.test_run or potts.test_output_generate)
        self.cfg = np.zeros(NCFG, dtype=np.int64)
        self.cfg[C_LOCAL] = 1 if params.local else 0
        self.cfg[C_SHUFFLE] = 0 if test_mode else 1
        self.cfg[C_LAW] = 1 if params.law_expression is not None else 0
        self.cfg[C_HEX] = 1 if getattr(sim, "hexagonal", False) else 0
        self.code, self.consts, self.stack = _law_program(params)
        self.rng = fast_new((int(sim.seed) * 0x9E3779B97F4A7C15 + 0x46505020) & (2**64 - 1))
        self.st = np.zeros(NST, dtype=np.int64)
        self.st[S_JKIND] = -1
        ccap = sim.cells.capacity
        self.head = np.full((ccap, 3), -1, dtype=np.int64)
        self.cnt = np.zeros((ccap, 3), dtype=np.int64)
        self.li = np.zeros((0, NLI), dtype=np.int64)
        self.lf = np.zeros((0, NLF), dtype=np.float32)
        self.free = np.zeros(0, dtype=np.int64)
        self._sim = sim
        self._tk = None
        self._grow_links(self._needed(sim))
        self._pack()

    # ---------------------------------------------------------------- storage
    def _pack(self):
        self.P = (self.cfg, self.st, self.li, self.lf, self.free, self.head, self.cnt, self.tabf, self.tabi,
                  self.typ, self.offsets, np.zeros(len(self.offsets), dtype=np.int64), self.rng, self.code,
                  self.consts, self.stack, self.flat, self.margin)
        return self.P

    def _needed(self, sim, extra: int = 0) -> int:
        """Slots a kernel call can need: a link forms only while both cells have fewer than
        n(pair) links to the other's type, so during one call a cell gains at most
        Σ_B n(type, B) (both kinds) and the live links grow by at most half the sum over cells."""
        return int(self.st[S_LIVE]) + extra + (sim.cells.capacity * max(self.max_gain, 1) + 1) // 2 + 16

    def _grow_links(self, need: int) -> bool:
        cap = self.li.shape[0]
        if need <= cap:
            return False
        new_cap = max(need, 2 * cap)
        li = np.zeros((new_cap, NLI), dtype=np.int64)
        lf = np.zeros((new_cap, NLF), dtype=np.float32)
        li[:cap] = self.li
        lf[:cap] = self.lf
        nf = int(self.st[S_NFREE])
        free = np.zeros(new_cap, dtype=np.int64)
        added = np.arange(new_cap - 1, cap - 1, -1, dtype=np.int64)
        free[:len(added)] = added
        free[len(added):len(added) + nf] = self.free[:nf]
        self.st[S_NFREE] = nf + len(added)
        self.li, self.lf, self.free = li, lf, free
        return True

    def _grow_cells(self, ccap: int) -> bool:
        old = self.head.shape[0]
        if ccap <= old:
            return False
        head = np.full((ccap, 3), -1, dtype=np.int64)
        cnt = np.zeros((ccap, 3), dtype=np.int64)
        head[:old] = self.head
        cnt[:old] = self.cnt
        self.head, self.cnt = head, cnt
        return True

    def ensure_capacity(self, extra: int = 0):
        """Grow the tables for ``extra`` Python-made links (and the kernel's bound); pushes the
        new parameter tuple to the simulation when anything was reallocated."""
        sim = self._sim
        changed = self._grow_cells(sim.cells.capacity)
        changed |= self._grow_links(self._needed(sim, extra))
        if changed:
            self._pack()
            if self._tk is not None:
                self._tk.params = self.P
                sim.refresh_params()

    def resize(self, sim):
        """Simulation._on_cells_grown: the cell table grew (the caller refreshes params)."""
        self._grow_cells(sim.cells.capacity)
        self._grow_links(self._needed(sim))
        return self._pack()

    def before_sweep(self, sim):
        self.st[S_MCS] = int(sim.mcs)
        if self.st[S_OVERFLOW]:
            n = int(self.st[S_OVERFLOW])
            self.st[S_OVERFLOW] = 0
            warnings.warn(f"FocalPointPlasticity: {n} link(s) could not be stored (table full); "
                          f"this is a bug, please report it", RuntimeWarning)
        self.ensure_capacity()

    def kernel(self, sim) -> TermKernel:
        self._tk = TermKernel(self.column, __name__, "delta", self.P, after="after", on_mcs="set_mcs",
                              trackers=frozenset({"com"}), total=self.total, owner=self)
        return self._tk

    # ---------------------------------------------------------------- energy from scratch
    def law_value(self, lam: float, length: float, target: float) -> float:
        if self.cfg[C_LAW]:
            st = self.stack.copy()
            return float(evaluate(self.code, self.consts, st, st, np.float64(np.float32(lam)),
                                  np.float64(np.float32(length)), np.float64(np.float32(target))))
        return float(lam) * (float(length) - float(target)) ** 2

    def link_length(self, sim, l: int) -> float:
        """Current length of link slot l (double COMs, distInvariantCM from cell A)."""
        ci, cf = sim.cells.ci, sim.cells.cf
        a = int(self.li[l, L_A])
        va = float(ci[a, VOLUME])
        p0 = (cf[a, XCM] / va, cf[a, YCM] / va, cf[a, ZCM] / va)
        if self.li[l, L_KIND] == K_ANC:
            p1 = tuple(float(v) for v in self.lf[l, F_AX:F_AZ + 1])
        else:
            b = int(self.li[l, L_B])
            vb = float(ci[b, VOLUME])
            p1 = (cf[b, XCM] / vb, cf[b, YCM] / vb, cf[b, ZCM] / vb)
        return float(dist_inv(p0[0], p0[1], p0[2], p1[0], p1[1], p1[2], sim.lattice.dims_arr,
                              sim.lattice.periodic_arr))

    def live_links(self):
        return np.nonzero(self.li[:, L_ALIVE])[0]

    def total(self, sim) -> float:
        """Σ law(length) over all links (λ, L0 as the energy reads them), from the current COMs."""
        ci = sim.cells.ci
        e = 0.0
        for l in self.live_links():
            kind = int(self.li[l, L_KIND])
            if self.cfg[C_LOCAL] or kind == K_ANC:
                lam, l0 = self.lf[l, F_LAM], self.lf[l, F_L0]
            else:
                ta, tb = ci[self.li[l, L_A], TYPE], ci[self.li[l, L_B], TYPE]
                lam, l0 = self.tabf[kind, tb, ta, T_LAM], self.tabf[kind, tb, ta, T_L0]
            e += self.law_value(float(lam), self.link_length(sim, int(l)), float(l0))
        return e


# the generic kernel's slot(s) for this term (cpm/kernels/generic.py): the params tuple's numba type
GENERIC_SLOTS = (Slot(__name__, "delta",
                      ((I8, 1), (I8, 1), (I8, 2), (F4, 2), (I8, 1), (I8, 2), (I8, 2), (F4, 4), (I8, 4), (I8, 3),
                       (I8, 2), (I8, 1), (U8, 1), (I8, 2), (F8, 1), (F8, 1), (I8, 1), (I8, 1)),
                      after="after", on_mcs="set_mcs"),)


def make_term(p, sim) -> FocalPointPlasticityTerm:
    """The term of PluginSpec ``p`` (its descriptor: cpm/model/plugins/)."""
    return FocalPointPlasticityTerm(p.params, sim, column=p.xml_name or "FocalPointPlasticity")
